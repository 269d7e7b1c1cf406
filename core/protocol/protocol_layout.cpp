#include "protocol/protocol_layout.h"

#include <algorithm>
#include <cctype>
#include <limits>

namespace cairn {

std::string_view toString(FieldType type) {
  switch (type) {
    case FieldType::U8: return "u8";
    case FieldType::I8: return "i8";
    case FieldType::U16: return "u16";
    case FieldType::I16: return "i16";
    case FieldType::U32: return "u32";
    case FieldType::I32: return "i32";
    case FieldType::F32: return "f32";
  }
  return "?";
}

std::optional<FieldType> fieldTypeFromString(std::string_view name) {
  for (auto t : {FieldType::U8, FieldType::I8, FieldType::U16, FieldType::I16, FieldType::U32, FieldType::I32, FieldType::F32})
    if (toString(t) == name) return t;
  return std::nullopt;
}

std::size_t wireSize(FieldType type) {
  switch (type) {
    case FieldType::U8:
    case FieldType::I8: return 1;
    case FieldType::U16:
    case FieldType::I16: return 2;
    case FieldType::U32:
    case FieldType::I32:
    case FieldType::F32: return 4;
  }
  return 1;
}

bool isInteger(FieldType type) { return type != FieldType::F32; }

std::pair<double, double> rawRange(FieldType type) {
  switch (type) {
    case FieldType::U8: return {0, 255};
    case FieldType::I8: return {-128, 127};
    case FieldType::U16: return {0, 65535};
    case FieldType::I16: return {-32768, 32767};
    case FieldType::U32: return {0, 4294967295.0};
    case FieldType::I32: return {-2147483648.0, 2147483647.0};
    case FieldType::F32: return {-std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
  }
  return {0, 0};
}

std::size_t FieldSpec::elementSize() const {
  if (!isGroup()) return wireSize(type);
  std::size_t total = 0;
  for (const auto &child : children) total += child.elementSize() * (child.count == FieldCount::Fixed ? child.fixedCount : 1);
  return total;
}

std::string FieldSpec::enumName(int64_t raw) const {
  for (const auto &[value, label] : enumNames)
    if (value == raw) return label;
  return {};
}

const FieldSpec *PacketLayout::field(std::string_view fieldName) const {
  for (const auto &f : fields)
    if (f.name == fieldName) return &f;
  return nullptr;
}

const std::vector<FieldSpec> &generalModuleSettings() {
  static const std::vector<FieldSpec> general = [] {
    auto make = [](const char *name, double lo, double hi, const char *what) {
      FieldSpec f;
      f.name = name;
      f.type = FieldType::U8;
      f.min = lo;
      f.max = hi;
      f.description = what;
      return f;
    };
    return std::vector<FieldSpec>{
        make("enable", 0, 1, "module on/off"),
        make("scan_interval", 1, 255, "system ticks between processing runs"),
        make("auto_report", 0, 1, "periodic report on/off"),
        make("report_interval", 1, 255, "system ticks between periodic reports"),
    };
  }();
  return general;
}

std::string camelCase(std::string_view snake) {
  std::string out;
  bool upper = true;
  for (char c : snake) {
    if (c == '_') {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out;
}

std::array<int16_t, 256> ProtocolLayout::filledIndex() {
  std::array<int16_t, 256> a{};
  a.fill(-1);
  return a;
}

std::string ProtocolLayout::addPacket(PacketLayout packet) {
  auto &index = packet.kind == PacketKind::Report ? reportIndex_ : commandIndex_;
  if (index[packet.type] >= 0)
    return std::string(toString(packet.kind)) + " type " + std::to_string(packet.type) + " is used twice ('" +
           packets_[static_cast<std::size_t>(index[packet.type])].name + "' and '" + packet.name + "')";
  if (findByName(packet.name)) return "packet name '" + packet.name + "' is used twice";
  index[packet.type] = static_cast<int16_t>(packets_.size());
  packets_.push_back(std::move(packet));
  return {};
}

std::string ProtocolLayout::addModule(ModuleLayout module) {
  if (module.id < 1 || module.id > packet_type::kMaxModuleId)
    return "module '" + module.name + "': id " + std::to_string(module.id) + " is outside 1–" +
           std::to_string(packet_type::kMaxModuleId);
  if (this->module(module.id)) return "module id " + std::to_string(module.id) + " is used twice";
  if (moduleByName(module.name)) return "module name '" + module.name + "' is used twice";
  const std::string base = camelCase(module.name);

  PacketLayout settings;
  settings.kind = PacketKind::Report;
  settings.type = static_cast<uint8_t>(packet_type::kModuleSettingsBase + module.id);
  settings.name = base + "Settings";
  settings.module = module.id;
  settings.role = ModuleRole::Settings;
  settings.fields = generalModuleSettings();
  settings.fields.insert(settings.fields.end(), module.settings.begin(), module.settings.end());

  PacketLayout update = settings;
  update.kind = PacketKind::Command;
  update.type = static_cast<uint8_t>(packet_type::kUpdateSettingsBase + module.id);
  update.name = "Update" + base + "Settings";
  update.role = ModuleRole::UpdateSettings;

  PacketLayout data;
  data.kind = PacketKind::Report;
  data.type = static_cast<uint8_t>(packet_type::kModuleDataBase + module.id);
  data.name = base + "Data";
  data.module = module.id;
  data.role = ModuleRole::Data;
  data.fields = module.data;

  for (auto *p : {&settings, &update, &data})
    if (auto err = addPacket(std::move(*p)); !err.empty()) return err;
  modules_.push_back(std::move(module));
  return {};
}

const PacketLayout *ProtocolLayout::find(PacketKind kind, uint8_t type) const {
  const auto &index = kind == PacketKind::Report ? reportIndex_ : commandIndex_;
  return index[type] < 0 ? nullptr : &packets_[static_cast<std::size_t>(index[type])];
}

const PacketLayout *ProtocolLayout::findByName(std::string_view packetName) const {
  auto it = std::find_if(packets_.begin(), packets_.end(), [&](const auto &p) { return p.name == packetName; });
  return it == packets_.end() ? nullptr : &*it;
}

const ModuleLayout *ProtocolLayout::module(uint8_t id) const {
  auto it = std::find_if(modules_.begin(), modules_.end(), [&](const auto &m) { return m.id == id; });
  return it == modules_.end() ? nullptr : &*it;
}

const ModuleLayout *ProtocolLayout::moduleByName(std::string_view moduleName) const {
  auto it = std::find_if(modules_.begin(), modules_.end(), [&](const auto &m) { return m.name == moduleName; });
  return it == modules_.end() ? nullptr : &*it;
}

}  // namespace cairn
