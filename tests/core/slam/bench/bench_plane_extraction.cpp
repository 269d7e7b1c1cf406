// Depth pipeline benchmark (issue #4 "Must show"): plane extraction from a 640×480 depth
// frame by RANSAC and by the randomized Hough transform (target 30 ms per frame, all
// planes), reported as ms per frame and points per second; also 320×240. The frame is the
// synthetic room of tests/core/slam/plane_test_helpers.h: a tilted front wall, a side wall and the
// floor in view, ray noise σ(r) = 3 mm + 2.5 mm/m² r², 5 % outliers.

#include "slam/plane_extractor.h"
#include "core/slam/plane_test_helpers.h"

#include <benchmark/benchmark.h>

using namespace cairn::slam;
using namespace cairn::slam::test;

namespace {

void extraction(benchmark::State &state, PlaneMethod method, bool organised) {
  DepthCamera cam;
  cam.width = static_cast<int>(state.range(0));
  cam.height = cam.width * 3 / 4;
  PlaneExtractionOptions o;
  o.method = method;
  std::vector<std::vector<Eigen::Vector3f>> frames;
  for (unsigned s = 1; s <= 4; ++s) {
    std::mt19937_64 rng(s);
    frames.push_back(depthFrame(cam, roomInSensorFrame(), o.noise, 0.05, rng));
  }
  PlaneExtractor ex(o);  // the Hough accumulator (≈ 20 MB) is allocated once, not per frame
  size_t k = 0;
  long planes = 0;
  for (auto _ : state) {
    const auto &frame = frames[k++ % frames.size()];
    const auto found = organised ? ex.extract(frame, cam.width) : ex.extract(frame);
    planes += static_cast<long>(found.size());
    benchmark::DoNotOptimize(found.data());
  }
  const double points = static_cast<double>(cam.width * cam.height);
  state.counters["points/s"] = benchmark::Counter(points * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["planes/frame"] = static_cast<double>(planes) / static_cast<double>(state.iterations());
  state.counters["samples/frame"] = static_cast<double>(ex.stats().samples) / static_cast<double>(ex.stats().frames);
  state.counters["cells reset/frame"] =
      static_cast<double>(ex.stats().accumulatorResets) / static_cast<double>(ex.stats().frames);
}

}  // namespace

// "organised": extract(cloud, width), the depth image's pixel grid is known (3×3 means for the
// sampled points); "unorganised": extract(cloud), the same points as a plain cloud.
BENCHMARK_CAPTURE(extraction, ransac_organised, PlaneMethod::Ransac, true)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(extraction, hough_organised, PlaneMethod::RandomizedHough, true)
    ->Arg(320)
    ->Arg(640)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(extraction, ransac_unorganised, PlaneMethod::Ransac, false)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(extraction, hough_unorganised, PlaneMethod::RandomizedHough, false)
    ->Arg(320)
    ->Arg(640)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
