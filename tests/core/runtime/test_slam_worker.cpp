// The console's SLAM worker on its own thread: fed by queued calls with dead-reckoning
// poses and laser scans of a simulated room, it maps the walls, keeps the robot close to
// the truth, and publishes snapshots no faster than its rate cap.

#include "runtime/slam_worker.h"

#include "slam/differential_drive_model.h"
#include "core/slam/laser_test_helpers.h"
#include "slam/odometry_increment.h"
#include "team/coordinator.h"

#include <QElapsedTimer>
#include <QSignalSpy>
#include <QThread>
#include <QtTest>

#include <cmath>
#include <random>

using namespace cairn;
using namespace cairn::slam::test;

namespace {

// Re-emits snapshots on the test thread, so QSignalSpy records them there.
class SnapshotSink : public QObject {
  Q_OBJECT
 public:
  void take(const cairn::slam::SlamSnapshot &s) { emit received(s); }
 signals:
  void received(const cairn::slam::SlamSnapshot &snapshot);
};

std::vector<slam::LineSegment> room() {
  return {wall(-5, -4, 5, -4), wall(5, -4, 5, 4), wall(5, 4, -5, 4), wall(-5, 4, -5, -4), wall(1, 1, 2, 1), wall(2, 1, 2, 2)};
}

// Truth: a circle of radius 1.5 m around the room's centre, one turn in `period` seconds.
Eigen::Vector3d truthAt(double t, double period) {
  const double a = 2 * M_PI * t / period;
  return {1.5 * std::cos(a) - 1.5, 1.5 * std::sin(a), slam::normaliseAngle(a + M_PI / 2)};
}

}  // namespace

class TestSlamWorker : public QObject {
  Q_OBJECT
 private slots:
  void mapsRoomOnItsThreadWithCappedSnapshots() {
    runtime::SlamWorkerOptions opt;
    opt.maxSnapshotRate = 30.0;
    opt.initialPoseSigma = 0.01;
    opt.filter.motion.distanceVariancePerMetre = 0.01;
    opt.filter.motion.headingVariancePerMetre = 0.01;
    opt.filter.motion.headingVariancePerRadian = 0.01;
    auto *worker = new runtime::SlamWorker(opt);
    QThread thread;
    worker->moveToThread(&thread);
    connect(&thread, &QThread::finished, worker, &QObject::deleteLater);
    SnapshotSink sink;
    connect(worker, &runtime::SlamWorker::snapshotReady, &sink, &SnapshotSink::take, Qt::QueuedConnection);
    QSignalSpy spy(&sink, &SnapshotSink::received);
    QStringList problems;
    connect(worker, &runtime::SlamWorker::problem, this, [&](const QString &m) { problems << m; });
    thread.start();

    std::mt19937 rng(5);
    const double period = 20.0;
    // Dead reckoning with a heading drift of 0.02 rad/m: the map has to hold the robot.
    Eigen::Vector3d dr = truthAt(0, period);
    Eigen::Vector3d prevTruth = dr;
    // A report before the robot joins is only a reference.
    QMetaObject::invokeMethod(worker, "deadReckoning", Qt::QueuedConnection, Q_ARG(int, 1), Q_ARG(double, dr(0)),
                              Q_ARG(double, dr(1)), Q_ARG(double, dr(2)), Q_ARG(double, 0.0));
    QMetaObject::invokeMethod(worker, "addRobot", Qt::QueuedConnection, Q_ARG(int, 1), Q_ARG(double, dr(0)), Q_ARG(double, dr(1)),
                              Q_ARG(double, dr(2)), Q_ARG(double, 0.0));
    cairn::LaserScan unknown;
    unknown.robot = 9;
    unknown.ranges = {1.0, 1.0};
    QMetaObject::invokeMethod(worker, "laserScan", Qt::QueuedConnection, Q_ARG(cairn::LaserScan, unknown));

    QElapsedTimer clock;
    clock.start();
    const int steps = 1000;  // 20 s of data at 50 Hz odometry, 10 Hz laser, fed over ≈ 1 s
    for (int k = 1; k <= steps; ++k) {
      const double t = 0.02 * k;
      const Eigen::Vector3d truth = truthAt(t, period);
      const auto incs = slam::incrementsBetween(prevTruth, truth);
      for (const auto &u : incs) {
        slam::OdometryIncrement n = u;
        n.heading += 0.02 * std::abs(u.distance);
        dr = slam::DifferentialDriveModel::predict(dr, n);
      }
      prevTruth = truth;
      QMetaObject::invokeMethod(worker, "deadReckoning", Qt::QueuedConnection, Q_ARG(int, 1), Q_ARG(double, dr(0)),
                                Q_ARG(double, dr(1)), Q_ARG(double, dr(2)), Q_ARG(double, t));
      if (k % 5 == 0) {
        const auto s = makeScan(room(), truth, 0.01, rng);
        cairn::LaserScan scan;
        scan.robot = 1;
        scan.angleMin = s.angleMin;
        scan.angleStep = s.angleStep;
        scan.ranges = s.ranges;
        scan.receivedAt = t;
        QMetaObject::invokeMethod(worker, "laserScan", Qt::QueuedConnection, Q_ARG(cairn::LaserScan, scan));
      }
      QThread::usleep(1000);
    }
    // Queued calls run in order: this returns once everything above has been processed.
    QMetaObject::invokeMethod(worker, "publishNow", Qt::BlockingQueuedConnection);
    const double elapsed = clock.elapsed() / 1000.0;
    QTRY_VERIFY(!spy.isEmpty());
    QTest::qWait(50);
    const int snapshots = static_cast<int>(spy.size());
    qInfo("%d snapshots in %.2f s of feeding (%.1f Hz; cap 30 Hz)", snapshots, elapsed, snapshots / elapsed);
    QVERIFY(snapshots >= 5);
    QVERIFY2(snapshots <= 30.0 * elapsed + 3, qPrintable(QString::number(snapshots)));

    const auto last = spy.last().at(0).value<cairn::slam::SlamSnapshot>();
    QCOMPARE(static_cast<int>(last.robots.size()), 1);
    const Eigen::Vector3d truth = truthAt(0.02 * steps, period);
    const double posError = (last.robots[0].pose.head<2>() - truth.head<2>()).norm();
    const double drError = (dr.head<2>() - truth.head<2>()).norm();
    qInfo("position error %.3f m (dead reckoning %.3f m), %zu lines", posError, drError, last.lines.size());
    QVERIFY(posError < 0.15);
    QVERIFY(drError > 3 * posError);
    QVERIFY(last.lines.size() >= 4);
    QVERIFY(problems.isEmpty());

    thread.quit();
    QVERIFY(thread.wait(5000));
    // The worker is deleted on its thread's finish; nothing left to check on it.
  }

  // A landmark reader 0.3 m ahead, 0.1 m left and turned 10° (issue 15): with its mount
  // set, a tag seen by it is mapped where it is; without, 0.3 m off.
  void rangeBearingSightingsFromAMountedSensor() {
    const Eigen::Vector3d mount(0.3, 0.1, 10.0 * M_PI / 180.0);
    const Eigen::Vector3d robotPose(1.0, 2.0, 0.5);
    const Eigen::Vector2d tag(4.0, 3.5);  // world
    // What the mounted reader measures: the tag from the sensor's pose in the world.
    const Eigen::Vector3d sensorPose(robotPose.x() + std::cos(robotPose.z()) * mount.x() - std::sin(robotPose.z()) * mount.y(),
                                     robotPose.y() + std::sin(robotPose.z()) * mount.x() + std::cos(robotPose.z()) * mount.y(),
                                     robotPose.z() + mount.z());
    const Eigen::Vector2d d = tag - sensorPose.head<2>();
    RangeBearingReading reading;
    reading.subject = 31;
    reading.range = d.norm();
    reading.bearing = slam::normaliseAngle(std::atan2(d.y(), d.x()) - sensorPose.z());
    double error[2] = {0, 0};
    for (const bool mounted : {true, false}) {
      runtime::SlamWorkerOptions opt;
      opt.initialPoseSigma = 0.001;
      runtime::SlamWorker worker(opt);
      std::optional<slam::SlamSnapshot> last;
      connect(&worker, &runtime::SlamWorker::snapshotReady, this, [&](const slam::SlamSnapshot &s) { last = s; });
      if (mounted) worker.setRangeBearingMount(1, mount);
      worker.deadReckoning(1, robotPose.x(), robotPose.y(), robotPose.z(), 0.0);
      worker.addRobot(1, robotPose.x(), robotPose.y(), robotPose.z(), 0.0);
      for (int k = 1; k <= 5; ++k) {
        worker.deadReckoning(1, robotPose.x(), robotPose.y(), robotPose.z(), 0.1 * k);
        RangeBearingSightings s;
        s.robot = 1;
        s.receivedAt = 0.1 * k;
        s.readings = {reading};
        worker.rangeBearing(s);
      }
      worker.publishNow();
      QVERIFY(last && last->points.size() == 1);
      error[mounted] = (last->points[0].position - tag).norm();
    }
    qInfo("tag mapped %.4f m from the truth with the mount, %.4f m without", error[1], error[0]);
    QVERIFY2(error[1] < 0.01, qPrintable(QString::number(error[1])));
    QVERIFY(error[0] > 0.2);
  }

  // Placement in time (issue 16): a robot turning on the spot at 1 rad/s sights a tag 3.5 m
  // away. Sightings taken between two odometry reports, delivered after the later one
  // ("late") or before it ("early"), are placed by the pose of their instant and map the
  // tag where it is; stamped on arrival they are placed up to 0.05 rad off.
  void sightingsArePlacedAtTheirAcquisition() {
    const Eigen::Vector2d tag(4.0, 3.5);
    auto poseAt = [](double t) { return Eigen::Vector3d(1.0, 2.0, slam::normaliseAngle(0.5 + 1.0 * t)); };
    auto sightingAt = [&](double t) {
      const Eigen::Vector3d p = poseAt(t);
      const Eigen::Vector2d d = tag - p.head<2>();
      RangeBearingSightings s;
      s.robot = 1;
      RangeBearingReading r;
      r.subject = 31;
      r.range = d.norm();
      r.bearing = slam::normaliseAngle(std::atan2(d.y(), d.x()) - p.z());
      s.readings = {r};
      return s;
    };
    enum Case { Late, Early, Arrival };
    double error[3] = {0, 0, 0};
    long placed[3] = {0, 0, 0};
    for (const Case c : {Late, Early, Arrival}) {
      runtime::SlamWorkerOptions opt;
      opt.initialPoseSigma = 0.001;
      runtime::SlamWorker worker(opt);
      std::optional<slam::SlamSnapshot> last;
      connect(&worker, &runtime::SlamWorker::snapshotReady, this, [&](const slam::SlamSnapshot &s) { last = s; });
      const Eigen::Vector3d start = poseAt(0.0);
      worker.deadReckoning(1, start.x(), start.y(), start.z(), 0.0);
      worker.addRobot(1, start.x(), start.y(), start.z(), 0.0);
      for (int k = 1; k <= 20; ++k) {
        const double t = 0.1 * k;
        RangeBearingSightings s = sightingAt(t - 0.05);
        s.receivedAt = t;
        s.takenAt = c == Arrival ? std::nan("") : t - 0.05;
        if (c == Early) worker.rangeBearing(s);  // taken after the last report: waits for the next
        const Eigen::Vector3d p = poseAt(t);
        worker.deadReckoning(1, p.x(), p.y(), p.z(), t);
        if (c != Early) worker.rangeBearing(s);
      }
      worker.applyAllWaiting();
      worker.publishNow();
      QVERIFY(last && last->points.size() == 1);
      error[c] = (last->points[0].position - tag).norm();
      placed[c] = worker.counters().placedAtAcquisition;
    }
    qInfo("tag mapped %.4f m off (late), %.4f m (early), %.4f m (on arrival)", error[Late], error[Early], error[Arrival]);
    QVERIFY2(error[Late] < 0.01, qPrintable(QString::number(error[Late])));
    QVERIFY2(error[Early] < 0.01, qPrintable(QString::number(error[Early])));
    QVERIFY2(error[Arrival] > 0.05, qPrintable(QString::number(error[Arrival])));
    QCOMPARE(placed[Late], 20L);
    QCOMPARE(placed[Early], 20L);
    QCOMPARE(placed[Arrival], 0L);
  }

  // A depth camera turned 90° to the left on one robot (issue 15): the wall 2 m ahead of
  // the camera is the wall y = 2 of the robot at the origin; with the default mount it
  // would be x = 2.
  void depthCloudsFromARobotsOwnMount() {
    DepthCloud cloud;
    cloud.robot = 1;
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 30; ++j) cloud.xyz.insert(cloud.xyz.end(), {2.0f, -1.0f + i * 0.05f, -0.4f + j * 0.027f});
    double azimuth[2] = {0, 0};
    for (const bool mounted : {true, false}) {
      runtime::SlamWorker worker{runtime::SlamWorkerOptions{}};
      std::optional<slam::SlamSnapshot> last;
      connect(&worker, &runtime::SlamWorker::snapshotReady, this, [&](const slam::SlamSnapshot &s) { last = s; });
      if (mounted) worker.setDepthMount(1, runtime::DepthMount{0.1, 0.0, 0.5, 0.0, 0.0, M_PI / 2});
      worker.deadReckoning(1, 0, 0, 0, 0.0);
      worker.addRobot(1, 0, 0, 0, 0.0);
      for (int k = 1; k <= 5; ++k) {
        worker.deadReckoning(1, 0, 0, 0, 0.2 * k);
        cloud.receivedAt = 0.2 * k;
        worker.depthCloud(cloud);
      }
      worker.publishNow();
      QVERIFY(last && !last->planes.empty());
      QVERIFY2(std::abs(last->planes[0].params(0) - 2.0) < 0.05, qPrintable(QString::number(last->planes[0].params(0))));
      azimuth[mounted] = last->planes[0].params(1);
    }
    QVERIFY2(std::abs(slam::normaliseAngle(azimuth[1] - M_PI / 2)) < 0.02, qPrintable(QString::number(azimuth[1])));
    QVERIFY2(std::abs(slam::normaliseAngle(azimuth[0])) < 0.02, qPrintable(QString::number(azimuth[0])));
  }
};

QTEST_GUILESS_MAIN(TestSlamWorker)
#include "test_slam_worker.moc"
