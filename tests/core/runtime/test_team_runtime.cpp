// The team runtime end to end without a window: the thesis-office scenario's two simulated
// robots (real cairn-robot processes on pseudo-terminals) drive their tours for a short
// while; the session must be in the SQLite file, SLAM must hold line features, and the
// trajectory error against the simulator's ground truth must be finite and sane. Plus the
// scenario parser on broken files.
#include "runtime/scenario.h"
#include "runtime/scenario_run.h"

#include <QDir>
#include <QFileInfo>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using namespace cairn::runtime;

namespace {
const QString kRobotProgram = QStringLiteral(CAIRN_BIN_DIR "/cairn-robot");
const QString kScenarios = QStringLiteral(CAIRN_SOURCE_DIR "/resources/scenarios");
const QString kMaps = QStringLiteral(CAIRN_SOURCE_DIR "/resources/maps");

qint64 rowCount(const QString &dbPath, const QString &table) {
  qint64 n = -1;
  {
    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("check"));
    db.setDatabaseName(dbPath);
    if (db.open()) {
      QSqlQuery q(db);
      if (q.exec(QStringLiteral("SELECT COUNT(*) FROM %1").arg(table)) && q.next()) n = q.value(0).toLongLong();
    }
    db.close();
  }
  QSqlDatabase::removeDatabase(QStringLiteral("check"));
  return n;
}
}  // namespace

class TestTeamRuntime : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }
  void shippedScenariosParse();
  void brokenScenarios_data();
  void brokenScenarios();
  void headingsFaceTheNextWaypoint();
  void thesisScenarioHeadless();
};

void TestTeamRuntime::shippedScenariosParse() {
  for (const QString &name : {QStringLiteral("thesis-office"), QStringLiteral("building-4")}) {
    QString error;
    const auto s = loadScenario(kScenarios + QLatin1Char('/') + name + QStringLiteral(".json"), &error);
    QVERIFY2(s, qPrintable(error));
    QCOMPARE(s->name, name);
    QVERIFY(QFileInfo(s->worldPath).isFile());
    QVERIFY(!s->wallsPath.isEmpty());
    QCOMPARE(s->robots.size(), name == QLatin1String("thesis-office") ? 2 : 4);
    for (const ScenarioRobot &r : s->robots) QVERIFY(!r.tour.isEmpty());
  }
  QString error;
  const auto s = loadScenario(kScenarios + QStringLiteral("/thesis-office.json"), &error);
  QVERIFY(s);
  // Opposite ends of the corridor, different tours.
  QVERIFY(std::abs(s->robots[0].x - s->robots[1].x) > 15.0);
  QVERIFY(s->robots[0].tour != s->robots[1].tour);
  // The demo: one robot with the depth camera, the laser on both.
  QVERIFY(!s->robots[0].sensors.contains(QStringLiteral("depth")));
  QVERIFY(s->robots[1].sensors.contains(QStringLiteral("depth")));
  QVERIFY(s->robots[1].sensors.contains(QStringLiteral("laser")));
}

void TestTeamRuntime::brokenScenarios_data() {
  QTest::addColumn<QByteArray>("json");
  QTest::addColumn<QString>("expected");  // part of the message: the field and the problem
  const QByteArray world = "\"world\": \"office_lines.xml\"";
  QTest::newRow("not json") << QByteArray("{ \"world\": ") << QStringLiteral("not valid JSON");
  QTest::newRow("not an object") << QByteArray("[1, 2]") << QStringLiteral("must be a JSON object");
  QTest::newRow("no world") << QByteArray("{\"robots\": []}") << QStringLiteral("world: missing");
  QTest::newRow("world missing") << QByteArray("{\"world\": \"nowhere.xml\", \"robots\": []}") << QStringLiteral("world: ");
  QTest::newRow("unknown field") << QByteArray("{" + world + ", \"robot\": []}") << QStringLiteral("robot: unknown field");
  QTest::newRow("no robots") << QByteArray("{" + world + ", \"robots\": []}") << QStringLiteral("robots: needs a non-empty list");
  QTest::newRow("bad duration") << QByteArray("{" + world + ", \"duration\": -3, \"robots\": []}")
                                << QStringLiteral("duration: must be a positive");
  QTest::newRow("id text") << QByteArray("{" + world + ", \"robots\": [{\"id\": \"one\", \"start\": [1, 6, 0]}]}")
                           << QStringLiteral("robots[0].id: needs a number");
  QTest::newRow("id twice") << QByteArray("{" + world +
                                          ", \"robots\": [{\"id\": 1, \"start\": [1, 6, 0]}, {\"id\": 1, \"start\": [2, 6, 0]}]}")
                            << QStringLiteral("robots[1].id: robot 1 is listed twice");
  QTest::newRow("start short") << QByteArray("{" + world + ", \"robots\": [{\"id\": 1, \"start\": [1, 6]}]}")
                               << QStringLiteral("robots[0].start: needs [x, y, theta]");
  QTest::newRow("start in a wall") << QByteArray("{" + world + ", \"robots\": [{\"id\": 1, \"start\": [5.0, 9.0, 0]}]}")
                                   << QStringLiteral("robots[0].start: robot 1 at (5.00, 9.00) lies within the robot's radius");
  // Issue 20: a line world has no walls off its extent, so a start far outside was "free".
  QTest::newRow("start outside the world") << QByteArray("{" + world + ", \"robots\": [{\"id\": 4, \"start\": [500, -3, 0]}]}")
                                           << QStringLiteral(
                                                  "robots[0].start: robot 4 at (500.00, -3.00) lies outside the world (x ");
  QTest::newRow("waypoint outside the world")
      << QByteArray("{" + world + ", \"robots\": [{\"id\": 2, \"start\": [1, 6, 0], \"tour\": [[2.45, 6.0], [1e6, 6.0]]}]}")
      << QStringLiteral("robots[0].tour[1]: robot 2 at (1000000.00, 6.00) lies outside the world (x ");
  QTest::newRow("waypoint in a wall")
      << QByteArray("{" + world + ", \"robots\": [{\"id\": 1, \"start\": [1, 6, 0], \"tour\": [[2.45, 6.0], [3.5, 7.0]]}]}")
      << QStringLiteral("robots[0].tour[1]: robot 1 at (3.50, 7.00) lies within the robot's radius");
  QTest::newRow("waypoint text") << QByteArray("{" + world +
                                               ", \"robots\": [{\"id\": 1, \"start\": [1, 6, 0], \"tour\": [[2.45, \"x\"]]}]}")
                                 << QStringLiteral("robots[0].tour[0][1]: needs a number");
  QTest::newRow("wheel error") << QByteArray("{" + world +
                                             ", \"robots\": [{\"id\": 1, \"start\": [1, 6, 0], \"wheel_error\": 0.5}]}")
                               << QStringLiteral("robots[0].wheel_error: needs a number from -0.2 to 0.2");
  QTest::newRow("robot field") << QByteArray("{" + world + ", \"robots\": [{\"id\": 1, \"start\": [1, 6, 0], \"speed\": 2}]}")
                               << QStringLiteral("robots[0].speed: unknown field");
  QTest::newRow("sensor unknown")
      << QByteArray("{" + world + ", \"robots\": [{\"id\": 1, \"start\": [1, 6, 0], \"sensors\": [\"laser\", \"lidar\"]}]}")
      << QStringLiteral("robots[0].sensors[1]: unknown sensor \"lidar\" (known: laser, ultrasonic");
  QTest::newRow("sensors not a list") << QByteArray("{" + world +
                                                    ", \"robots\": [{\"id\": 1, \"start\": [1, 6, 0], \"sensors\": \"laser\"}]}")
                                      << QStringLiteral("robots[0].sensors: needs a non-empty list of sensor names");
}

void TestTeamRuntime::brokenScenarios() {
  QFETCH(QByteArray, json);
  QFETCH(QString, expected);
  QString error;
  const auto s = parseScenario(json, kMaps, QStringLiteral("broken.json"), &error);
  QVERIFY(!s);
  QVERIFY2(error.startsWith(QStringLiteral("broken.json: ")), qPrintable(error));
  QVERIFY2(error.contains(expected), qPrintable(error));
}

void TestTeamRuntime::headingsFaceTheNextWaypoint() {
  QString error;
  const auto s = parseScenario(
      "{\"world\": \"office_lines.xml\", \"robots\": [{\"id\": 3, \"start\": [1, 6, 0], "
      "\"tour\": [[2.45, 6.0], [2.45, 9.5, 0.5], [7.0, 6.0]]}]}",
      kMaps, QStringLiteral("ok.json"), &error);
  QVERIFY2(s, qPrintable(error));
  const auto &tour = s->robots[0].tour;
  QCOMPARE(tour.size(), 3);
  QVERIFY(std::abs(tour[0].theta - M_PI / 2) < 1e-9);                           // faces (2.45, 9.5)
  QCOMPARE(tour[1].theta, 0.5);                                                 // given
  QVERIFY(std::abs(tour[2].theta - std::atan2(6.0 - 9.5, 7.0 - 2.45)) < 1e-9);  // keeps the last leg's heading
  QCOMPARE(s->duration, 120.0);
  QVERIFY(s->wallsPath.endsWith(QStringLiteral("office_lines.xml")));  // a LINEMAP world is its own truth
}

void TestTeamRuntime::thesisScenarioHeadless() {
  if (!QFileInfo(kRobotProgram).isExecutable()) QSKIP("cairn-robot is not built (ninja cairn-robot)");
  qputenv("CAIRN_ROBOT_BIN", kRobotProgram.toLocal8Bit());
  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  QString error;
  auto scenario = loadScenario(kScenarios + QStringLiteral("/thesis-office.json"), &error);
  QVERIFY2(scenario, qPrintable(error));
  ScenarioRunOptions options;
  options.scenario = *scenario;
  options.duration = 25.0;  // real time: the robots run their firmware clocks in real time
  options.databaseUri = dir.filePath(QStringLiteral("team.sqlite"));
  const ScenarioRunResult r = runScenario(options);
  QVERIFY2(r.ok, qPrintable(r.error));

  // Recorded: a session with odometry, laser scans and raw packets of both robots.
  QVERIFY(r.sessionId > 0);
  QVERIFY(r.rowsWritten > 0);
  QCOMPARE(r.rowsRefused, 0u);
  QVERIFY(rowCount(options.databaseUri, QStringLiteral("odometry")) > 2 * 10 * 15);    // 10 Hz each
  QVERIFY(rowCount(options.databaseUri, QStringLiteral("laser_scans")) > 2 * 5 * 15);  // 5 Hz each
  QVERIFY(rowCount(options.databaseUri, QStringLiteral("raw_packets")) > 0);

  // SLAM: both robots in the map, which has line features on the true walls.
  QCOMPARE(int(r.report.robots.size()), 2);
  QVERIFY(r.report.totals.at("scans") > 100);
  QVERIFY2(r.report.map.lines >= 5, qPrintable(QString::number(r.report.map.lines)));
  QVERIFY(r.report.map.matchedLines >= r.report.map.lines / 2);
  QVERIFY(std::isfinite(r.report.map.lineRmse) && r.report.map.lineRmse < 0.15);
  for (const auto &[id, f] : r.report.robots) {
    QVERIFY2(f.tourSent, qPrintable(QStringLiteral("robot %1").arg(id)));
    QVERIFY2(f.distance > 2.0, qPrintable(QStringLiteral("robot %1 drove %2 m").arg(id).arg(f.distance)));  // it drove its tour
    QVERIFY(f.samples > 50);
    QVERIFY2(std::isfinite(f.ateRmse) && f.ateRmse < 0.5, qPrintable(QStringLiteral("robot %1 ATE %2").arg(id).arg(f.ateRmse)));
    QVERIFY(std::isfinite(f.ateRmseUnaligned) && f.ateRmseUnaligned < 1.0);
  }
  // The JSON report has the shape of `cairn slam --report`.
  QVERIFY(r.json.value("robots").toObject().value("1").toObject().contains("ate_rmse"));
  for (const char *key : {"duplicates", "missed_walls", "line_rmse"}) QVERIFY(r.json.value("map").toObject().contains(key));
  QVERIFY(r.json.contains("timing"));
}

QTEST_GUILESS_MAIN(TestTeamRuntime)
#include "test_team_runtime.moc"
