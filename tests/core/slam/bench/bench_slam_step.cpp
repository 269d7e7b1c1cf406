// BENCHMARKS.md "EKF-SLAM step time against map size": one robot among N point landmarks
// on a 2 m grid, range-bearing sightings of every landmark within 5 m all round (≈ 18 per
// step), known IDs; time of one filter step (prediction + all updates) once all N
// landmarks are in the map. Variants: batched Cholesky-form update (default), batched
// Joseph form, and one update per sighting (the peer's faster column works that way).

#include "slam/ekf_slam.h"
#include "slam/range_bearing_model.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace cairn::slam;

namespace {

struct Scenario {
  std::vector<Eigen::Vector2d> landmarks;
  double side = 0.0;
};

Scenario grid(int n) {
  Scenario s;
  const int cols = static_cast<int>(std::ceil(std::sqrt(n)));
  for (int i = 0; i < n; ++i) s.landmarks.emplace_back(2.0 * (i % cols), 2.0 * (i / cols));
  s.side = 2.0 * (cols - 1);
  return s;
}

// The map is built by augmenting every landmark from the robot, so P is dense and fully
// correlated exactly as after a mapping run; its size is what the step time depends on.
EkfSlamOptions benchOptions(const Scenario &s, CovarianceUpdateForm form) {
  EkfSlamOptions opt;
  opt.association.method = AssociationMethod::KnownIds;
  opt.covarianceForm = form;
  opt.reserveState = 3 + 2 * static_cast<int>(s.landmarks.size());
  opt.checkConsistency = false;
  return opt;
}

void buildMap(EkfSlam &slam, const Scenario &s, const Eigen::Vector3d &start) {
  slam.addRobot(1, start, Eigen::Matrix3d::Identity() * 1e-4);
  Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
  R.diagonal() << 0.1 * 0.1, 0.02 * 0.02;
  std::vector<PointObservation> batch;
  for (size_t i = 0; i < s.landmarks.size(); ++i)
    batch.push_back({RangeBearingModel::predict(start, s.landmarks[i]).z, R, static_cast<int>(i)});
  slam.observePoints(1, 0.0, batch);
  slam.predict(1, OdometryIncrement::fromVelocity(0.1, 0.0, 0.1));
}

void runSteps(benchmark::State &state, CovarianceUpdateForm form, bool oneAtATime) {
  const int n = static_cast<int>(state.range(0));
  const Scenario s = grid(n);
  // Drive a circle of radius 4 m around the middle of the grid.
  const Eigen::Vector2d centre(s.side / 2 + 1.0, s.side / 2 + 1.0);
  const double radius = 4.0, speed = 0.5, dt = 0.2;
  Eigen::Vector3d truth(centre(0) + radius, centre(1), std::numbers::pi / 2);
  EkfSlam slam(benchOptions(s, form));
  buildMap(slam, s, truth);
  Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
  R.diagonal() << 0.1 * 0.1, 0.02 * 0.02;
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  long sightings = 0, steps = 0;
  double t = 0;
  for (auto _ : state) {
    const auto u = OdometryIncrement::fromVelocity(speed, speed / radius, dt);
    truth = DifferentialDriveModel::predict(truth, u);
    t += dt;
    slam.predict(1, u, t);
    std::vector<PointObservation> z;
    for (size_t i = 0; i < s.landmarks.size(); ++i) {
      if ((s.landmarks[i] - truth.head<2>()).norm() > 5.0) continue;
      auto m = RangeBearingModel::predict(truth, s.landmarks[i]).z;
      m += Eigen::Vector2d(0.1 * g(rng), 0.02 * g(rng));
      z.push_back({m, R, static_cast<int>(i)});
    }
    sightings += static_cast<long>(z.size());
    ++steps;
    if (oneAtATime) {
      for (const auto &one : z) slam.observePoints(1, t, {one});
    } else {
      slam.observePoints(1, t, z);
    }
  }
  state.counters["state_size"] = slam.state().size();
  state.counters["sightings_per_step"] = static_cast<double>(sightings) / std::max(1L, steps);
  state.counters["used_per_step"] = static_cast<double>(slam.statistics().measurementsUsed) / std::max(1L, steps);
}

void BM_StepBatchedCholesky(benchmark::State &state) { runSteps(state, CovarianceUpdateForm::Cholesky, false); }
void BM_StepBatchedJoseph(benchmark::State &state) { runSteps(state, CovarianceUpdateForm::Joseph, false); }
void BM_StepOneAtATimeCholesky(benchmark::State &state) { runSteps(state, CovarianceUpdateForm::Cholesky, true); }

}  // namespace

BENCHMARK(BM_StepBatchedCholesky)->Arg(100)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_StepBatchedJoseph)->Arg(100)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_StepOneAtATimeCholesky)->Arg(100)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond)->MinTime(2.0);

BENCHMARK_MAIN();
