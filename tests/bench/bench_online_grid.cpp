// Online occupancy grid (issue 15): the cost of inserting one 361-beam laser scan (180°,
// ranges 1–8 m) into a 5 cm grid of 20 × 20 m, of an 8-cone ultrasonic ring, and of
// re-inserting scans after a pose correction (subtract, insert again), per scan.
// Target: ≤ 1 ms per laser scan on one core.
#include "maps/online_grid.h"

#include <benchmark/benchmark.h>

#include <numbers>
#include <random>

namespace {

using namespace cairn::maps;

constexpr double kRes = 0.05;
constexpr int kSide = 400;  // 20 m at 5 cm

struct Sample {
  RobotPose pose;
  RangeScan scan;
};

// Scans from poses near the grid's middle (so 8 m beams stay on the grid), random ranges.
std::vector<Sample> laserSamples(int n) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> where(7.0, 13.0), heading(-std::numbers::pi, std::numbers::pi), range(1.0, 8.0);
  std::vector<Sample> out;
  for (int i = 0; i < n; ++i) {
    Sample s{{where(rng), where(rng), heading(rng)}, {-0.5 * std::numbers::pi, std::numbers::pi / 360.0, {}}};
    for (int b = 0; b < 361; ++b) s.scan.ranges.push_back(static_cast<float>(range(rng)));
    out.push_back(std::move(s));
  }
  return out;
}

const RangeSensor kLaser{{0.1, 0.0, 0.0}, laserModel(20.0, 0.01)};

void BM_InsertLaserScan(benchmark::State &state) {
  const std::vector<Sample> samples = laserSamples(64);
  OnlineGrid grid(kSide, kSide, kRes);
  std::size_t i = 0;
  for (auto _ : state) {
    if (i % 512 == 511) {  // a fresh grid now and then, so the kept scans do not pile up
      state.PauseTiming();
      grid = OnlineGrid(kSide, kSide, kRes);
      state.ResumeTiming();
    }
    const Sample &s = samples[i++ % samples.size()];
    benchmark::DoNotOptimize(grid.insertScan(1, double(i), s.pose, kLaser, s.scan));
  }
  state.counters["beams"] = 361;
  state.counters["scans_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InsertLaserScan)->Unit(benchmark::kMicrosecond);

void BM_InsertUltrasonicRing(benchmark::State &state) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> where(7.0, 13.0), range(0.3, 3.0);
  const RangeSensor sonar{{}, ultrasonicModel()};
  std::vector<Sample> samples;
  for (int i = 0; i < 64; ++i) {
    Sample s{{where(rng), where(rng), 0.1 * i}, {0.0, std::numbers::pi / 4, {}}};
    for (int b = 0; b < 8; ++b) s.scan.ranges.push_back(static_cast<float>(range(rng)));
    samples.push_back(std::move(s));
  }
  OnlineGrid grid(kSide, kSide, kRes);
  std::size_t i = 0;
  for (auto _ : state) {
    if (i % 4096 == 4095) {
      state.PauseTiming();
      grid = OnlineGrid(kSide, kSide, kRes);
      state.ResumeTiming();
    }
    const Sample &s = samples[i++ % samples.size()];
    benchmark::DoNotOptimize(grid.insertScan(1, double(i), s.pose, sonar, s.scan));
  }
}
BENCHMARK(BM_InsertUltrasonicRing)->Unit(benchmark::kMicrosecond);

// A loop closure moves every one of the robot's 200 kept scans; each call alternates the
// trajectory between two versions 5 cm and 1° apart, so every scan is re-inserted.
void BM_ReinsertAfterCorrection(benchmark::State &state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<Sample> samples = laserSamples(n);
  OnlineGrid grid(kSide, kSide, kRes);
  std::vector<TimedPose> a, b;
  for (int k = 0; k < n; ++k) {
    grid.insertScan(1, k, samples[k].pose, kLaser, samples[k].scan);
    a.push_back({double(k), samples[k].pose});
    RobotPose p = samples[k].pose;
    p.x += 0.05;
    p.theta += std::numbers::pi / 180.0;
    b.push_back({double(k), p});
  }
  bool flip = true;
  std::size_t moved = 0;
  for (auto _ : state) {
    moved += grid.reinsert(1, flip ? b : a).moved;
    flip = !flip;
  }
  state.counters["scans"] = n;
  // Seconds per re-inserted scan (subtract + insert), printed with an SI prefix (m = ms, u = µs).
  state.counters["per_scan"] = benchmark::Counter(double(moved), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ReinsertAfterCorrection)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
