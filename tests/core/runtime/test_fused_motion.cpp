// SLAM's motion input (issue 16's wiring, headless): a short run of the thesis-office
// scenario (runScenario, as `cairn run`) with motion = Fused feeds the pose-fusion filter
// from real cairn-robot reports — robot 1 with its IMU and compass fused, robot 2 without an
// IMU staying on its wheels — and reports which input each robot had, with finite poses,
// and that robot 1's late vision headings reached its filter;
// the default stays the wheels, and the report says so.
#include "runtime/pose_fusion_feed.h"
#include "runtime/scenario.h"
#include "runtime/scenario_run.h"
#include "runtime/team_runtime.h"
#include "support/team_harness.h"

#include <QJsonObject>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using namespace cairn;

namespace {

const QString kScenario = QStringLiteral(CAIRN_SOURCE_DIR "/resources/scenarios/thesis-office.json");

runtime::ScenarioRunOptions shortRun(const QString &db) {
  QString error;
  const auto scenario = runtime::loadScenario(kScenario, &error);
  if (!scenario) qFatal("%s", qPrintable(error));
  runtime::ScenarioRunOptions options;
  options.scenario = *scenario;
  options.duration = 12;
  options.databaseUri = db;
  options.withTrajectories = true;
  return options;
}

QJsonObject robotJson(const runtime::ScenarioRunResult &r, int id) {
  return r.json.value(QStringLiteral("robots")).toObject().value(QString::number(id)).toObject();
}

}  // namespace

class TestFusedMotion : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QVERIFY(dir_.isValid());
    QVERIFY2(testing::robotProgramProblem().isEmpty(), qPrintable(testing::robotProgramProblem()));
    qputenv("CAIRN_ROBOT_BIN", testing::robotProgram().toLocal8Bit());
  }

  void namesAndDefaults() {
    QCOMPARE(runtime::ScenarioRunOptions{}.motion, runtime::MotionSource::Wheels);
    QCOMPARE(runtime::TeamRuntimeOptions{}.motion, runtime::MotionSource::Wheels);
    QCOMPARE(runtime::motionSourceFromName("fused"), std::optional(runtime::MotionSource::Fused));
    QCOMPARE(runtime::motionSourceFromName("wheels"), std::optional(runtime::MotionSource::Wheels));
    QVERIFY(!runtime::motionSourceFromName("gyro"));
    QCOMPARE(QString(runtime::motionSourceName(runtime::MotionSource::Fused)), QStringLiteral("fused"));
    // Settings derived from the models, not left at the filter's defaults where the robot differs.
    const runtime::PoseFusionFeedSettings s = runtime::builtInRobotFusionSettings();
    QVERIFY(s.metresPerTick > 0 && s.metresPerTick < 1e-4);
    QVERIFY(!s.filter.useAccelerometer);
    QVERIFY(s.filter.fieldThresholdPercent > 0.5 && s.filter.fieldThresholdPercent < 5.0);
  }

  void defaultRunStaysOnWheels() {
    const runtime::ScenarioRunResult r = runtime::runScenario(shortRun(dir_.filePath(QStringLiteral("wheels.sqlite"))));
    QVERIFY2(r.ok, qPrintable(r.error));
    QCOMPARE(r.json.value(QStringLiteral("motion")).toString(), QStringLiteral("wheels"));
    for (const int id : {1, 2}) {
      const QJsonObject robot = robotJson(r, id);
      QCOMPARE(robot.value(QStringLiteral("motion")).toString(), QStringLiteral("wheels"));
      QVERIFY(!robot.contains(QStringLiteral("motion_counters")));
    }
  }

  void fusedRunFusesTheRobotsWithAnImu() {
    runtime::ScenarioRunOptions options = shortRun(dir_.filePath(QStringLiteral("fused.sqlite")));
    options.motion = runtime::MotionSource::Fused;
    QCOMPARE(options.scenario.robots.size(), 2);
    // Robot 2 without an IMU: it has no gyro to fuse and must stay on its wheels.
    options.scenario.robots[1].sensors = QStringList{"laser", "ultrasonic", "infrared", "bumpers", "compass", "battery"};
    // Robot 1 with its default sensors and the vision heading, 0.3 s late: through cairn-robot --sensors and
    // --vision, the console's layout and SlamFeed into the filter, applied at its frames' time.
    options.scenario.robots[0].sensors =
        QStringList{"laser", "ultrasonic", "infrared", "bumpers", "compass", "imu", "gps", "battery", "landmarks", "vision"};
    options.scenario.robots[0].vision = sim::VisionHeadingOptions{};
    options.scenario.robots[0].vision->latency = 0.3;
    const runtime::ScenarioRunResult r = runtime::runScenario(options);
    QVERIFY2(r.ok, qPrintable(r.error));
    QCOMPARE(r.json.value(QStringLiteral("motion")).toString(), QStringLiteral("fused"));

    const QJsonObject one = robotJson(r, 1), two = robotJson(r, 2);
    QCOMPARE(one.value(QStringLiteral("motion")).toString(), QStringLiteral("fused"));
    QCOMPARE(two.value(QStringLiteral("motion")).toString(), QStringLiteral("wheels"));
    QVERIFY(!two.contains(QStringLiteral("motion_counters")));
    const QJsonObject counters = one.value(QStringLiteral("motion_counters")).toObject();
    qInfo("robot 1: %d fusion steps, %d IMU reports, compass %d applied / %d refused", counters.value("fusion_steps").toInt(),
          counters.value("imu_reports").toInt(), counters.value("compass_applied").toInt(),
          counters.value("compass_refused").toInt());
    // 10 Hz dead reckoning for about 12 s, less the join.
    QVERIFY2(counters.value(QStringLiteral("fusion_steps")).toInt() > 60, "the filter was not stepped");
    QVERIFY(counters.value(QStringLiteral("imu_reports")).toInt() > 60);
    QVERIFY2(counters.value(QStringLiteral("compass_applied")).toInt() > 0, "no compass reading reached the filter");
    QCOMPARE(counters.value(QStringLiteral("out_of_order")).toInt(), 0);
    qInfo("robot 1: vision %d applied / %d refused, latency %d ms", counters.value("vision_applied").toInt(),
          counters.value("vision_refused").toInt(), counters.value("vision_latency_ms").toInt());
    // 5 Hz, 5 % dropped, for the 12 s less the join; none too old for the 1 s history.
    QVERIFY2(counters.value(QStringLiteral("vision_applied")).toInt() > 30, "the vision headings did not reach the filter");
    QCOMPARE(counters.value(QStringLiteral("vision_refused_too_old")).toInt(), 0);
    QCOMPARE(counters.value(QStringLiteral("vision_latency_ms")).toInt(), 300);
    {
      // Recorded into their own table, each with its frame's time 0.3 s before its arrival.
      QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("fused-check"));
      db.setDatabaseName(dir_.filePath(QStringLiteral("fused.sqlite")));
      QVERIFY(db.open());
      QSqlQuery q(db);
      QVERIFY(
          q.exec(QStringLiteral("SELECT COUNT(*), MIN(latency_s), MAX(latency_s), SUM(heading_deg < 0 OR heading_deg >= 360), "
                                "SUM(device_time_s IS NULL) FROM vision_heading")));
      QVERIFY(q.next());
      qInfo("vision_heading: %lld rows, latency %.3f-%.3f s", q.value(0).toLongLong(), q.value(1).toDouble(),
            q.value(2).toDouble());
      QVERIFY(q.value(0).toLongLong() >= counters.value(QStringLiteral("vision_applied")).toInt());
      QCOMPARE(q.value(1).toDouble(), 0.3);
      QCOMPARE(q.value(2).toDouble(), 0.3);
      QCOMPARE(q.value(3).toLongLong(), 0LL);
      QCOMPARE(q.value(4).toLongLong(), 0LL);
      QVERIFY(q.exec(QStringLiteral("SELECT COUNT(*) FROM generic_reports WHERE packet_name = 'VisionHeadingData'")));
      QVERIFY(q.next());
      QCOMPARE(q.value(0).toLongLong(), 0LL);
      q = QSqlQuery();
      db.close();
    }
    QSqlDatabase::removeDatabase(QStringLiteral("fused-check"));

    for (const int id : {1, 2}) {
      const eval::RobotFigures &f = r.report.robots.at(id);
      qInfo("robot %d (%s): ATE %.3f m, dead reckoning ATE %.3f m, %.1f m driven", id, f.motion.c_str(), f.ateRmse,
            f.deadReckoningAteRmse, f.distance);
      QVERIFY(f.distance > 1.0);
      QVERIFY(std::isfinite(f.ateRmse) && f.ateRmse < 0.5);
      QVERIFY(std::isfinite(f.deadReckoningAteRmse) && f.deadReckoningAteRmse < 0.5);
      QVERIFY(!f.trajectory.empty());
      for (const auto &p : f.trajectory) QVERIFY(std::isfinite(p[1]) && std::isfinite(p[2]) && std::isfinite(p[3]));
    }
  }
};

QTEST_GUILESS_MAIN(TestFusedMotion)
#include "test_fused_motion.moc"
