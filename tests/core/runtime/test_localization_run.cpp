// Localization mode end to end (issue 7: "the SLAM core can load such a file as a prior map
// and localize a robot against it"): a real cairn-robot with a large wheel error drives a
// tour in the office world while the team runtime localizes it against the office line map
// (resources/maps/office_lines.xml, the plan's walls). The walls stay fixed — nothing is
// mapped — the scan lines pair with them, and the pose follows the truth in the world frame
// (no alignment: a prior map fixes the frame). A broken line-map file is refused by name.
#include "office_door_scenario.h"
#include "runtime/scenario.h"
#include "runtime/scenario_run.h"

#include <QFile>
#include <QJsonObject>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

using namespace cairn::runtime;

namespace {
const QString &kMaps = cairn::testing::kOfficeMaps;
const QString kName = QStringLiteral("localize-office");
}  // namespace

class TestLocalizationRun : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  void brokenPriorMapIsRefusedByName() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString broken = dir.filePath(QStringLiteral("broken.xml"));
    QFile f(broken);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("<LINEMAP><LINE rho=\"oops\"");
    f.close();
    QString error;
    const auto scenario = cairn::testing::officeDoorScenario(kName, 7, 60, &error);
    QVERIFY2(scenario, qPrintable(error));
    ScenarioRunOptions options;
    options.scenario = *scenario;
    options.duration = 5;
    options.databaseUri = dir.filePath(QStringLiteral("r.sqlite"));
    options.localizeAgainst = broken;
    const ScenarioRunResult r = runScenario(options);
    QVERIFY(!r.ok);
    QVERIFY2(r.error.contains(QStringLiteral("--localize-against")) && r.error.contains(broken), qPrintable(r.error));
  }

  void robotIsLocalizedAgainstTheFixedOfficeWalls() {
    if (const QString problem = cairn::testing::simulateWithRobotProgram(); !problem.isEmpty()) QSKIP(qPrintable(problem));
    QString error;
    const auto scenario = cairn::testing::officeDoorScenario(kName, 7, 60, &error);
    QVERIFY2(scenario, qPrintable(error));
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    ScenarioRunOptions options;
    options.scenario = *scenario;
    options.duration = 60;
    options.databaseUri = dir.filePath(QStringLiteral("r.sqlite"));
    options.stopWhenToursFinished = true;
    options.localizeAgainst = kMaps + QStringLiteral("/office_lines.xml");
    const ScenarioRunResult r = runScenario(options);
    QVERIFY2(r.ok, qPrintable(r.error));
    const cairn::eval::RobotFigures &f = r.report.robots.at(1);
    qInfo(
        "localized: %d walls, %ld lines paired, %ld unpaired; ATE %.3f m unaligned (dead reckoning %.3f m), "
        "tour %d/%d, %d map lines",
        r.priorWalls, r.priorMatched, r.priorUnmatched, f.ateRmseUnaligned, f.deadReckoningAteUnaligned, f.waypointsReached,
        f.waypoints, r.report.map.lines);
    QCOMPARE(r.json.value(QStringLiteral("mode")).toString(), QStringLiteral("localization"));
    QVERIFY(r.priorWalls > 10);
    QVERIFY2(r.priorMatched > 100, "the scans' lines did not pair with the prior walls");
    QCOMPARE(r.report.map.lines, 0);  // the map is fixed: nothing was added to the filter
    QVERIFY2(f.ateRmseUnaligned < 0.10, qPrintable(QString::number(f.ateRmseUnaligned)));
    QVERIFY2(f.deadReckoningAteUnaligned > 2.0 * f.ateRmseUnaligned,
             "dead reckoning was as good as the localization: no drift to correct?");
    QVERIFY(f.tourFinished);
  }
};

QTEST_GUILESS_MAIN(TestLocalizationRun)
#include "test_localization_run.moc"
