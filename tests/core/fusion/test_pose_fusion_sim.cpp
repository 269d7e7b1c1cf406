// The pose-fusion filter on the built-in simulator's robot: a straight run with curving
// wheels and a biased gyro, a drive through a magnetic zone, and turns with a late vision
// heading. Seeds fixed; the assertions have margins of several σ, and each can fail.
#include "fusion/pose_fusion_filter.h"
#include "sim/simulator.h"

#include "core/fusion/sim_fusion_feed.h"

#include <QtTest>

#include <cmath>

using namespace cairn;
using fusion::testing::SimFusionFeed;

namespace {

constexpr double kDeg = M_PI / 180.0;

sim::RobotOptions robotOptions(uint64_t seed) {
  sim::RobotOptions r;
  r.seed = seed;
  r.start = {0.0, 0.6, 0.0};
  r.body.leftWheelError = 0.003;
  r.body.rightWheelError = -0.003;
  sim::SensorSetOptions &s = r.sensors;
  s.laser.enabled = s.ultrasonic.enabled = s.infrared.enabled = s.bumpers.enabled = false;
  s.landmarks.enabled = s.battery.enabled = s.depthCamera.enabled = false;
  s.odometry.rateHz = 50.0;
  s.gyro.bias = 0.003;
  s.gyro.scaleError = 0.01;
  s.accelerometer.bias = 0.05;
  return r;
}

struct Outcome {
  std::vector<fusion::PoseFusionFilter> filters;
  sim::Pose2D truth, wheels;
  double trueTheta = 0, gyroBias = 0;
  std::vector<double> squaredHeadingError;  ///< per filter, summed over the steps
};

/// Drives `segments` of (v, ω, seconds), feeding every filter.
Outcome drive(sim::World world, sim::RobotOptions robot, std::vector<fusion::PoseFusionOptions> options,
              const std::vector<std::array<double, 3>> &segments) {
  sim::Simulator simulator(std::move(world));
  sim::Robot &r = simulator.addRobot(robot);
  Outcome out;
  for (const auto &o : options) out.filters.emplace_back(o, robot.start.x, robot.start.y, robot.start.theta, 0.0);
  out.squaredHeadingError.assign(options.size(), 0.0);
  SimFusionFeed feed(robot.body);
  double theta = robot.start.theta, last = robot.start.theta;
  for (const auto &seg : segments) {
    r.setVelocity(seg[0], seg[1]);
    for (long i = 0, n = std::lround(seg[2] / 0.01); i < n; ++i) {
      simulator.step();
      theta += normaliseAngle(r.pose().theta - last);
      last = r.pose().theta;
      const auto in = feed.take(r.takeReadings());
      if (!in.motion) continue;
      for (std::size_t k = 0; k < out.filters.size(); ++k) {
        auto &f = out.filters[k];
        f.step(*in.motion);
        if (in.compass) f.addCompass(in.compass->time, in.compass->heading, in.compass->fieldStrength);
        for (const auto &v : in.vision) f.addAbsoluteHeading(v.time, v.theta);
        out.squaredHeadingError[k] += std::pow(f.heading() - theta, 2);
      }
      out.wheels = {in.odometry->x, in.odometry->y, in.odometry->theta};
    }
  }
  out.truth = r.pose();
  out.trueTheta = theta;
  out.gyroBias = r.gyroBias();
  return out;
}

sim::World corridor() { return sim::World::fromSegments({{-2, 0, 10, 0}, {-2, 3, 10, 3}, {-2, 0, -2, 3}, {10, 0, 10, 3}}); }

}  // namespace

class TestPoseFusionSim : public QObject {
  Q_OBJECT
 private slots:
  void straightRunBeatsTheWheelsAndFindsTheGyroBias() {
    for (uint64_t seed : {3u, 4u}) {
      const Outcome o = drive(corridor(), robotOptions(seed), {fusion::PoseFusionOptions{}}, {{0, 0, 2}, {0.3, 0, 12}, {0, 0, 1}});
      const fusion::PoseFusionFilter &f = o.filters[0];
      const double wheelsAcross = std::fabs(o.wheels.y - o.truth.y), fusedAcross = std::fabs(f.y() - o.truth.y);
      QVERIFY2(wheelsAcross > 0.05, qPrintable(QString::number(wheelsAcross)));  // 0.6 % wheel difference curves the path
      QVERIFY2(fusedAcross < 0.02, qPrintable(QString::number(fusedAcross)));
      QVERIFY(std::fabs(f.x() - o.truth.x) < 0.05);
      const double biasSigma = std::sqrt(f.covariance()(fusion::kGyroBias, fusion::kGyroBias));
      QVERIFY2(std::fabs(f.state()[fusion::kGyroBias] - o.gyroBias) < 3 * biasSigma,
               qPrintable(QStringLiteral("bias %1, truth %2, σ %3").arg(f.state()[fusion::kGyroBias]).arg(o.gyroBias).arg(biasSigma)));
      const double diff = f.state()[fusion::kRightScale] - f.state()[fusion::kLeftScale];
      QVERIFY2(diff < -0.003, qPrintable(QString::number(diff)));  // truth −0.006
      QCOMPARE(f.counters().compassDisturbed, uint64_t(0));
    }
  }

  void compassRefusedInsideAMagneticZone() {
    sim::World w = corridor();
    w.addMagneticZone({3.0, 0.3, 1.0, 25.0, 1.6});
    fusion::PoseFusionOptions o;
    o.fieldThresholdPercent = 1.5;
    const Outcome out = drive(std::move(w), robotOptions(5), {o}, {{0, 0, 1}, {0.3, 0, 15}});
    const auto &c = out.filters[0].counters();
    QVERIFY2(c.compassDisturbed > 20, qPrintable(QString::number(c.compassDisturbed)));
    QVERIFY(c.compassAccepted > 50);
    QVERIFY2(std::fabs(out.filters[0].heading() - out.trueTheta) < 1.0 * kDeg,
             qPrintable(QString::number((out.filters[0].heading() - out.trueTheta) / kDeg)));
  }

  void lateVisionAtItsTimeBeatsVisionOnArrival() {
    sim::RobotOptions r = robotOptions(6);
    r.sensors.compass.enabled = false;
    r.sensors.visionHeading.enabled = true;
    r.sensors.visionHeading.latency = 0.3;
    r.sensors.gyro.bias = 0.01;
    fusion::PoseFusionOptions atTime;
    atTime.useWheelHeading = false;
    fusion::PoseFusionOptions onArrival = atTime;
    onArrival.delay = fusion::DelayHandling::OnArrival;
    std::vector<std::array<double, 3>> turns{{0, 0, 1}};
    for (int k = 0; k < 4; ++k) turns.push_back({0, -0.5, M_PI / 2 / 0.5}), turns.push_back({0.3, 0, 2});
    sim::World room = sim::World::fromSegments({{-6, -6, 6, -6}, {6, -6, 6, 6}, {6, 6, -6, 6}, {-6, 6, -6, -6}});
    r.start = {0, 0, 0};
    const Outcome o = drive(std::move(room), r, {atTime, onArrival}, turns);
    QVERIFY2(o.squaredHeadingError[0] < 0.1 * o.squaredHeadingError[1],
             qPrintable(QStringLiteral("%1 vs %2").arg(o.squaredHeadingError[0]).arg(o.squaredHeadingError[1])));
    QVERIFY2(std::fabs(o.filters[0].heading() - o.trueTheta) < 0.5 * kDeg,
             qPrintable(QString::number((o.filters[0].heading() - o.trueTheta) / kDeg)));
    QCOMPARE(o.filters[0].counters().visionTooOld, uint64_t(0));
    QVERIFY(o.filters[0].counters().replayedSteps > 0);
  }
};

QTEST_APPLESS_MAIN(TestPoseFusionSim)
#include "test_pose_fusion_sim.moc"
