#include "protocol/command_hazard.h"

namespace cairn {

namespace {
// The first value the form gives a field, if any.
std::optional<double> inputValue(const FieldInputs &inputs, std::string_view field) {
  const auto it = inputs.find(field);
  if (it == inputs.end() || it->second.empty()) return std::nullopt;
  return it->second.front();
}

std::string moduleWords(const ProtocolLayout *layout, int module) {
  if (layout)
    if (const ModuleLayout *m = layout->module(static_cast<uint8_t>(module))) return "the " + m->title + " module";
  return "module " + std::to_string(module);
}

// The communication module carries every command and report; named by its layout name, as
// the firmware's module table does (SPEC §3: module 1).
bool isCommunication(const ProtocolLayout *layout, int module) {
  if (layout)
    if (const ModuleLayout *m = layout->module(static_cast<uint8_t>(module))) return m->name == "communication";
  return module == 1;
}
}  // namespace

std::optional<std::string> commandHazard(const PacketLayout &packet, const FieldInputs &inputs,
                                         const ProtocolLayout *layout) {
  if (packet.kind != PacketKind::Command) return std::nullopt;
  if (packet.role == ModuleRole::UpdateSettings) {
    if (inputValue(inputs, "enable").value_or(1.0) != 0.0) return std::nullopt;
    if (isCommunication(layout, packet.module))
      return "switches the robot's communication off: it will neither hear nor answer the console until it is "
             "restarted";
    return "switches " + moduleWords(layout, packet.module) + " off: it stops measuring and reporting";
  }
  if (packet.name == "DefaultModuleSettings") {
    const int module = static_cast<int>(inputValue(inputs, "module").value_or(0.0));
    if (module == 0) return std::string("restores the factory settings of every module, overwriting the robot's own");
    return "restores the factory settings of " + moduleWords(layout, module) + ", overwriting the robot's own";
  }
  if (packet.name == "Mode" && inputValue(inputs, "mode").value_or(-1.0) == 0.0)
    return std::string("switches the robot to manual: a tour it is driving is cancelled");
  return std::nullopt;
}

}  // namespace cairn
