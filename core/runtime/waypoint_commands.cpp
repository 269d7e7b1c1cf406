#include "runtime/waypoint_commands.h"

namespace cairn::runtime {

FieldInputs modeInputs(ControlMode mode) { return {{"mode", {double(static_cast<int>(mode))}}}; }

}  // namespace cairn::runtime
