#include "protocol/payload_codec.h"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace cairn {

const FieldValue *DecodedPayload::find(std::string_view name) const {
  for (const auto &f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

double DecodedPayload::value(std::string_view name, double fallback) const {
  const FieldValue *f = find(name);
  return f && !f->values.empty() ? f->values.front() : fallback;
}

namespace {

// Raw little-endian read of one element; the caller has checked the length.
double readRaw(FieldType type, const uint8_t *p) {
  switch (type) {
    case FieldType::U8: return p[0];
    case FieldType::I8: return static_cast<int8_t>(p[0]);
    case FieldType::U16: return static_cast<uint16_t>(p[0] | p[1] << 8);
    case FieldType::I16: return static_cast<int16_t>(static_cast<uint16_t>(p[0] | p[1] << 8));
    case FieldType::U32: return static_cast<uint32_t>(p[0] | p[1] << 8 | p[2] << 16 | static_cast<uint32_t>(p[3]) << 24);
    case FieldType::I32:
      return static_cast<int32_t>(static_cast<uint32_t>(p[0] | p[1] << 8 | p[2] << 16 | static_cast<uint32_t>(p[3]) << 24));
    case FieldType::F32: {
      const uint32_t bits = static_cast<uint32_t>(p[0] | p[1] << 8 | p[2] << 16 | static_cast<uint32_t>(p[3]) << 24);
      return std::bit_cast<float>(bits);
    }
  }
  return 0;
}

void writeRaw(FieldType type, double raw, std::vector<uint8_t> &out) {
  uint32_t bits = 0;
  if (type == FieldType::F32) {
    bits = std::bit_cast<uint32_t>(static_cast<float>(raw));
  } else {
    bits = static_cast<uint32_t>(static_cast<int64_t>(raw));
  }
  for (std::size_t i = 0; i < wireSize(type); ++i) out.push_back(static_cast<uint8_t>(bits >> (8 * i)));
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

struct Reader {
  std::span<const uint8_t> bytes;
  std::size_t pos = 0;
  std::size_t left() const { return bytes.size() - pos; }
};

// Element count of a repeated field, from the values decoded (or given) so far.
std::optional<std::size_t> repeatCount(const FieldSpec &f, const std::vector<FieldValue> &sofar, std::size_t bytesLeft,
                                       std::string &error) {
  switch (f.count) {
    case FieldCount::One: return 1;
    case FieldCount::Fixed: return static_cast<std::size_t>(f.fixedCount);
    case FieldCount::ByField:
      for (const auto &v : sofar)
        if (v.name == f.countField) return static_cast<std::size_t>(v.value());
      error = "field '" + f.name + "' counts by '" + f.countField + "', which is not decoded before it";
      return std::nullopt;
    case FieldCount::Rest: {
      const std::size_t size = f.elementSize();
      if (size == 0 || bytesLeft % size != 0) {
        error = "field '" + f.name + "': " + std::to_string(bytesLeft) + " bytes left is not a whole number of " +
                std::to_string(size) + "-byte elements";
        return std::nullopt;
      }
      return bytesLeft / size;
    }
  }
  return std::nullopt;
}

}  // namespace

DecodedPayload decodePayload(const PacketLayout &layout, std::span<const uint8_t> payload, std::vector<FieldBytes> *bytes) {
  DecodedPayload out;
  Reader r{payload};
  for (const auto &f : layout.fields) {
    auto n = repeatCount(f, out.fields, r.left(), out.error);
    if (!n) return out;
    const std::size_t need = *n * f.elementSize();
    if (need > r.left()) {
      out.error = "payload of " + std::to_string(payload.size()) + " bytes ends inside field '" + f.name + "' (needs " +
                  std::to_string(need) + " more bytes at offset " + std::to_string(r.pos) + ")";
      return out;
    }
    if (!f.isGroup()) {
      FieldValue v{f.name, &f, {}, f.isRepeated()};
      v.values.reserve(*n);
      if (bytes && *n > 0) bytes->push_back({out.fields.size(), r.pos, r.pos + need});
      for (std::size_t i = 0; i < *n; ++i, r.pos += wireSize(f.type))
        v.values.push_back(readRaw(f.type, r.bytes.data() + r.pos) * f.scale);
      out.fields.push_back(std::move(v));
      continue;
    }
    const std::size_t first = out.fields.size();
    for (const auto &c : f.children) out.fields.push_back(FieldValue{f.name + "." + c.name, &c, {}, true});
    for (std::size_t i = 0; i < *n; ++i) {
      for (std::size_t ci = 0; ci < f.children.size(); ++ci) {
        const auto &c = f.children[ci];
        const std::size_t reps = c.count == FieldCount::Fixed ? static_cast<std::size_t>(c.fixedCount) : 1;
        if (bytes) bytes->push_back({first + ci, r.pos, r.pos + reps * wireSize(c.type)});
        for (std::size_t k = 0; k < reps; ++k, r.pos += wireSize(c.type))
          out.fields[first + ci].values.push_back(readRaw(c.type, r.bytes.data() + r.pos) * c.scale);
      }
    }
  }
  if (r.left() != 0)
    out.error = "payload has " + std::to_string(r.left()) + " bytes more than the layout of '" + layout.name + "' describes (" +
                std::to_string(payload.size()) + " bytes in all)";
  return out;
}

namespace {

bool encodeValue(const FieldSpec &spec, const std::string &label, double value, std::vector<uint8_t> &out, std::string &error) {
  if (!std::isfinite(value)) {
    error = "field '" + label + "': value is not a finite number";
    return false;
  }
  double raw = value / spec.scale;
  if (isInteger(spec.type)) raw = std::round(raw);
  const auto [lo, hi] = rawRange(spec.type);
  if (raw < lo || raw > hi) {
    error = "field '" + label + "': " + formatNumber(value) + " does not fit " + std::string(toString(spec.type)) +
            " with scale " + formatNumber(spec.scale) + " (raw " + formatNumber(raw) + ")";
    return false;
  }
  writeRaw(spec.type, raw, out);
  return true;
}

const std::vector<double> *lookup(const FieldInputs &inputs, const std::string &name) {
  auto it = inputs.find(name);
  return it == inputs.end() ? nullptr : &it->second;
}

// Number of elements the caller gave for a repeated field (a group: its first child).
std::optional<std::size_t> givenLength(const FieldSpec &f, const FieldInputs &inputs) {
  const std::string key = f.isGroup() ? f.name + "." + f.children.front().name : f.name;
  const auto *v = lookup(inputs, key);
  if (!v) return std::nullopt;
  if (f.isGroup()) {
    const std::size_t reps = f.children.front().count == FieldCount::Fixed ? f.children.front().fixedCount : 1;
    return v->size() / reps;
  }
  return v->size();
}

}  // namespace

EncodedPayload encodePayload(const PacketLayout &layout, const FieldInputs &inputs) {
  EncodedPayload out;
  std::map<std::string, std::size_t, std::less<>> counted;  // count field → elements it counts
  for (const auto &f : layout.fields)
    if (f.count == FieldCount::ByField)
      if (auto n = givenLength(f, inputs)) counted[f.countField] = *n;

  for (const auto &f : layout.fields) {
    std::size_t n = 1;
    if (f.count == FieldCount::Fixed) n = static_cast<std::size_t>(f.fixedCount);
    if (f.count == FieldCount::ByField || f.count == FieldCount::Rest) n = givenLength(f, inputs).value_or(0);
    if (f.count == FieldCount::ByField) {
      const auto *given = lookup(inputs, f.countField);
      if (given && !given->empty() && static_cast<std::size_t>(given->front()) != n) {
        out.error = "field '" + f.countField + "' says " + formatNumber(given->front()) + " but '" + f.name + "' has " +
                    std::to_string(n) + " elements";
        return out;
      }
    }
    if (!f.isGroup()) {
      const auto *values = lookup(inputs, f.name);
      std::vector<double> derived;
      if (!values) {
        if (auto it = counted.find(f.name); it != counted.end()) {
          derived = {static_cast<double>(it->second)};
          values = &derived;
        } else if (f.isRepeated() && n == 0) {
          values = &derived;
        } else {
          out.error = "field '" + f.name + "' is missing";
          return out;
        }
      }
      if (values->size() != n) {
        out.error = "field '" + f.name + "' needs " + std::to_string(n) + " values, got " + std::to_string(values->size());
        return out;
      }
      for (double v : *values)
        if (!encodeValue(f, f.name, v, out.bytes, out.error)) return out;
      continue;
    }
    std::vector<const std::vector<double> *> columns;
    for (const auto &c : f.children) {
      const std::string key = f.name + "." + c.name;
      const auto *col = lookup(inputs, key);
      const std::size_t reps = c.count == FieldCount::Fixed ? static_cast<std::size_t>(c.fixedCount) : 1;
      if ((!col && n > 0) || (col && col->size() != n * reps)) {
        out.error = "field '" + key + "' needs " + std::to_string(n * reps) + " values";
        return out;
      }
      columns.push_back(col);
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t ci = 0; ci < f.children.size(); ++ci) {
        const auto &c = f.children[ci];
        const std::size_t reps = c.count == FieldCount::Fixed ? static_cast<std::size_t>(c.fixedCount) : 1;
        for (std::size_t k = 0; k < reps; ++k)
          if (!encodeValue(c, f.name + "." + c.name, (*columns[ci])[i * reps + k], out.bytes, out.error)) return out;
      }
  }
  if (out.bytes.size() > frame::kMaxPayload)
    out.error = "payload of " + std::to_string(out.bytes.size()) + " bytes exceeds the 253 bytes of one frame";
  return out;
}

std::vector<std::string> rangeViolations(const PacketLayout &layout, const FieldInputs &inputs) {
  std::vector<std::string> problems;
  auto check = [&](const FieldSpec &spec, const std::string &key) {
    const auto *values = lookup(inputs, key);
    if (!values) return;
    for (double v : *values) {
      if ((spec.min && v < *spec.min) || (spec.max && v > *spec.max)) {
        problems.push_back(key + " = " + formatNumber(v) + " is outside " + formatNumber(spec.min.value_or(-INFINITY)) + " … " +
                           formatNumber(spec.max.value_or(INFINITY)) + (spec.unit.empty() ? "" : " " + spec.unit));
        return;
      }
    }
  };
  for (const auto &f : layout.fields) {
    if (f.isGroup())
      for (const auto &c : f.children) check(c, f.name + "." + c.name);
    else
      check(f, f.name);
  }
  return problems;
}

std::string formatValue(const FieldSpec &spec, double value) {
  if (!std::isfinite(value)) return std::isnan(value) ? "NaN" : (value > 0 ? "Infinity" : "-Infinity");
  char buf[64];
  if (spec.type == FieldType::F32) {
    std::snprintf(buf, sizeof buf, "%.7g", value);
  } else {
    const double digits = std::ceil(-std::log10(std::abs(spec.scale)) - 1e-9);
    const int decimals = digits > 0 ? static_cast<int>(std::min(digits, 12.0)) : 0;
    if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;  // no "-0.000"
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  }
  return buf;
}

FieldInputs toInputs(const DecodedPayload &decoded) {
  FieldInputs inputs;
  for (const auto &f : decoded.fields) inputs[f.name] = f.values;
  return inputs;
}

}  // namespace cairn
