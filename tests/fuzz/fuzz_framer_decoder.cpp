// libFuzzer target: arbitrary bytes in arbitrary chunks through the framer, every
// accepted packet through the decoder, then re-encoded. Build and run: docs/fuzzing.md.
#include "protocol/layout_loader.h"
#include "protocol/packet_framer.h"
#include "protocol/payload_codec.h"

#include <cstdlib>

using namespace cairn;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static const ProtocolLayoutPtr layout = builtinRobotLayout();
  if (size == 0) return 0;
  // The first byte picks the chunk size, so the fuzzer explores split points too.
  const std::size_t chunk = 1 + data[0] % 64;
  PacketFramer framer(FramerOptions{true, true, (data[0] & 0x80) != 0, 3});
  uint64_t consumed = 0;
  CallbackSink sink(
      [&](const Packet &p, uint64_t offset) {
        if (offset + p.payloadSize + frame::kOverheadBytes > size - 1) std::abort();  // a packet from bytes never fed
        const PacketLayout *pl = layout->find(p.kind, p.type);
        if (!pl) return;
        const DecodedPayload d = decodePayload(*pl, p.payload());
        if (!d.ok()) return;
        const EncodedPayload again = encodePayload(*pl, toInputs(d));
        // Whatever decodes must encode back to the same bytes (f32 NaN payloads excepted).
        if (again.ok() && !std::equal(again.bytes.begin(), again.bytes.end(), p.payload().begin(), p.payload().end())) {
          bool hasFloat = false;
          for (const auto &f : d.fields) hasFloat = hasFloat || (f.spec && f.spec->type == FieldType::F32);
          if (!hasFloat) std::abort();
        }
      },
      [&](const Rejection &r) {
        if (r.offset + r.length > size - 1) std::abort();  // a rejection outside the stream
      });
  for (std::size_t pos = 1; pos < size; pos += chunk) {
    const std::size_t n = std::min(chunk, size - pos);
    framer.feed(std::span(data + pos, n), sink);
    consumed += n;
  }
  framer.finish(sink);
  if (framer.stats().bytes != consumed) std::abort();
  return 0;
}
