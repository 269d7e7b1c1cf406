// The stepped clock of faster-than-real-time runs (issue 19): the clock file between the
// console and its robots (firmware/host/sim_clock.h), the console's SteppedClock that
// advances it only when every robot has run its ticks and the SLAM thread keeps up, a real
// cairn-robot on it (its ticks and truth lines on simulated time), and a short scenario run
// as fast as the machine allows, against the same run's figures in real time.
#include "common/run_clock.h"
#include "office_door_scenario.h"
#include "runtime/scenario_run.h"
#include "runtime/simulated_team.h"
#include "runtime/stepped_clock.h"
#include "sim_clock.h"
#include "support/team_harness.h"

#include <QFile>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <atomic>
#include <thread>

using namespace cairn;
using namespace cairn::runtime;

namespace {

/// A robot of threads: ticks every `tickMs` of the clock and counts its ticks.
struct ThreadRobot {
  sim_clock clock{nullptr, -1};
  std::atomic<int> ticks{0};
  std::atomic<bool> ranAhead{false};  // a tick ran before the clock had reached it
  std::thread thread;

  bool attach(const QString &path, int slot, QString *error) {
    char why[256];
    if (sim_clock_attach(&clock, path.toLocal8Bit().constData(), slot, slot + 1, why, sizeof why) == 0) return true;
    *error = QString::fromLocal8Bit(why);
    return false;
  }
  void run(std::int64_t tickNs) {
    thread = std::thread([this, tickNs] {
      std::int64_t at = sim_clock_now_ns(&clock);
      for (;;) {
        const int r = sim_clock_wait_until(&clock, at, 100);
        if (r < 0) break;
        if (r == 0) continue;
        if (sim_clock_now_ns(&clock) < at) ranAhead = true;
        ++ticks;
        at += tickNs;
        sim_clock_report(&clock, at);
      }
    });
  }
  ~ThreadRobot() {
    if (thread.joinable()) thread.join();
    sim_clock_close(&clock);
  }
};

bool waitFor(const std::function<bool()> &condition, int timeoutMs) {
  QElapsedTimer t;
  t.start();
  while (!condition()) {
    if (t.elapsed() > timeoutMs) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
  }
  return true;
}

}  // namespace

class TestSteppedClock : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  void clockFileRefusesWhatIsNotOne() {
    QTemporaryDir dir;
    sim_clock c{nullptr, -1};
    char why[256];
    QCOMPARE(sim_clock_create(&c, qPrintable(dir.filePath("missing/x.clock")), 0, why, sizeof why), -1);
    QVERIFY2(QByteArray(why).contains("cannot create"), why);
    QFile junk(dir.filePath("junk"));
    QVERIFY(junk.open(QIODevice::WriteOnly));
    junk.write(QByteArray(4096, 'x'));
    junk.close();
    QCOMPARE(sim_clock_attach(&c, qPrintable(junk.fileName()), 0, 1, why, sizeof why), -1);
    QVERIFY2(QByteArray(why).contains("not a clock file"), why);
    QVERIFY(sim_clock_create(&c, qPrintable(dir.filePath("ok.clock")), 1000, why, sizeof why) == 0);
    sim_clock robot{nullptr, -1};
    QCOMPARE(sim_clock_attach(&robot, qPrintable(dir.filePath("ok.clock")), SIM_CLOCK_SLOTS, 1, why, sizeof why), -1);
    QVERIFY2(QByteArray(why).contains("outside"), why);
    sim_clock_close(&c);
  }

  void everyTickRunsAndTimeWaitsForTheSlowest() {
    QTemporaryDir dir;
    QObject context;
    auto backlog = std::make_shared<std::atomic<int>>(0);
    QVERIFY(!runClockSimulated());
    std::array<ThreadRobot, 2> robots;
    {
      SteppedClock clock(SteppedClockOptions{0.0, 4}, &context, backlog);
      QString error;
      QVERIFY2(clock.create(dir.filePath("run.clock"), &error), qPrintable(error));
      QVERIFY(runClockSimulated());
      SteppedClock second(SteppedClockOptions{}, &context, backlog);
      QVERIFY(!second.create(dir.filePath("second.clock"), &error));  // one per process
      QVERIFY2(error.contains("another"), qPrintable(error));
      const std::int64_t origin = runClockMs();
      clock.start(2);
      // Only one robot attached: time stands still.
      QVERIFY2(robots[0].attach(clock.path(), 0, &error), qPrintable(error));
      robots[0].run(10'000'000);
      QTest::qWait(100);
      QCOMPARE(clock.seconds(), 0.0);
      QVERIFY2(robots[1].attach(clock.path(), 1, &error), qPrintable(error));
      robots[1].run(25'000'000);  // a robot with a slower tick
      QVERIFY(waitFor([&] { return clock.seconds() >= 2.0; }, 20000));
      // The SLAM thread falls behind: time waits for it, then goes on.
      backlog->store(10);
      QTest::qWait(50);
      const double held = clock.seconds();
      QTest::qWait(150);
      QCOMPARE(clock.seconds(), held);
      QVERIFY(clock.figures().slamWaits > 0);
      backlog->store(0);
      QVERIFY(waitFor([&] { return clock.seconds() >= held + 1.0; }, 20000));
      QVERIFY(runClockMs() - origin >= 1000 * 3 - 1);  // the run clock is the stepped one
      clock.stop();
      const double end = clock.seconds();
      for (auto &r : robots) r.thread.join();
      // Every tick up to the end ran, none ahead of the clock.
      QVERIFY(std::abs(robots[0].ticks - (int(end / 0.010) + 1)) <= 1);
      QVERIFY(std::abs(robots[1].ticks - (int(end / 0.025) + 1)) <= 1);
      QVERIFY(!robots[0].ranAhead && !robots[1].ranAhead);
      QVERIFY(clock.figures().advances > 0);
    }
    QVERIFY(!runClockSimulated());  // the wall clock again
  }

  void robotProcessTicksOnTheClock() {
    if (const QString problem = testing::simulateWithRobotProgram(); !problem.isEmpty()) QSKIP(qPrintable(problem));
    QTemporaryDir dir;
    QObject context;
    SteppedClock clock(SteppedClockOptions{0.0}, &context, nullptr);
    QString error;
    QVERIFY2(clock.create(dir.filePath("run.clock"), &error), qPrintable(error));
    const double origin = double(runClockMs()) / 1000.0;
    const QString truth = dir.filePath("robot.truth");
    testing::RobotProcess robot(
        3, {"--world", testing::kOfficeMaps + "/office_lines.xml", "--truth", truth, "--clock", clock.path() + ":0"}, dir.path());
    QVERIFY2(robot.start().isEmpty(), "cairn-robot did not start on the clock");
    clock.start(1);
    QVERIFY(waitFor([&] { return clock.seconds() >= 3.0; }, 30000));
    clock.stop();
    QVERIFY(robot.stop(3000));
    QFile file(truth);
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QList<QByteArray> lines = file.readAll().trimmed().split('\n');
    // Ten lines per simulated second, stamped with the clock's time, device time alongside.
    // Counted over the first 3 s of device time: at full speed the clock runs on between
    // seeing 3 s and stop() by however long this thread waited (a busy machine: seconds).
    int firstThreeSeconds = 0;
    for (const QByteArray &line : lines) {
      const QList<QByteArray> fields = line.split(' ');
      QVERIFY(fields.size() >= 2);
      const double stamped = fields[0].toDouble() - origin, device = fields[1].toDouble();
      QVERIFY2(std::abs(stamped - device) < 0.05, qPrintable(QStringLiteral("%1 vs %2").arg(stamped).arg(device)));
      if (device <= 3.0) ++firstThreeSeconds;
    }
    QVERIFY2(firstThreeSeconds >= 29 && firstThreeSeconds <= 31, qPrintable(QString::number(firstThreeSeconds)));
  }

  void badClockArgumentIsUsageError() {
    if (const QString problem = testing::simulateWithRobotProgram(); !problem.isEmpty()) QSKIP(qPrintable(problem));
    QString why;
    const QString program = SimulatedTeam::findRobotProgram(&why);
    for (const QString &bad : {QStringLiteral("nocolon"), QStringLiteral("f:64"), QStringLiteral("f:x"), QStringLiteral(":1")}) {
      QProcess p;
      p.start(program, {"--id", "1", "--pty", "--clock", bad});
      QVERIFY(p.waitForFinished(5000));
      QCOMPARE(p.exitCode(), 2);
      QVERIFY2(p.readAllStandardError().contains("--clock"), qPrintable(bad));
    }
    QTemporaryDir dir;
    QProcess p;  // a clock file that is not there: a clear failure, not a robot on real time
    p.start(program, {"--id", "1", "--pty", "--eeprom", dir.filePath("e.eeprom"), "--clock", dir.filePath("none.clock") + ":0"});
    QVERIFY(p.waitForFinished(5000));
    QCOMPARE(p.exitCode(), 1);
    QVERIFY(p.readAllStandardError().contains("clock file"));
  }

  // The door scenario's 40 s as fast as possible: the tour is driven, SLAM beats dead
  // reckoning, the report says how the clock ran.
  void scenarioRunsAsFastAsPossible() {
    if (const QString problem = testing::simulateWithRobotProgram(); !problem.isEmpty()) QSKIP(qPrintable(problem));
    QString error;
    const auto scenario = testing::officeDoorScenario(QStringLiteral("door-fast"), 5, 40, &error);
    QVERIFY2(scenario, qPrintable(error));
    QTemporaryDir dir;
    ScenarioRunOptions options;
    options.scenario = *scenario;
    options.databaseUri = dir.filePath("fast.sqlite");
    options.speed = 0.0;
    const ScenarioRunResult r = runScenario(options);
    QVERIFY2(r.ok, qPrintable(r.error));
    QVERIFY(r.clock);
    qInfo("40 s simulated in %.1f s of wall time (%.1fx), %ld advances, %ld SLAM waits", r.clock->wallSeconds,
          r.clock->simulatedSeconds / std::max(r.clock->wallSeconds, 1e-9), r.clock->advances, r.clock->slamWaits);
    QVERIFY(r.clock->simulatedSeconds >= 40.0);
    const eval::RobotFigures &f = r.report.robots.at(1);
    qInfo("ATE %.3f m, dead reckoning %.3f m, %d/%d waypoints, %.1f m driven", f.ateRmse, f.deadReckoningAteRmse,
          f.waypointsReached, f.waypoints, f.distance);
    QVERIFY2(f.waypointsReached >= 1, "the tour did not progress on the stepped clock");
    QVERIFY(f.distance > 3.0);
    QVERIFY(f.ateRmse < f.deadReckoningAteRmse);
    QVERIFY(r.json.value("clock").toObject().value("speed").toString() == "max");
    QVERIFY(!runClockSimulated());
  }
};

QTEST_GUILESS_MAIN(TestSteppedClock)
#include "test_stepped_clock.moc"
