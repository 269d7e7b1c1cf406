#pragma once
// Which commands an operator must confirm before they go out (issue 21): those that cut the
// console off from a robot, throw away its settings or stop what it is doing. One table for
// every place a command is composed (the composer, Module Settings, the Waypoints tab's
// mode switch), so the same packet is guarded the same way everywhere. Plain C++.

#include "protocol/payload_codec.h"
#include "protocol/protocol_layout.h"

#include <optional>
#include <string>

namespace cairn {

/// What sending `packet` with `inputs` would do that needs a confirmation, in words for the
/// operator ("switches robot's communication off: …"), or nullopt for a routine command.
/// `layout` names the modules (may be null: then modules are named by number).
std::optional<std::string> commandHazard(const PacketLayout &packet, const FieldInputs &inputs,
                                         const ProtocolLayout *layout = nullptr);

}  // namespace cairn
