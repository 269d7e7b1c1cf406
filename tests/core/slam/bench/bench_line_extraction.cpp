// Laser line pipeline and line-map filter benchmarks (issue #4 "Must show"):
//  1. extraction rate for a 361-beam scan, the three break rules × the three line algorithms
//     side by side (target ≥ 20,000 scans/s on one core);
//  2. association time per scan against map size (must grow sub-linearly: KD-tree);
//  3. update time per scan against map size 100 / 1,000 / 2,000 / 5,000 line features
//     (two robots at 5 Hz with 2,000 lines = 10 scans/s must fit in one core: ≤ 100 ms).
// Association and update times come from the filter's own counters (SlamStatistics), so
// they time the real code path.

#include "slam/ekf_slam.h"
#include "slam/laser_line_extractor.h"
#include "core/slam/laser_test_helpers.h"
#include "slam/line_model.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

using namespace cairn::slam;
using namespace cairn::slam::test;

namespace {

// An office-like scene around the sensor: a room with open doors, a pillar, boxes.
std::vector<LineSegment> clutteredRoom() {
  return {wall(6, -4, 6, -1),     wall(6, 0, 6, 4),   wall(-3, 4, 2, 4),    wall(3, 4, 6, 4),
          wall(-3, -4, 1, -4),    wall(2, -4, 6, -4), wall(2, 1, 2.6, 1),   wall(2.6, 1, 2.6, 1.6),
          wall(2.6, 1.6, 2, 1.6), wall(2, 1.6, 2, 1), wall(4, -2.5, 5, -2), wall(-3, -4, -3, 4)};
}

void extraction(benchmark::State &state, BreakRule rule, LineAlgorithm alg) {
  std::mt19937 rng(1);
  std::vector<SyntheticScan> scans;
  for (int i = 0; i < 32; ++i) scans.push_back(makeScan(clutteredRoom(), {0.2 * (i % 4), 0.1 * (i % 3), 0.05 * i}, 0.01, rng));
  LineExtractionOptions o;
  o.breakRule = rule;
  o.algorithm = alg;
  o.leeThreshold = 0.05;
  LaserLineExtractor ex(o);
  size_t k = 0;
  long lines = 0;
  for (auto _ : state) {
    const auto &s = scans[k++ % scans.size()];
    const auto &out = ex.extract(s.ranges, s.angleMin, s.angleStep);
    lines += static_cast<long>(out.size());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["lines/scan"] = static_cast<double>(lines) / static_cast<double>(state.iterations());
  state.counters["scans/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// A building-sized line map: one 2 m wall per 4 m cell, random orientation, centred on the
// map origin; the robot near the origin sees the walls within 6 m (≈ 10 per scan). The origin
// matters: a line's global ρ inherits the lever arm of its α error (σ_ρ ≈ d σ_α at distance d),
// so far from the origin the search ball in (ρ, α) grows and so does the candidate count.
struct LineWorld {
  std::vector<LineSegment> walls;
  Eigen::Vector3d robot;
};

LineWorld lineWorld(int n) {
  LineWorld w;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  const int cols = static_cast<int>(std::ceil(std::sqrt(n)));
  const double half = 4.0 * (cols / 2);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d c(4.0 * (i % cols) - half, 4.0 * (i / cols) - half);
    const double a = angle(rng);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    LineSegment s;
    s.a = c - d;
    s.b = c + d;
    w.walls.push_back(s);
  }
  w.robot = {2.0, 2.0, 0.3};
  return w;
}

LineSegment toRobotFrame(const LineSegment &g, const Eigen::Vector3d &pose) {
  const double c = std::cos(pose(2)), s = std::sin(pose(2));
  Eigen::Matrix2d Rt;
  Rt << c, s, -s, c;
  LineSegment r;
  r.a = Rt * (g.a - pose.head<2>());
  r.b = Rt * (g.b - pose.head<2>());
  return r;
}

double distanceToSegment(const LineSegment &s, const Eigen::Vector2d &p) {
  const double u = std::clamp(s.projectionParameter(p), 0.0, 1.0);
  return (s.a + u * (s.b - s.a) - p).norm();
}

void mapScan(benchmark::State &state) {
  const int n = static_cast<int>(state.range(0));
  const LineWorld world = lineWorld(n);
  EkfSlamOptions opt;
  opt.association.method = AssociationMethod::NearestNeighbour;
  opt.reserveState = 3 + 2 * n;
  opt.checkConsistency = false;
  opt.association.mergeDuplicates = false;
  EkfSlam slam(opt);
  slam.addRobot(1, world.robot, Eigen::Matrix3d::Identity() * 1e-4);
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  C.diagonal() << 0.02 * 0.02, 0.01 * 0.01;
  std::vector<LineSegment> visible;
  for (const auto &w : world.walls) {
    slam.addFeature(FeatureKind::Line, lineOf(w), C, -1, w);
    if (distanceToSegment(w, world.robot.head<2>()) < 6.0) visible.push_back(w);
  }
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
  R.diagonal() << 0.03 * 0.03, 0.01 * 0.01;
  auto scan = [&]() {
    std::vector<LineObservation> obs;
    for (const auto &w : visible) {
      LineObservation o;
      o.z = LineModel::predict(world.robot, lineOf(w)).z + Eigen::Vector2d(0.03 * g(rng), 0.01 * g(rng));
      o.noise = R;
      o.segment = toRobotFrame(w, world.robot);
      obs.push_back(o);
    }
    return obs;
  };
  // One scan to correlate the map with the robot (P becomes dense as after a mapping run).
  slam.observeLines(1, 0.0, scan());
  const SlamStatistics before = slam.statistics();
  double t = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    const auto obs = scan();
    state.ResumeTiming();
    t += 0.2;
    slam.predict(1, OdometryIncrement::fromPoseIncrement(0.0, 0.0, 0.2), t);
    benchmark::DoNotOptimize(slam.observeLines(1, t, obs));
  }
  const SlamStatistics &after = slam.statistics();
  const double calls = static_cast<double>(after.observeCalls - before.observeCalls);
  state.counters["lines_seen"] = static_cast<double>(visible.size());
  state.counters["matched/scan"] = static_cast<double>(after.measurementsUsed - before.measurementsUsed) / calls;
  state.counters["assoc_us"] = 1e6 * (after.associationSeconds - before.associationSeconds) / calls;
  state.counters["update_ms"] = 1e3 * (after.updateSeconds - before.updateSeconds) / calls;
  state.counters["state"] = 3 + 2 * n;
  state.counters["rebuilds/scan"] = static_cast<double>(after.indexRebuilds - before.indexRebuilds) / calls;
  state.counters["cand/meas"] = static_cast<double>(after.candidatesConsidered - before.candidatesConsidered) /
                                (calls * static_cast<double>(visible.size()));
}

}  // namespace

#define EXTRACTION(rule, alg) BENCHMARK_CAPTURE(extraction, rule##_##alg, BreakRule::rule, LineAlgorithm::alg)->MinTime(0.5)

EXTRACTION(Dietmayer, SuccessiveEdgeFollowing);
EXTRACTION(Dietmayer, LineTracking);
EXTRACTION(Dietmayer, SplitAndMerge);
EXTRACTION(Lee, SuccessiveEdgeFollowing);
EXTRACTION(Lee, LineTracking);
EXTRACTION(Lee, SplitAndMerge);
EXTRACTION(AdaptiveBreakpoint, SuccessiveEdgeFollowing);
EXTRACTION(AdaptiveBreakpoint, LineTracking);
EXTRACTION(AdaptiveBreakpoint, SplitAndMerge);

BENCHMARK(mapScan)->ArgName("lines")->Arg(100)->Arg(1000)->Arg(2000)->Arg(5000)->Unit(benchmark::kMillisecond)->MinTime(1.0);

BENCHMARK_MAIN();
