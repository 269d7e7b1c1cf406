#pragma once
// Protocol layouts are data (SPEC §2, Fig. 5.11): per packet type and direction an
// ordered list of fields. This header is the in-memory form; layout_loader.h reads files.

#include "protocol/packet.h"

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cairn {

enum class FieldType : uint8_t { U8, I8, U16, I16, U32, I32, F32 };
std::string_view toString(FieldType type);
std::optional<FieldType> fieldTypeFromString(std::string_view name);
std::size_t wireSize(FieldType type);
bool isInteger(FieldType type);
/// Smallest and largest raw value the wire type holds.
std::pair<double, double> rawRange(FieldType type);

/// How many times a field repeats.
enum class FieldCount : uint8_t {
  One,      ///< a single value
  Fixed,    ///< `fixedCount` values
  ByField,  ///< as many as an earlier integer field says
  Rest,     ///< as many as the remaining payload holds (last field only)
};

struct FieldSpec {
  std::string name;
  FieldType type = FieldType::U8;
  double scale = 1.0;  ///< value = raw * scale
  std::string unit;
  std::optional<double> min, max;  ///< accepted range in scaled units (settings)
  std::string description;
  std::vector<std::pair<int64_t, std::string>> enumNames;  ///< raw value → name
  FieldCount count = FieldCount::One;
  int fixedCount = 1;
  std::string countField;           ///< for FieldCount::ByField
  std::vector<FieldSpec> children;  ///< non-empty: a group repeated as a whole

  bool isGroup() const { return !children.empty(); }
  bool isRepeated() const { return count != FieldCount::One; }
  /// Bytes of one element (a group: all its children once).
  std::size_t elementSize() const;
  std::string enumName(int64_t raw) const;
};

/// Numbering of the module packets and of the general commands (docs/protocol.md).
namespace packet_type {
constexpr uint8_t kBootUp = 0x01;
constexpr uint8_t kAck = 0x02;
constexpr uint8_t kError = 0x03;
constexpr uint8_t kModuleSettingsBase = 0x10;  ///< report: settings of module m at 0x10 + m
constexpr uint8_t kModuleDataBase = 0x30;      ///< report: data of module m at 0x30 + m
constexpr uint8_t kUpdateSettingsBase = 0x70;  ///< command: new settings of module m
constexpr uint8_t kDefaultModuleSettings = 0x50;
constexpr uint8_t kGetModuleSettings = 0x51;
constexpr uint8_t kGetModuleData = 0x52;
/// Settings reports 0x10 + m must stay below the data reports at 0x30, and BootUp's
/// module_mask (u32) has a bit per module.
constexpr uint8_t kMaxModuleId = 31;
}  // namespace packet_type

/// What part a packet plays for a module, if any.
enum class ModuleRole : uint8_t { None, Settings, Data, UpdateSettings };

struct PacketLayout {
  uint8_t type = 0;
  PacketKind kind = PacketKind::Report;
  std::string name;
  std::string description;
  uint8_t module = 0;  ///< module ID for module packets, else 0
  ModuleRole role = ModuleRole::None;
  std::vector<FieldSpec> fields;

  const FieldSpec *field(std::string_view fieldName) const;
};

struct ModuleLayout {
  uint8_t id = 0;
  std::string name;                 ///< snake_case, e.g. dead_reckoning
  std::string title;                ///< for people, e.g. "Dead reckoning"
  std::vector<FieldSpec> settings;  ///< module-specific; the general four come first on the wire
  std::vector<FieldSpec> data;
};

/// The four general settings every module starts with (SPEC §3, Table 5.2).
const std::vector<FieldSpec> &generalModuleSettings();
/// "dead_reckoning" → "DeadReckoning".
std::string camelCase(std::string_view snake);

/// A robot's whole protocol. Immutable once built; shared between threads by const pointer.
class ProtocolLayout {
 public:
  std::string name;
  int version = 1;
  std::string description;

  /// Adds a module and expands it into its settings, data and update packets.
  /// Returns an error message, empty on success.
  std::string addModule(ModuleLayout module);
  /// Adds one packet; fails when its (kind, type) or name is taken.
  std::string addPacket(PacketLayout packet);

  const PacketLayout *find(PacketKind kind, uint8_t type) const;
  const PacketLayout *findByName(std::string_view name) const;
  const ModuleLayout *module(uint8_t id) const;
  const ModuleLayout *moduleByName(std::string_view name) const;
  const std::vector<ModuleLayout> &modules() const { return modules_; }
  const std::vector<PacketLayout> &packets() const { return packets_; }

 private:
  std::vector<ModuleLayout> modules_;
  std::vector<PacketLayout> packets_;
  std::array<int16_t, 256> reportIndex_ = filledIndex();
  std::array<int16_t, 256> commandIndex_ = filledIndex();
  static std::array<int16_t, 256> filledIndex();
};

using ProtocolLayoutPtr = std::shared_ptr<const ProtocolLayout>;

}  // namespace cairn
