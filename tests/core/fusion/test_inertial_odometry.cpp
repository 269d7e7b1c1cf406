// The quad-rotor's drag-aided inertial odometry (issue 18) on the simulator's quad-rotor:
// biases calibrated on the ground, velocity from the rotor drag, and a covariance that
// covers the drift over many seeds (mean NEES within the bound of a consistent filter's).
#include <QtTest>

#include "common/angle.h"
#include "fusion/inertial_odometry.h"
#include "sim/simulator.h"
#include "slam/body_motion_model.h"
#include "slam/chi_square.h"

#include <Eigen/LU>

#include <cmath>

using namespace cairn;

namespace {

sim::World box() {
  return sim::World::fromSegments({{-50, -50, 50, -50}, {50, -50, 50, 50}, {50, 50, -50, 50}, {-50, 50, -50, -50}});
}

struct Flight {
  Eigen::Vector3d truth, estimate;
  Eigen::Matrix3d covariance;
  Eigen::Vector3d biases, trueBiases;
};

/// Calibrates 2 s on the ground, climbs, then flies a figure of straight legs and turns.
Flight fly(uint64_t seed, double dragError = 0.0) {
  sim::Simulator simulator(box(), sim::SimulatorOptions{0.01, seed});
  sim::AerialRobotOptions a;
  a.seed = seed;
  sim::Rng spread(seed * 7 + 1);
  a.imu.accelBiasX = spread.gaussian(0.05);
  a.imu.accelBiasY = spread.gaussian(0.05);
  a.imu.gyroBias = spread.gaussian(0.005);
  a.body.rotorDrag *= 1.0 + dragError;
  sim::AerialRobot &quad = simulator.addAerialRobot(a);
  fusion::InertialOdometry odometry;
  odometry.setPose(Eigen::Vector3d::Zero());
  Flight f;
  f.trueBiases = Eigen::Vector3d(a.imu.accelBiasX, a.imu.accelBiasY, a.imu.gyroBias);
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  double altitude = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double t = simulator.time();
    sim::AerialCommand command;
    if (t > 2.0 && quad.state().altitude < 2.0) command.climb = 1.0;
    if (t > 6.0) {
      const double leg = std::fmod(t - 6.0, 12.0);
      command.forward = leg < 8.0 ? 1.0 : 0.0;
      command.lateral = leg < 8.0 ? 0.3 : 0.0;
      command.yawRate = leg >= 8.0 ? 0.4 : 0.0;
    }
    quad.setCommand(command);
    simulator.step();
    for (const sim::AerialReading &r : quad.takeReadings()) {
      if (const auto *alt = std::get_if<sim::AltitudeReading>(&r)) altitude = alt->altitude;
      if (const auto *imu = std::get_if<sim::AerialImuReading>(&r)) {
        const bool flying = altitude > 0.1;
        if (flying && f.biases.isZero()) f.biases = odometry.biases();
        odometry.addSample(imu->time, imu->ax, imu->ay, imu->wz, flying);
      }
    }
    if (k % 10 == 9) {  // the filter's rate: every 0.1 s
      const slam::BodyMotionIncrement u = odometry.takeIncrement();
      const auto J = slam::BodyMotionModel::jacobians(pose, u);
      P = J.Fx * P * J.Fx.transpose() + slam::BodyMotionModel::poseNoise(pose, u);
      pose = slam::BodyMotionModel::predict(pose, u);
    }
  }
  f.truth = Eigen::Vector3d(quad.pose().x, quad.pose().y, quad.pose().theta);
  f.estimate = pose;
  f.covariance = P;
  // The increments and the odometry's own pose integrate the same samples.
  if ((odometry.pose().head<2>() - pose.head<2>()).norm() > 0.05) f.covariance.setZero();
  return f;
}

}  // namespace

class TestInertialOdometry : public QObject {
  Q_OBJECT
 private slots:
  void groundSamplesCalibrateTheBiases() {
    const Flight f = fly(3);
    QVERIFY2((f.biases - f.trueBiases).head<2>().norm() < 0.01, qPrintable(QString::number((f.biases - f.trueBiases).norm())));
    QVERIFY(std::abs(f.biases(2) - f.trueBiases(2)) < 0.002);
  }

  void driftIsCoveredByTheCovarianceOverSeeds() {
    double nees = 0.0, error = 0.0;
    const int seeds = 30;
    for (int s = 1; s <= seeds; ++s) {
      const Flight f = fly(static_cast<uint64_t>(s));
      QVERIFY(!f.covariance.isZero());
      Eigen::Vector3d e = f.estimate - f.truth;
      e(2) = normaliseAngle(e(2));
      nees += e.dot(f.covariance.inverse() * e);
      error += e.head<2>().norm();
    }
    nees /= seeds;
    error /= seeds;
    qInfo("inertial odometry after 54 s of flight: mean position error %.3f m, mean NEES %.2f", error, nees);
    // Never over-confident on average: under the 97.5 % bound of the mean of 30 χ²(3) draws.
    const double bound = slam::chiSquareQuantile(3 * seeds, 0.975) / seeds;
    QVERIFY2(nees < bound, qPrintable(QString("%1 against %2").arg(nees).arg(bound)));
    QVERIFY2(nees > 0.05, qPrintable(QString::number(nees)));  // nor uselessly vague
    QVERIFY(error < 2.0);
  }

  void aWrongDragCoefficientScalesTheDistance() {
    // The quad's true drag 20 % higher than the odometry assumes: it reads 20 % more speed.
    const Flight right = fly(5), wrong = fly(5, 0.2);
    const double travelled = wrong.truth.head<2>().norm(), estimated = wrong.estimate.head<2>().norm();
    QVERIFY2(estimated > 1.1 * travelled, qPrintable(QString("%1 vs %2").arg(estimated).arg(travelled)));
    QVERIFY((right.estimate - right.truth).head<2>().norm() < (wrong.estimate - wrong.truth).head<2>().norm());
  }

  void badSamplesAreIgnored() {
    fusion::InertialOdometry odometry;
    odometry.addSample(0.0, 0.0, 0.0, 0.0, false);
    odometry.addSample(0.01, std::nan(""), 0.0, 0.0, true);
    odometry.addSample(0.02, 0.0, std::numeric_limits<double>::infinity(), 0.0, true);
    QCOMPARE(odometry.groundSamples(), 1L);
    QVERIFY(odometry.pose().allFinite());
    odometry.addSample(5.0, -0.35, 0.0, 0.0, true);  // after a gap of 5 s: nothing integrated
    QVERIFY(odometry.pose().isZero());
  }
};

QTEST_APPLESS_MAIN(TestInertialOdometry)
#include "test_inertial_odometry.moc"
