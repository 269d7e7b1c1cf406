#pragma once
// The Waypoints and Mode commands of the layout (docs/protocol.md) as field inputs.
// One Waypoints packet holds 25 waypoints (2 + 25 × 10 = 252 payload bytes); a longer
// tour goes as a replacing packet followed by appending ones.

#include "protocol/payload_codec.h"
#include "widgets/waypoint_list_widget.h"

#include <QList>

#include <vector>

namespace cairn::console {

constexpr int kWaypointsPerPacket = 25;

/// The inputs of the Waypoints packets for a tour, in sending order; an empty tour is one
/// packet that clears the robot's list.
std::vector<FieldInputs> waypointPackets(const QList<widgets::Waypoint> &tour, int perPacket = kWaypointsPerPacket);

enum class ControlMode { Manual = 0, SemiAutonomous = 1, Autonomous = 2 };
FieldInputs modeInputs(ControlMode mode);

}  // namespace cairn::console
