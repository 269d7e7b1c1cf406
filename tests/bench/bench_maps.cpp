// Map benchmarks (issue #7): automatic grid generation and line extraction on a
// 4000 × 4000 px floor plan (40 × 40 m at 1 cm/px). Targets: grid < 0.5 s, lines < 1 s.
#include "maps/automatic_grid.h"
#include "maps/line_extractor.h"
#include "maps/mapinfo_format.h"

#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

namespace {

using namespace cairn::maps;

// An office building: outer wall, a corridor cross, rows of rooms with doors.
const cv::Mat &buildingPlan() {
  static const cv::Mat plan = [] {
    const int size = 4000, wall = 12, room = 500, corridor = 300;
    cv::Mat p(size, size, CV_8UC1, cv::Scalar(255));
    cv::rectangle(p, {0, 0}, {size - 1, size - 1}, cv::Scalar(0), 2 * wall);
    const int c0 = size / 2 - corridor / 2, c1 = size / 2 + corridor / 2;
    for (int a = 0; a < size; a += room) {
      // Room walls perpendicular to the corridors, leaving the corridors open.
      for (int b : {0, c1}) {
        const int end = b == 0 ? c0 : size;
        cv::rectangle(p, {a - wall / 2, b}, {a + wall / 2, end}, cv::Scalar(0), cv::FILLED);
        cv::rectangle(p, {b, a - wall / 2}, {end, a + wall / 2}, cv::Scalar(0), cv::FILLED);
      }
    }
    // Corridor walls with a 90 cm door into every room.
    for (int edge : {c0, c1}) {
      for (int a = 0; a < size; a += room) {
        const int door = a + room / 2;
        cv::rectangle(p, {a, edge - wall / 2}, {door - 45, edge + wall / 2}, cv::Scalar(0), cv::FILLED);
        cv::rectangle(p, {door + 45, edge - wall / 2}, {a + room, edge + wall / 2}, cv::Scalar(0), cv::FILLED);
        cv::rectangle(p, {edge - wall / 2, a}, {edge + wall / 2, door - 45}, cv::Scalar(0), cv::FILLED);
        cv::rectangle(p, {edge - wall / 2, door + 45}, {edge + wall / 2, a + room}, cv::Scalar(0), cv::FILLED);
      }
    }
    cv::rectangle(p, {c0 + wall, c0 + wall}, {c1 - wall, c1 - wall}, cv::Scalar(255), cv::FILLED);  // open crossing
    return p;
  }();
  return plan;
}

void BM_AutomaticGrid4000(benchmark::State &state) {
  AutomaticGridOptions o;
  o.cellWidthCm = o.cellHeightCm = static_cast<double>(state.range(0));
  o.freePercent = 90;
  o.unknownPercent = 40;
  std::size_t cells = 0;
  for (auto _ : state) {
    auto g = automaticGridFromPlan(buildingPlan(), o);
    if (!g) {
      state.SkipWithError(g.error().c_str());
      return;
    }
    cells = g->cellCount();
    benchmark::DoNotOptimize(g);
  }
  state.counters["cells"] = static_cast<double>(cells);
}
BENCHMARK(BM_AutomaticGrid4000)->Arg(50)->Arg(5)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_LineExtraction4000(benchmark::State &state) {
  std::size_t segments = 0;
  for (auto _ : state) {
    auto m = extractLineMap(buildingPlan(), {});
    if (!m) {
      state.SkipWithError(m.error().c_str());
      return;
    }
    segments = m->segments().size();
    benchmark::DoNotOptimize(m);
  }
  state.counters["segments"] = static_cast<double>(segments);
}
BENCHMARK(BM_LineExtraction4000)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_MapInfoWriteRead800(benchmark::State &state) {
  AutomaticGridOptions o;
  o.cellWidthCm = o.cellHeightCm = 5;
  const OccupancyGrid grid = automaticGridFromPlan(buildingPlan(), o).value();
  for (auto _ : state) {
    auto back = parseMapInfoXml(mapInfoXml(grid));
    benchmark::DoNotOptimize(back);
  }
  state.counters["cells"] = static_cast<double>(grid.cellCount());
}
BENCHMARK(BM_MapInfoWriteRead800)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
