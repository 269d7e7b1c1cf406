// Robots and sensors: the same seed gives the same data, the laser against known walls,
// a robot driven into a wall stops at it with its bumper pressed, odometry drift,
// compass disturbance, gyro bias, landmarks behind walls, the depth camera's cloud.
#include "common/angle.h"

#include <QtTest>

#include <cmath>

#include "sim/simulator.h"

using namespace cairn::sim;

namespace {

World boxSegments() { return World::fromSegments({{0, 0, 10, 0}, {10, 0, 10, 8}, {10, 8, 0, 8}, {0, 8, 0, 0}, {4, 3, 6, 3}}); }

World boxGrid() {
  cairn::maps::OccupancyGrid g(100, 80, 0.1, 0.1, {0, 0}, cairn::maps::CellState::Free);
  for (int c = 0; c < 100; ++c) g.set(c, 0, cairn::maps::CellState::Occupied), g.set(c, 79, cairn::maps::CellState::Occupied);
  for (int r = 0; r < 80; ++r) g.set(0, r, cairn::maps::CellState::Occupied), g.set(99, r, cairn::maps::CellState::Occupied);
  return World::fromGrid(g);
}

RobotOptions allSensors(Pose2D start) {
  RobotOptions o;
  o.start = start;
  o.seed = 0;
  o.sensors.gps.enabled = true;
  o.sensors.depthCamera.enabled = true;
  return o;
}

// Every number in every reading, in order.
struct Digest {
  std::vector<double> v;
  void add(const SensorReading &r) {
    std::visit(
        [this](const auto &x) {
          using T = std::decay_t<decltype(x)>;
          v.push_back(x.time);
          if constexpr (std::is_same_v<T, OdometryReading>)
            v.insert(v.end(), {x.x, x.y, x.theta, double(x.leftTicks)});
          else if constexpr (std::is_same_v<T, LaserScan>)
            v.insert(v.end(), x.ranges.begin(), x.ranges.end());
          else if constexpr (std::is_same_v<T, RingReading>)
            v.insert(v.end(), x.ranges.begin(), x.ranges.end());
          else if constexpr (std::is_same_v<T, BumperReading>)
            v.push_back(x.front + 2 * x.rear);
          else if constexpr (std::is_same_v<T, CompassReading>)
            v.insert(v.end(), {x.headingDeg, x.mx, x.my, x.mz});
          else if constexpr (std::is_same_v<T, GyroReading>)
            v.push_back(x.wz);
          else if constexpr (std::is_same_v<T, AccelReading>)
            v.insert(v.end(), {x.ax, x.ay, x.az});
          else if constexpr (std::is_same_v<T, LandmarkReading>) {
            for (const auto &s : x.seen) v.insert(v.end(), {double(s.id), s.range, s.bearing});
          } else if constexpr (std::is_same_v<T, BatteryReading>)
            v.insert(v.end(), {x.voltage, x.current});
          else if constexpr (std::is_same_v<T, GpsReading>)
            v.insert(v.end(), {x.latDeg, x.lonDeg});
          else if constexpr (std::is_same_v<T, PointCloud>) {
            for (const auto &p : x.points) v.insert(v.end(), {double(p.x), double(p.y), double(p.z)});
          }
        },
        r);
  }
};

Digest runTeam(uint64_t seed) {
  World w = boxSegments();
  w.addLandmark({7, 2, 2});
  w.addMagneticZone({3, 4, 1.5, 25, 1.8});
  Simulator sim(std::move(w), SimulatorOptions{0.01, seed});
  for (int i = 0; i < 4; ++i) sim.addRobot(allSensors({1.5 + 2 * i, 5.5, 0.3 * i}));
  Digest d;
  for (int k = 0; k < 800; ++k) {
    for (std::size_t i = 0; i < sim.robotCount(); ++i) sim.robot(i).setVelocity(0.3, 0.4 * std::sin(0.01 * k + double(i)));
    sim.step();
    for (std::size_t i = 0; i < sim.robotCount(); ++i)
      for (const auto &r : sim.robot(i).takeReadings()) d.add(r);
  }
  return d;
}

}  // namespace

class TestSimRobot : public QObject {
  Q_OBJECT
 private slots:
  void sameSeedSameData() {
    const Digest a = runTeam(42), b = runTeam(42), c = runTeam(43);
    QVERIFY(a.v.size() > 100000);
    QVERIFY(a.v == b.v);
    QVERIFY(a.v != c.v);
  }

  void laserRangesMatchKnownWalls() {
    World w = boxSegments();
    Robot r(w, allSensors({5, 4, 0}));
    const LaserScan scan = r.laserScan();
    QCOMPARE(int(scan.ranges.size()), 361);  // 180° at 0.5°
    QVERIFY(std::fabs(scan.angleMin + M_PI / 2) < 1e-12);
    double sum = 0, sum2 = 0;
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      const double a = scan.angleMin + double(i) * scan.angleStep;
      const double truth = w.castRay(5, 4, a, 20);
      const double e = scan.ranges[i] - truth;
      QVERIFY2(std::fabs(e) < 0.06, qPrintable(QString("beam %1: %2 vs %3").arg(i).arg(scan.ranges[i]).arg(truth)));
      sum += e;
      sum2 += e * e;
    }
    const double n = double(scan.ranges.size()), sigma = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    QVERIFY2(sigma > 0.007 && sigma < 0.013, qPrintable(QString::number(sigma)));  // σ = 1 cm
    QVERIFY(std::fabs(scan.ranges[180] - 5.0) < 0.05);                             // ahead: east wall
    QVERIFY(std::fabs(scan.ranges[0] - 1.0) < 0.05);                               // right: the partition at y = 3
    QVERIFY(std::fabs(scan.ranges[360] - 4.0) < 0.05);                             // left: north wall
  }

  void wallStopsTheRobot() {
    for (const World &w : {boxSegments(), boxGrid()}) {
      Robot r(w, allSensors({8, 6, 0}));
      double maxX = 0;
      for (int k = 0; k < 1000; ++k) {
        r.setVelocity(0.8, 0.0);
        r.step(0.01);
        maxX = std::max(maxX, r.pose().x);
      }
      const double face = w.isGridWorld() ? 9.9 : 10.0;
      QVERIFY2(maxX <= face - 0.2 + 1e-9, qPrintable(QString::number(maxX)));
      QVERIFY2(maxX > face - 0.2 - 0.03, qPrintable(QString::number(maxX)));  // got right up to it
      QVERIFY(r.state().blocked);
      QVERIFY(r.bumpers().front && !r.bumpers().rear);
      QCOMPARE(r.state().v, 0.0);
      // Backing away is allowed.
      for (int k = 0; k < 100; ++k) r.setVelocity(-0.5, 0.0), r.step(0.01);
      QVERIFY(r.pose().x < face - 0.4);
      QVERIFY(!r.bumpers().front);
    }
    // A zero-thickness wall (the partition at y = 3) is never crossed, even at full speed.
    World w = boxSegments();
    Robot r(w, allSensors({5, 5, -M_PI / 2}));
    for (int k = 0; k < 500; ++k) r.setVelocity(1.0, 0.0), r.step(0.05);
    QVERIFY2(r.pose().y >= 3.2 - 1e-9 && r.pose().y < 3.25, qPrintable(QString::number(r.pose().y)));
  }

  void odometryDriftsOnlyWithErrors() {
    World w = boxSegments();
    RobotOptions exact = allSensors({1, 1.5, 0});
    exact.body.leftWheelError = exact.body.rightWheelError = exact.body.wheelBaseError = exact.body.slipSigma = 0;
    RobotOptions drifting = allSensors({1, 1.5, 0});
    drifting.body.leftWheelError = 0.01;
    drifting.body.rightWheelError = -0.01;
    Robot a(w, exact), b(w, drifting);
    for (int k = 0; k < 1500; ++k) a.setVelocity(0.4, 0), b.setVelocity(0.4, 0), a.step(0.01), b.step(0.01);
    const auto oa = a.odometry(), ob = b.odometry();
    QVERIFY2(std::hypot(oa.x - a.pose().x, oa.y - a.pose().y) < 0.01,  // odometry starts at the start pose
             qPrintable(QString("%1 %2 vs %3 %4").arg(oa.x).arg(oa.y).arg(a.pose().x).arg(a.pose().y)));
    QVERIFY(std::hypot(ob.x - b.pose().x, ob.y - b.pose().y) > 0.1);  // the odometry thinks it went straight
    QVERIFY(std::fabs(ob.theta) < 0.05 && std::fabs(b.pose().theta) > 0.2);
  }

  void compassGyroAndAccelerometer() {
    World w = boxSegments();
    w.addMagneticZone({2, 6, 1.0, 30, 2.0});
    RobotOptions o = allSensors({2, 6, M_PI / 2});  // facing north, at the zone's centre
    o.sensors.gyro.biasRandomWalk = 0;
    Robot r(w, o);
    const CompassReading c = r.compass();
    QVERIFY2(std::fabs(c.headingDeg - 30) < 3, qPrintable(QString::number(c.headingDeg)));
    QVERIFY(c.fieldStrength > std::hypot(42.0, 40.0));  // doubled horizontal field
    r.teleport({6, 6, M_PI / 2});
    const CompassReading clean = r.compass();
    QVERIFY(std::fabs(clean.headingDeg) < 3 || std::fabs(clean.headingDeg - 360) < 3);
    QVERIFY(std::fabs(clean.fieldStrength - std::hypot(22.0, 42.0)) < 1.0);
    double mean = 0;
    for (int i = 0; i < 2000; ++i) mean += r.gyro().wz / 2000;
    QVERIFY2(std::fabs(mean - 0.001) < 2e-4, qPrintable(QString::number(mean)));  // the bias
    QVERIFY(std::fabs(r.accelerometer().az - 9.80665) < 0.1);
  }

  void landmarksAndDepthCamera() {
    World w = boxSegments();
    w.addLandmark({1, 5, 1});      // below the partition
    w.addLandmark({2, 9.5, 7.5});  // beyond range
    w.addLandmark({3, 2, 4});
    RobotOptions o = allSensors({5, 5, 0});
    o.sensors.landmarks.maxRange = 4.0;
    Robot r(w, o);
    LandmarkReading seen = r.landmarks();
    QCOMPARE(int(seen.seen.size()), 1);  // tag 1 is behind the partition
    QCOMPARE(seen.seen[0].id, 3);
    QVERIFY(std::fabs(seen.seen[0].range - std::hypot(3.0, 1.0)) < 0.15);
    QVERIFY(std::fabs(seen.seen[0].bearing - std::atan2(-1.0, -3.0)) < 0.07);

    const PointCloud cloud = r.depthCloud();
    int floor = 0;
    for (const auto &p : cloud.points) {
      QVERIFY(p.floor);  // the east wall is 5 m ahead, beyond the camera's 4 m
      QCOMPARE(p.z, 0.0f);
      ++floor;
    }
    QVERIFY(floor > 100);
    // Facing the wall from 2 m: wall points at x = 2.
    r.teleport({8, 5, 0});
    int near = 0;
    for (const auto &p : r.depthCloud().points)
      if (!p.floor) {
        ++near;
        QVERIFY(std::fabs(p.x - 2.0f) < 0.1f && p.z >= 0.0f && p.z <= 2.5f);
      }
    QVERIFY(near > 100);
  }

  // A reader and a camera off the body centre (issue 15): they sense from where they sit.
  void mountedLandmarkReaderAndCamera() {
    World w = boxSegments();
    w.addLandmark({3, 2, 4});
    RobotOptions o = allSensors({5, 5, 0});
    o.sensors.landmarks.maxRange = 4.0;
    o.sensors.landmarks.mount = {-0.5, 0.2, M_PI / 2};  // behind, left, looking left
    o.sensors.depthCamera.mount = {0.5, 0.0, M_PI / 2};
    Robot r(w, o);
    const LandmarkReading seen = r.landmarks();
    QCOMPARE(int(seen.seen.size()), 1);
    // From the reader at (4.5, 5.2) facing +y.
    QVERIFY2(std::fabs(seen.seen[0].range - std::hypot(2.5, 1.2)) < 0.15, qPrintable(QString::number(seen.seen[0].range)));
    QVERIFY2(std::fabs(cairn::normaliseAngle(seen.seen[0].bearing - (std::atan2(-1.2, -2.5) - M_PI / 2))) < 0.07,
             qPrintable(QString::number(seen.seen[0].bearing)));
    // The camera at (8.5, 6.5) faces the north wall y = 8, 1.5 m away; from the body centre
    // facing east it would see the east wall 2 m away.
    r.teleport({8, 6.5, 0});
    int near = 0;
    for (const auto &p : r.depthCloud().points)
      if (!p.floor) {
        ++near;
        QVERIFY2(std::fabs(p.x - 1.5f) < 0.1f, qPrintable(QString::number(p.x)));
      }
    QVERIFY(near > 100);
  }
};

QTEST_GUILESS_MAIN(TestSimRobot)
#include "test_sim_robot.moc"
