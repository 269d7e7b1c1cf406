// Issue 17: a coordinator's occupancy grid reaches the control center. The built `cairn run
// --scenario thesis-office --center udp:…` (two simulated robots, real UDP) reports to a
// ControlCenter in this process; at the end the center holds the coordinator's grid in tiles
// and its fused grid, placed at the coordinator's known frame, says free where the robots
// started and occupied on the office's walls.
#include "center/control_center.h"
#include "center/secure_datagram.h"
#include "runtime/scenario.h"

#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

using namespace cairn;

const QString kCairn = QStringLiteral(CAIRN_BIN_DIR "/cairn");

class TestCliCenterGrid : public QObject {
  Q_OBJECT
 private slots:
  void theCoordinatorsGridIsFusedAtTheCenter() {
    if (!QFile::exists(QStringLiteral(CAIRN_BIN_DIR "/cairn-robot"))) QSKIP("cairn-robot is not built");
    QTemporaryDir dir;
    const QString keyPath = dir.filePath(QStringLiteral("deployment.key"));
    QCOMPARE(center::generateKeyFile(keyPath), QString());
    QString error;
    const auto scenario = runtime::loadScenario(runtime::resolveScenarioPath(QStringLiteral("thesis-office")), &error);
    QVERIFY2(scenario, qPrintable(error));
    const auto &first = scenario->robots.front();

    center::ControlCenterOptions o;
    o.deployment.name = QStringLiteral("test");
    o.deployment.centerPort = 0;
    o.deployment.framesKnown = true;
    o.deployment.coordinators = {{1, {}, {}, Eigen::Vector3d(first.x, first.y, first.theta)}};
    o.key = *center::loadKeyFile(keyPath).key;
    o.updateInterval = 0.2;
    o.gridInterval = 0.2;
    center::ControlCenter c(o);
    QCOMPARE(c.start(), QString());

    QProcess run;
    run.start(kCairn,
              {QStringLiteral("run"), QStringLiteral("--scenario"), QStringLiteral("thesis-office"), QStringLiteral("--duration"),
               QStringLiteral("12"), QStringLiteral("--report"), dir.filePath(QStringLiteral("run.json")),
               QStringLiteral("--center"), QStringLiteral("udp:127.0.0.1:%1").arg(c.port()), QStringLiteral("--coordinator"),
               QStringLiteral("1"), QStringLiteral("--key"), keyPath});
    QVERIFY(run.waitForStarted());
    QElapsedTimer t;
    t.start();
    while (run.state() != QProcess::NotRunning && t.elapsed() < 100000) QTest::qWait(50);
    QTest::qWait(2500);  // the last tiles and a rebuild of the fused grid
    QCOMPARE(run.exitStatus(), QProcess::NormalExit);
    QVERIFY2(run.exitCode() == 0, qPrintable(QString::fromUtf8(run.readAllStandardError()).right(2000)));

    const center::CoordinatorState &state = c.coordinators().at(1);
    QVERIFY(state.grid.tileCount() > 10);
    QCOMPARE(state.grid.counters().undecodable, uint64_t{0});
    const maps::OccupancyGrid &g = c.globalGrid();
    QVERIFY(!g.empty());
    QCOMPARE(g.cellWidth(), 0.1);
    // Both robots' start cells were driven through: free in the global (= world) frame.
    for (const auto &r : scenario->robots) {
      const auto cell = g.cellAt({r.x, r.y});
      QVERIFY(cell);
      QCOMPARE(int(g.at(*cell)), int(maps::CellState::Free));
    }
    QVERIFY2(g.count(maps::CellState::Occupied) > 100, qPrintable(QString::number(g.count(maps::CellState::Occupied))));
    QVERIFY(g.count(maps::CellState::Free) > g.count(maps::CellState::Occupied));  // rooms, not walls
  }
};

QTEST_GUILESS_MAIN(TestCliCenterGrid)
#include "test_cli_center_grid.moc"
