// Monte Carlo consistency on simulated data: 20 runs of two robots among point landmarks
// (one robot also sights the other); the run-averaged NEES of the pose must lie inside
// the two-sided 95 % χ² bounds.

#include "slam/angle.h"
#include "slam/chi_square.h"
#include "slam/ekf_slam.h"
#include "slam/range_bearing_model.h"
#include "slam/robot_range_bearing_model.h"

#include <Eigen/Cholesky>
#include <QtTest>

#include <numbers>

using namespace cairn::slam;

namespace {

double nees(const Eigen::Vector3d &est, const Eigen::Vector3d &truth, const Eigen::Matrix3d &P) {
  Eigen::Vector3d e = est - truth;
  e(2) = normaliseAngle(e(2));
  return e.dot(P.ldlt().solve(e));
}

}  // namespace

class TestSlamConsistency : public QObject {
  Q_OBJECT
 private slots:
  void monteCarloNeesInsideBounds() {
    const int runs = 20, steps = 250;
    const double sr = 0.05, sb = 0.01, dt = 0.2;
    std::vector<Eigen::Vector2d> landmarks;
    for (int i = 0; i < 24; ++i)
      landmarks.emplace_back(6 * std::cos(i * 2 * std::numbers::pi / 24) + 0.5 * (i % 3),
                             6 * std::sin(i * 2 * std::numbers::pi / 24));
    std::vector<double> neesSum(steps, 0.0);
    EkfSlamOptions opt;
    opt.association.method = AssociationMethod::KnownIds;
    opt.recovery.enabled = false;
    opt.association.gateProbability = 0.9999;  // do not censor the statistics under test
    opt.motion.distanceVariancePerMetre = 0.004;
    opt.motion.headingVariancePerRadian = 0.004;
    opt.motion.headingVariancePerMetre = 0.004;
    const DifferentialDriveModel motion(opt.motion);
    for (int run = 0; run < runs; ++run) {
      std::mt19937 rng(100 + run);
      std::normal_distribution<double> g(0, 1);
      EkfSlam slam(opt);
      Eigen::Vector3d t1(0, -3, 0), t2(0, 3, std::numbers::pi);
      slam.addRobot(1, t1, Eigen::Matrix3d::Identity() * 1e-8);
      slam.addRobot(2, t2, Eigen::Matrix3d::Identity() * 1e-8);
      Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
      R.diagonal() << sr * sr, sb * sb;
      for (int k = 0; k < steps; ++k) {
        for (int r = 1; r <= 2; ++r) {
          Eigen::Vector3d &truth = r == 1 ? t1 : t2;
          const auto cmd = OdometryIncrement::fromVelocity(0.5, 0.16, dt);
          truth = DifferentialDriveModel::predict(truth, cmd);
          // Odometry reports the true increment plus noise drawn from the model.
          const Eigen::Matrix2d Q = motion.incrementCovariance(cmd);
          const auto measured = OdometryIncrement::fromPoseIncrement(cmd.distance + std::sqrt(Q(0, 0)) * g(rng),
                                                                     cmd.heading + std::sqrt(Q(1, 1)) * g(rng), dt);
          slam.predict(r, measured, k * dt);
          std::vector<PointObservation> z;
          for (size_t i = 0; i < landmarks.size(); ++i) {
            if ((landmarks[i] - truth.head<2>()).norm() > 4.0) continue;
            auto m = RangeBearingModel::predict(truth, landmarks[i]).z;
            m += Eigen::Vector2d(sr * g(rng), sb * g(rng));
            z.push_back({m, R, static_cast<int>(i)});
          }
          slam.observePoints(r, k * dt, z);
        }
        if (k % 5 == 0) {
          auto m = RobotRangeBearingModel::predict(t1, t2).z;
          m += Eigen::Vector2d(sr * g(rng), sb * g(rng));
          slam.observeRobots(1, k * dt, {{2, m, R}});
        }
        neesSum[static_cast<size_t>(k)] += nees(slam.robotPose(1), t1, slam.robotCovariance(1));
      }
      QCOMPARE(slam.statistics().consistencyFailures, 0L);
    }
    // Run-averaged NEES: runs · NEES̄ ~ χ²(3 · runs).
    const double lo = chiSquareQuantile(3 * runs, 0.025) / runs;
    const double hi = chiSquareQuantile(3 * runs, 0.975) / runs;
    int inside = 0;
    double mean = 0.0;
    for (int k = 0; k < steps; ++k) {
      const double avg = neesSum[static_cast<size_t>(k)] / runs;
      mean += avg / steps;
      inside += (avg >= lo && avg <= hi) ? 1 : 0;
    }
    qInfo("average NEES %.3f (95 %% bounds %.3f–%.3f), %d of %d steps inside", mean, lo, hi, inside, steps);
    QVERIFY2(mean >= lo && mean <= hi, "time-averaged NEES outside the 95 % bounds");
    // About 95 % of the steps should be inside; allow for the EKF's known slow optimism.
    QVERIFY2(inside >= 0.85 * steps, "too many steps outside the 95 % bounds");
  }
};

QTEST_APPLESS_MAIN(TestSlamConsistency)
#include "test_slam_consistency.moc"
