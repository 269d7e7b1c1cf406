#include "waypoint_commands.h"

namespace cairn::console {

FieldInputs modeInputs(ControlMode mode) { return {{"mode", {double(static_cast<int>(mode))}}}; }

}  // namespace cairn::console
