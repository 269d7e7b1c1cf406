// Arbitrary bytes as layout JSON through parseLayout. A layout that loads must write out
// and load back to the same JSON, and every packet of it must encode a payload of zeros
// (repeated fields empty), decode it back to zeros, and decode buffers of zeros and of
// 0xFF bytes of any length up to a frame without reading outside them.
#include "fuzz/layout_loader_fuzz.h"

#include "protocol/layout_loader.h"
#include "protocol/payload_codec.h"

#include <cmath>
#include <cstdlib>
#include <vector>

using namespace cairn;

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

// Zeros for every field the encoder needs; fields and groups repeated by a count field or
// to the rest of the payload left empty.
FieldInputs zeroInputs(const PacketLayout &packet) {
  FieldInputs inputs;
  for (const FieldSpec &f : packet.fields) {
    if (f.isGroup()) {
      // A group without a count is there once.
      const std::size_t n = f.count == FieldCount::One     ? 1
                            : f.count == FieldCount::Fixed ? static_cast<std::size_t>(f.fixedCount)
                                                           : 0;
      for (const FieldSpec &c : f.children)
        inputs[f.name + "." + c.name] =
            std::vector<double>(n * (c.count == FieldCount::Fixed ? static_cast<std::size_t>(c.fixedCount) : 1), 0.0);
    } else if (f.count == FieldCount::One) {
      inputs[f.name] = {0.0};
    } else if (f.count == FieldCount::Fixed) {
      inputs[f.name] = std::vector<double>(static_cast<std::size_t>(f.fixedCount), 0.0);
    } else {
      inputs[f.name] = {};
    }
  }
  return inputs;
}

void checkPacket(const PacketLayout &packet) {
  const EncodedPayload encoded = encodePayload(packet, zeroInputs(packet));
  // Only the 253-byte frame limit may refuse zeros (fixed groups can add up past it).
  check(encoded.ok() || encoded.error.find("exceeds") != std::string::npos);
  if (encoded.ok()) {
    check(encoded.bytes.size() <= frame::kMaxPayload);
    const DecodedPayload decoded = decodePayload(packet, encoded.bytes);
    check(decoded.ok());
    for (const FieldValue &v : decoded.fields)
      for (double x : v.values) check(x == 0.0);
    const EncodedPayload again = encodePayload(packet, toInputs(decoded));
    check(again.ok() && again.bytes == encoded.bytes);
  }
  // The decoder on bytes of every length: an error or values, never a read past the end.
  for (const uint8_t fillByte : {uint8_t{0x00}, uint8_t{0xFF}})
    for (std::size_t n = 0; n <= frame::kMaxPayload; n += 1 + n / 8) {
      const std::vector<uint8_t> bytes(n, fillByte);
      const DecodedPayload d = decodePayload(packet, bytes);
      if (!d.ok()) continue;
      for (const FieldValue &v : d.fields) {
        check(v.spec != nullptr);
        for (double x : v.values) {
          if (v.spec->type != FieldType::F32) check(std::isfinite(x));
          formatValue(*v.spec, x);
        }
      }
    }
}

}  // namespace

int cairnFuzzLayoutLoader(const uint8_t *data, size_t size) {
  const QByteArray json(reinterpret_cast<const char *>(data), static_cast<qsizetype>(size));
  const LayoutLoadResult r = parseLayout(json, QStringLiteral("fuzz"));
  if (!r.ok()) {
    check(r.error.startsWith(QLatin1String("fuzz: ")));  // errors name the source
    return 0;
  }
  check(r.error.isEmpty() && !r.layout->packets().empty());
  for (const PacketLayout &packet : r.layout->packets()) {
    check(r.layout->find(packet.kind, packet.type) == &packet);
    checkPacket(packet);
  }
  // What the loader accepted, the writer writes so that it loads again unchanged.
  const QByteArray text = layoutToJson(*r.layout);
  const LayoutLoadResult again = parseLayout(text, QStringLiteral("again"));
  check(again.ok() && again.layout->packets().size() == r.layout->packets().size());
  check(layoutToJson(*again.layout) == text);
  return 0;
}
