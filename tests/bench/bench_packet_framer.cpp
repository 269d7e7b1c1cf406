// Framer throughput on a mixed stream: frames of every size, 10 % corrupted, read in
// chunks as a link delivers them. Prints MB/s (bytes_per_second). Target ≥ 200 MB/s.
#include "protocol/packet_framer.h"
#include "protocol/layout_loader.h"
#include "protocol/payload_codec.h"

#include <benchmark/benchmark.h>

#include <random>

using namespace cairn;

namespace {

std::vector<uint8_t> mixedStream(std::size_t bytes, double corruptShare) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<uint8_t> s;
  s.reserve(bytes + 300);
  while (s.size() < bytes) {
    // Sizes like the real traffic: mostly small reports, some laser fragments.
    const int roll = byte(rng);
    const std::size_t n = roll < 150 ? static_cast<std::size_t>(byte(rng) % 32) : roll < 230 ? 64 : 253;
    std::vector<uint8_t> payload(n);
    for (auto &b : payload) b = static_cast<uint8_t>(byte(rng));
    auto f =
        buildFrame(PacketKind::Report, 254, static_cast<uint8_t>(1 + roll % 5), static_cast<uint8_t>(0x31 + roll % 14), payload);
    if (std::uniform_real_distribution<double>(0, 1)(rng) < corruptShare)
      f[2 + static_cast<std::size_t>(byte(rng)) % (f.size() - 2)] ^= 0x5A;
    s.insert(s.end(), f.begin(), f.end());
  }
  return s;
}

class CountingSink final : public FrameSink {
 public:
  void onPacket(const Packet &p, uint64_t) override { payloadBytes += p.payloadSize; }
  void onRejection(const Rejection &) override { ++rejections; }
  uint64_t payloadBytes = 0, rejections = 0;
};

void BM_FramerMixedStream(benchmark::State &state) {
  const auto stream = mixedStream(8u << 20, 0.10);
  const auto chunk = static_cast<std::size_t>(state.range(0));
  CountingSink sink;
  for (auto _ : state) {
    PacketFramer framer;
    for (std::size_t pos = 0; pos < stream.size(); pos += chunk)
      framer.feed(std::span(stream).subspan(pos, std::min(chunk, stream.size() - pos)), sink);
    framer.finish(sink);
    benchmark::DoNotOptimize(sink.payloadBytes);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * stream.size()));
  state.counters["rejected_per_MB"] =
      benchmark::Counter(static_cast<double>(sink.rejections) / static_cast<double>(state.iterations()) / 8.0);
}
BENCHMARK(BM_FramerMixedStream)->Arg(64)->Arg(4096)->Arg(65536)->Unit(benchmark::kMillisecond);

// Framing plus decoding every packet by the robot layout, as the coordinator does.
void BM_FramerAndDecoder(benchmark::State &state) {
  const auto layout = builtinRobotLayout();
  std::mt19937 rng(7);
  std::vector<uint8_t> stream;
  const auto *odo = layout->findByName("DeadReckoningData");
  const auto *compass = layout->findByName("CompassData");
  const auto *laser = layout->findByName("LaserData");
  while (stream.size() < (4u << 20)) {
    const PacketLayout *pl = rng() % 10 < 6 ? odo : rng() % 2 ? compass : laser;
    std::vector<uint8_t> payload(pl == odo ? 26 : pl == compass ? 11 : 9 + 244);
    auto f = buildFrame(PacketKind::Report, 254, 1, pl->type, payload);
    if (rng() % 10 == 0) f[3] ^= 1;
    stream.insert(stream.end(), f.begin(), f.end());
  }
  uint64_t fields = 0;
  for (auto _ : state) {
    PacketFramer framer;
    CallbackSink sink([&](const Packet &p, uint64_t) {
      if (const auto *l = layout->find(p.kind, p.type)) fields += decodePayload(*l, p.payload()).fields.size();
    });
    for (std::size_t pos = 0; pos < stream.size(); pos += 4096)
      framer.feed(std::span(stream).subspan(pos, std::min<std::size_t>(4096, stream.size() - pos)), sink);
    framer.finish(sink);
  }
  benchmark::DoNotOptimize(fields);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * stream.size()));
}
BENCHMARK(BM_FramerAndDecoder)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
