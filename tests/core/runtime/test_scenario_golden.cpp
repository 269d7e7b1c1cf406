// The thesis-office scenario's figures, pinned (structure issue: "the thesis-office
// scenario's figures, identical before and after"). Two cairn-robot processes on
// pseudo-terminals, links, recorder, SLAM thread, all on the stepped clock (`cairn run
// --speed max`): the robots and the console advance together, so the figures do not depend
// on how busy the machine is. In real time they did: a clean-clone CI run beside other
// builds gave 2 duplicate pairs, where runs on a quiet machine give 0 or 1. The stepped
// runs still vary a little (the SLAM thread's calls may batch differently, within its
// backlog bound); ten of them gave ATE 0.008–0.012 m, line RMSE 0.004–0.006 m, 0–1
// duplicate pairs. The bounds are those of the README's published
// run (ATE 0.008 / 0.011 m, 32 lines all on true walls, line RMSE 0.007 m, 0 duplicates,
// 0 seen walls missed, 20 of 20 tags mapped with RMSE 0.011 m, tours 4/4 and 6/6) widened
// to what repeated runs on a loaded machine gave, far below what a regression gives (dead
// reckoning alone: ATE 0.4–1.4 m, arrival errors 0.24–0.37 m; a broken association:
// duplicates and spurious lines). Arrival errors here: 0.07–0.12 m over runs.
#include "runtime/scenario.h"
#include "runtime/scenario_run.h"

#include <QFileInfo>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using namespace cairn::runtime;

namespace {
const QString kRobotProgram = QStringLiteral(CAIRN_BIN_DIR "/cairn-robot");
const QString kScenarios = QStringLiteral(CAIRN_SOURCE_DIR "/resources/scenarios");
}  // namespace

class TestScenarioGolden : public QObject {
  Q_OBJECT
 private slots:
  void thesisOffice();
};

void TestScenarioGolden::thesisOffice() {
  if (!QFileInfo(kRobotProgram).isExecutable()) QSKIP("cairn-robot is not built (ninja cairn-robot)");
  qputenv("CAIRN_ROBOT_BIN", kRobotProgram.toLocal8Bit());
  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  QString error;
  const auto scenario = loadScenario(kScenarios + QStringLiteral("/thesis-office.json"), &error);
  QVERIFY2(scenario, qPrintable(error));
  ScenarioRunOptions options;
  options.scenario = *scenario;
  options.duration = 120.0;  // simulated seconds
  options.speed = 0.0;       // as fast as the machine allows
  options.databaseUri = dir.filePath(QStringLiteral("golden.sqlite"));
  const ScenarioRunResult r = runScenario(options);
  QVERIFY2(r.ok, qPrintable(r.error));
  const auto &robots = r.report.robots;
  QCOMPARE(int(robots.size()), 2);
  for (const auto &[id, f] : robots) {
    qInfo("robot %d: ATE %.4f m (dead reckoning %.3f m), tour %d/%d, arrival error max %.3f m", id, f.ateRmse,
          f.deadReckoningAteRmse, f.waypointsReached, f.waypoints, f.waypointErrorMax);
    QVERIFY2(std::isfinite(f.ateRmse) && f.ateRmse < 0.03, qPrintable(QStringLiteral("robot %1 ATE %2").arg(id).arg(f.ateRmse)));
    QVERIFY2(f.tourFinished,
             qPrintable(QStringLiteral("robot %1: %2 of %3 waypoints").arg(id).arg(f.waypointsReached).arg(f.waypoints)));
    QVERIFY2(f.waypointErrorMax < 0.2, qPrintable(QStringLiteral("robot %1 arrival error %2 m").arg(id).arg(f.waypointErrorMax)));
  }
  QCOMPARE(robots.at(1).waypoints, 4);
  QCOMPARE(robots.at(2).waypoints, 6);
  const auto &map = r.report.map;
  qInfo("map: %d lines, %d on true walls, line RMSE %.4f m, %d duplicates, %d of %d seen walls missed", map.lines,
        map.matchedLines, map.lineRmse, map.duplicates, map.missedWalls, map.wallsSeen);
  QVERIFY2(map.lines >= 25, qPrintable(QString::number(map.lines)));
  // Live processes are not replayed bit for bit (the SLAM core is chaotic): runs give 0 or
  // 1 extra line (a spurious one or a duplicate pair) in a map of 32–35; two would be a regression.
  QVERIFY2(map.spuriousLines <= 1, qPrintable(QString::number(map.spuriousLines)));
  QVERIFY2(map.duplicates <= 1, qPrintable(QString::number(map.duplicates)));
  QVERIFY2(map.spuriousLines + map.duplicates <= 1,
           qPrintable(QStringLiteral("%1 spurious, %2 duplicates").arg(map.spuriousLines).arg(map.duplicates)));
  QVERIFY2(map.missedWalls <= 1, qPrintable(QString::number(map.missedWalls)));
  QVERIFY2(map.lineRmse < 0.02, qPrintable(QString::number(map.lineRmse)));
  const auto &tags = r.report.landmarks;
  qInfo("tags: %d of %d seen mapped, RMSE %.4f m, max %.4f m, %d spurious, %d duplicates", tags.mapped, tags.seen, tags.rmse,
        tags.maxError, tags.spurious, tags.duplicates);
  QCOMPARE(tags.landmarks, 20);
  QVERIFY2(tags.mapped >= tags.seen - 1 && tags.seen >= 18,
           qPrintable(QStringLiteral("%1 of %2").arg(tags.mapped).arg(tags.seen)));
  QCOMPARE(tags.spurious, 0);
  QCOMPARE(tags.duplicates, 0);
  QVERIFY2(tags.rmse < 0.03, qPrintable(QString::number(tags.rmse)));
  // The online grid against the world's true grid at its 5 cm cells (issue 15: ≥ 97 % of
  // the seen cells agree; runs gave 97.4 % of 77 % seen — the bound leaves room for the
  // cells on either side of a wall lying on a cell boundary).
  QVERIFY(r.report.grid.has_value());
  const auto &grid = *r.report.grid;
  qInfo("grid: %.1f %% of %zu cells seen, %.1f %% agreeing, walls found %.1f %%", 100 * grid.seenShare(), grid.referenceCells,
        100 * grid.agreement(), 100 * grid.wallsFound());
  QVERIFY2(grid.seenShare() > 0.6, qPrintable(QString::number(grid.seenShare())));
  QVERIFY2(grid.agreement() > 0.95, qPrintable(QString::number(grid.agreement())));
  QVERIFY(r.grid.count(cairn::maps::CellState::Occupied) > 0);  // the grid --grid-out saves is the judged one
}

QTEST_GUILESS_MAIN(TestScenarioGolden)
#include "test_scenario_golden.moc"
