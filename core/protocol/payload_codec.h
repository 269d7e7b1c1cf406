#pragma once
// Turns payload bytes into named, scaled values by a PacketLayout, and back.
// Repeated groups come out as one array per child, named "group.child".

#include "protocol/protocol_layout.h"

#include <cmath>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace cairn {

struct FieldValue {
  std::string name;
  const FieldSpec *spec = nullptr;  ///< points into the layout, which outlives the value
  std::vector<double> values;       ///< scaled; one value unless repeated
  bool repeated = false;

  double value() const { return values.empty() ? 0.0 : values.front(); }
};

struct DecodedPayload {
  std::vector<FieldValue> fields;
  std::string error;  ///< empty when the payload matched the layout

  bool ok() const { return error.empty(); }
  const FieldValue *find(std::string_view name) const;
  double value(std::string_view name, double fallback = 0.0) const;
  /// The robot's clock [s] a report was taken at: its `time` field (dead reckoning, IMU,
  /// and from layout version 2 the laser, depth and landmark reports); NaN without one.
  double deviceTime() const { return value("time", std::numeric_limits<double>::quiet_NaN()); }
};

/// Whether two fragments of one scan or cloud carry the same acquisition time (both none,
/// or equal): fragments of different acquisitions under one id contradict each other.
inline bool sameDeviceTime(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

/// Where a decoded field's bytes lie in the payload: [begin, end) for fields[field]. A
/// plain field is one run; a group's child has one run per element, interleaved with its
/// siblings'.
struct FieldBytes {
  std::size_t field = 0;
  std::size_t begin = 0;
  std::size_t end = 0;
};

/// With `bytes`, also says where each field's bytes are (the packet debugger highlights
/// them); the runs of the fields decoded before an error are kept.
DecodedPayload decodePayload(const PacketLayout &layout, std::span<const uint8_t> payload,
                             std::vector<FieldBytes> *bytes = nullptr);

/// Field values by name; a single value is a one-element vector. A count field may be
/// left out: it is taken from the length of the arrays it counts.
using FieldInputs = std::map<std::string, std::vector<double>, std::less<>>;

struct EncodedPayload {
  std::vector<uint8_t> bytes;
  std::string error;
  bool ok() const { return error.empty(); }
};

/// Encodes values; fails (with the field named) when one is missing, not finite or does
/// not fit its wire type, or when the payload would exceed 253 bytes.
EncodedPayload encodePayload(const PacketLayout &layout, const FieldInputs &inputs);

/// Values outside the layout's min/max, one message per violation.
std::vector<std::string> rangeViolations(const PacketLayout &layout, const FieldInputs &inputs);

/// A value as text with as many decimals as its scale carries (0.001 → 3), so 1.234
/// prints as "1.234", not "1.2340000000000002"; f32 values with 7 significant digits.
std::string formatValue(const FieldSpec &spec, double value);

/// The inputs that reproduce a decoded payload (decoded → edited → encoded).
FieldInputs toInputs(const DecodedPayload &decoded);

}  // namespace cairn
