// The simulated quad-rotor (issue 18): it stays on the ground until told to climb, follows
// body-velocity and yaw-rate commands with its attitude lag, its accelerometer feels the
// rotor drag (the inertial odometry's premise), and its downward camera finds a ground
// robot inside its field of view only, with a covariance that grows with altitude and
// toward the image edge, misses and false detections at their seeded rates.
#include <QtTest>

#include <cmath>

#include "common/angle.h"
#include "sim/simulator.h"

using namespace cairn::sim;

namespace {

World box() { return World::fromSegments({{-20, -20, 20, -20}, {20, -20, 20, 20}, {20, 20, -20, 20}, {-20, 20, -20, -20}}); }

AerialRobotOptions quiet() {
  AerialRobotOptions o;
  o.seed = 7;
  o.imu.gyroBiasRandomWalk = o.imu.accelBiasRandomWalk = 0.0;
  o.camera.missProbability = 0.0;
  o.camera.falseDetectionRate = 0.0;
  return o;
}

/// Flies up to `altitude` and hovers until the climb has settled.
void climbTo(Simulator &sim, AerialRobot &quad, double altitude) {
  for (int k = 0; k < 4000 && quad.state().altitude < altitude; ++k) {
    quad.setCommand({0, 0, 1.0, 0});
    sim.step();
  }
  quad.setCommand({});
  sim.run(3.0);
}

RobotOptions parked(double x, double y) {
  RobotOptions r;
  r.start = {x, y, 0.0};
  r.seed = 3;
  r.sensors.laser.enabled = false;
  return r;
}

}  // namespace

class TestAerialRobot : public QObject {
  Q_OBJECT
 private slots:
  void staysOnTheGroundUntilItClimbs() {
    Simulator sim(box());
    AerialRobot &quad = sim.addAerialRobot(quiet());
    quad.setCommand({1.0, 0.5, 0.0, 0.3});  // horizontal commands alone do not take off
    sim.run(2.0);
    QCOMPARE(quad.state().altitude, 0.0);
    QCOMPARE(quad.pose().x, 0.0);
    QCOMPARE(quad.state().current, 0.0);
    climbTo(sim, quad, 2.0);
    QVERIFY(quad.state().altitude >= 2.0);
    QVERIFY(quad.state().current > 0.0);
    QVERIFY(quad.state().stateOfCharge < 1.0);
  }

  void followsBodyVelocityAndYawRate() {
    Simulator sim(box());
    AerialRobot &quad = sim.addAerialRobot(quiet());
    climbTo(sim, quad, 1.5);
    // Facing +y after a quarter turn, "forward" is world +y and "lateral" world −x.
    quad.setCommand({0, 0, 0, 0.5});
    sim.run(M_PI);
    quad.setCommand({});
    sim.run(2.0);
    QVERIFY2(std::fabs(cairn::normaliseAngle(quad.pose().theta - M_PI / 2)) < 0.1,
             qPrintable(QString::number(quad.pose().theta)));
    quad.setCommand({0.8, 0.4, 0, 0});
    sim.run(8.0);
    const double c = std::cos(quad.pose().theta), s = std::sin(quad.pose().theta);
    const double forward = c * quad.state().vx + s * quad.state().vy, lateral = -s * quad.state().vx + c * quad.state().vy;
    QVERIFY2(std::fabs(forward - 0.8) < 0.03 && std::fabs(lateral - 0.4) < 0.03,
             qPrintable(QString("body velocity %1, %2").arg(forward).arg(lateral)));
    // Leaning into drag: a steady speed needs a steady tilt, within the limit.
    QVERIFY(std::fabs(quad.state().tiltX) + std::fabs(quad.state().tiltY) > 0.005);
    QVERIFY(std::fabs(quad.state().tiltX) < 20.0 * M_PI / 180.0 + 1e-9);
  }

  void accelerometerFeelsTheRotorDrag() {
    Simulator sim(box());
    AerialRobotOptions o = quiet();
    o.imu.accelBiasX = 0.04;
    AerialRobot &quad = sim.addAerialRobot(o);
    // On the ground it reads its bias only.
    double sum = 0;
    for (int k = 0; k < 200; ++k) {
      sim.step();
      sum += quad.imu().ax;
    }
    QVERIFY(std::fabs(sum / 200 - 0.04) < 0.01);
    climbTo(sim, quad, 1.5);
    quad.setCommand({1.0, 0, 0, 0});
    sim.run(8.0);
    sum = 0;
    for (int k = 0; k < 200; ++k) {
      sim.step();
      sum += quad.imu().ax;
    }
    const double c = std::cos(quad.pose().theta), s = std::sin(quad.pose().theta);
    const double forward = c * quad.state().vx + s * quad.state().vy;
    QVERIFY2(std::fabs(sum / 200 - (-o.body.rotorDrag * forward + 0.04)) < 0.01, qPrintable(QString::number(sum / 200)));
  }

  void cameraFindsTheRobotInsideItsFieldOfViewOnly() {
    Simulator sim(box());
    Robot &ground = sim.addRobot(parked(0.5, -0.3));
    AerialRobot &quad = sim.addAerialRobot(quiet());
    quad.setWatchedRobots({{4, &ground, true}});
    QVERIFY(quad.tracker().seen.empty());  // on the ground: below the camera's minimum altitude
    climbTo(sim, quad, 3.0);
    TrackerReading r = quad.tracker();
    QCOMPARE(r.seen.size(), std::size_t(1));
    QCOMPARE(r.seen[0].id, 4);
    const double c = std::cos(quad.pose().theta), s = std::sin(quad.pose().theta);
    const double dx = 0.5 - quad.pose().x, dy = -0.3 - quad.pose().y;
    QVERIFY(std::fabs(r.seen[0].x - (c * dx + s * dy)) < 5 * std::sqrt(r.seen[0].varX));
    QVERIFY(std::fabs(r.seen[0].y - (-s * dx + c * dy)) < 5 * std::sqrt(r.seen[0].varY));
    QVERIFY(r.seen[0].hasHeading);
    // Outside the footprint (3 m up, 70° × 55°: ±2.1 m × ±1.56 m) nothing is found.
    ground.teleport({quad.pose().x + 6.0, quad.pose().y, 0});
    QVERIFY(!quad.inView(ground.pose().x, ground.pose().y));
    QVERIFY(quad.tracker().seen.empty());
    // Removing the robot from the simulator removes it from the camera's list.
    QVERIFY(sim.removeRobot(&ground));
    QVERIFY(quad.watchedRobots().empty());
  }

  void covarianceGrowsWithAltitudeAndTowardTheEdge() {
    Simulator sim(box());
    Robot &ground = sim.addRobot(parked(0.0, 0.0));
    AerialRobot &quad = sim.addAerialRobot(quiet());
    quad.setWatchedRobots({{1, &ground, false}});
    climbTo(sim, quad, 1.5);
    ground.teleport({quad.pose().x, quad.pose().y, 0});
    const TrackedRobot low = quad.tracker().seen.at(0);
    QVERIFY(!low.hasHeading);  // no marker, no heading
    climbTo(sim, quad, 4.0);
    ground.teleport({quad.pose().x, quad.pose().y, 0});
    const TrackedRobot high = quad.tracker().seen.at(0);
    QVERIFY(high.varX > 2.0 * low.varX);
    const double c = std::cos(quad.pose().theta), s = std::sin(quad.pose().theta);
    ground.teleport({quad.pose().x + 2.0 * c, quad.pose().y + 2.0 * s, 0});  // near the image's x edge
    const TrackedRobot edge = quad.tracker().seen.at(0);
    QVERIFY(edge.varY > 1.3 * high.varY);
  }

  void missesAndFalseDetectionsAtTheirRates() {
    Simulator sim(box());
    Robot &ground = sim.addRobot(parked(0.0, 0.0));
    AerialRobotOptions o = quiet();
    o.camera.missProbability = 0.2;
    o.camera.falseDetectionRate = 0.1;
    AerialRobot &quad = sim.addAerialRobot(o);
    quad.setWatchedRobots({{1, &ground, true}});
    climbTo(sim, quad, 2.5);
    ground.teleport({quad.pose().x, quad.pose().y, 0});
    const AerialRobot::TrackerCounters before = quad.trackerCounters();
    long found = 0;
    for (int k = 0; k < 4000; ++k) found += static_cast<long>(quad.tracker().seen.size());
    AerialRobot::TrackerCounters n = quad.trackerCounters();
    n.frames -= before.frames;
    n.found -= before.found;
    n.missed -= before.missed;
    n.falseDetections -= before.falseDetections;
    QCOMPARE(n.frames, 4000L);
    const double missRate = double(n.missed) / double(n.missed + n.found);
    QVERIFY2(std::fabs(missRate - 0.2) < 0.03, qPrintable(QString::number(missRate)));
    QVERIFY2(std::fabs(double(n.falseDetections) / 4000.0 - 0.1) < 0.02, qPrintable(QString::number(n.falseDetections)));
    QCOMPARE(found, n.found + n.falseDetections);
  }

  void sameSeedSameReadings() {
    auto run = [] {
      Simulator sim(box());
      AerialRobot &quad = sim.addAerialRobot(AerialRobotOptions{});
      quad.setCommand({0.5, 0, 0.5, 0.1});
      sim.run(5.0);
      double sum = 0;
      for (const AerialReading &r : quad.takeReadings())
        if (const auto *imu = std::get_if<AerialImuReading>(&r)) sum += imu->ax + imu->wz;
      return sum;
    };
    QCOMPARE(run(), run());
  }
};

QTEST_APPLESS_MAIN(TestAerialRobot)
#include "test_aerial_robot.moc"
