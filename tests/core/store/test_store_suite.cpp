// The store's integration suite, run twice by CTest: on SQLite, and on a real PostgreSQL
// server started by the store_postgres_start fixture (CAIRN_TEST_STORE_ENGINE=postgres).
// Schema and migrations, refusal of foreign and newer databases, the writer thread
// (round trip of every table, overload, retry after a failure), queries, catalog, recorder.
#include "core/store/test_database.h"

#include "protocol/layout_loader.h"
#include "store/batch_inserter.h"
#include "store/catalog.h"
#include "store/csv_exporter.h"
#include "store/float_blob.h"
#include "store/report_queries.h"
#include "store/report_writer.h"
#include "store/schema.h"
#include "recording/session_recorder.h"
#include "store/store_check.h"

#include <QBuffer>
#include <QSignalSpy>
#include <QSqlQuery>
#include <QtTest>

#include <cmath>

using namespace cairn;
using cairn::test::countRows;

namespace {

RobotRecord robotNamed(const QString &name, int networkId) {
  RobotRecord r;
  r.name = name;
  r.networkId = networkId;
  return r;
}

struct Team {
  qint64 session = 0, robot1 = 0, robot2 = 0, laser1 = 0, laser2 = 0;
};

Team makeTeam(StoreConnection &c) {
  Catalog catalog(c);
  Team t;
  t.session = catalog.createSession(QStringLiteral("test"), QStringLiteral("test"), 1000).id;
  t.robot1 = catalog.ensureRobot(robotNamed(QStringLiteral("robot 1"), 1)).id;
  t.robot2 = catalog.ensureRobot(robotNamed(QStringLiteral("robot 2"), 2)).id;
  t.laser1 = catalog.ensureSensor(t.robot1, QStringLiteral("laser"), QStringLiteral("front laser"), {0.1, 0, 0.3, 0, 0, 0}).id;
  t.laser2 = catalog.ensureSensor(t.robot2, QStringLiteral("laser"), QStringLiteral("front laser")).id;
  return t;
}

LaserScanRow scan(qint64 session, qint64 robot, qint64 sensor, double t, int beams = 361) {
  LaserScanRow r;
  r.stamp = {session, robot, sensor, t};
  r.angleMin = -M_PI / 2;
  r.angleStep = M_PI / 360;
  for (int i = 0; i < beams; ++i) r.ranges.push_back(i % 50 == 7 ? std::nanf("") : 0.5f + 0.01f * static_cast<float>(i));
  r.maxRange = 30;
  return r;
}

}  // namespace

class TestStoreSuite : public test::DatabaseTest {
  Q_OBJECT

 private slots:
  void migratesAnEmptyDatabaseToTheLatestVersion() {
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    SchemaState state;
    QCOMPARE(Schema::inspect(c, &state), QString());
    QCOMPARE(state.version, Schema::latestVersion());
    for (const QString &table : Schema::tables()) QVERIFY2(state.tables.contains(table), qPrintable(table));
    QCOMPARE(Schema::migrate(c), QString());  // a second run is a no-op
    QCOMPARE(countRows(c, QStringLiteral("schema_version")), static_cast<qint64>(Schema::migrations().size()));
  }

  // `cairn db check` on either engine: a sound database passes with exact row counts; an
  // orphan report row (its foreign key dropped on PostgreSQL, enforcement off on SQLite)
  // and a schema_version row deleted by hand are each named.
  void checkFindsOrphansAndAnEditedSchemaVersion() {
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    Catalog catalog(c);
    RobotRecord record;
    record.name = QStringLiteral("robot 4");
    record.networkId = 4;
    const IdResult robot = catalog.ensureRobot(record);
    const IdResult session = catalog.createSession(QStringLiteral("check"), QStringLiteral("test"), 1.0);
    QVERIFY(robot.ok() && session.ok());
    for (int i = 0; i < 3; ++i)
      QCOMPARE(c.exec(QStringLiteral("INSERT INTO odometry (session_id, robot_id, time_s, v) VALUES (%1, %2, %3, 0.5)")
                          .arg(session.id)
                          .arg(robot.id)
                          .arg(i)),
               QString());
    StoreCheckReport check = StoreCheck::run(c);
    QVERIFY2(check.ok(), qPrintable(check.toText()));
    QCOMPARE(check.schemaVersion, Schema::latestVersion());
    QCOMPARE(check.rowCounts.size(), Schema::tables().size());
    for (const auto &[table, rows] : check.rowCounts) {
      if (table == QLatin1String("odometry")) QCOMPARE(rows, qint64{3});
      if (table == QLatin1String("robots") || table == QLatin1String("sessions")) QCOMPARE(rows, qint64{1});
      if (table == QLatin1String("laser_scans")) QCOMPARE(rows, qint64{0});
    }

    if (db_->isPostgres())
      QCOMPARE(c.exec(QStringLiteral("ALTER TABLE odometry DROP CONSTRAINT odometry_robot_id_fkey")), QString());
    else
      QCOMPARE(c.exec(QStringLiteral("PRAGMA foreign_keys = OFF")), QString());
    QCOMPARE(c.exec(QStringLiteral("INSERT INTO odometry (session_id, robot_id, time_s) VALUES (%1, 999, 5)").arg(session.id)),
             QString());
    QCOMPARE(c.exec(QStringLiteral("DELETE FROM schema_version WHERE version = 2")), QString());
    check = StoreCheck::run(c);
    QVERIFY(!check.ok());
    QVERIFY(!check.intact);
    const QString problems = check.problems.join(QLatin1Char('\n'));
    QVERIFY2(problems.contains(QLatin1String("no row for version 2")), qPrintable(problems));
    if (db_->isPostgres()) {
      QVERIFY2(problems.contains(QStringLiteral("table odometry: the foreign key robot_id → robots(id) is missing")),
               qPrintable(problems));
      QVERIFY2(problems.contains(QLatin1String("table odometry: 1 rows refer by robot_id to missing rows of robots")),
               qPrintable(problems));
    } else {
      QVERIFY2(problems.contains(QLatin1String("table odometry row")) && problems.contains(QLatin1String("robots")),
               qPrintable(problems));
    }
    QVERIFY(check.toText().contains(QLatin1String("PROBLEMS")));
  }

  void migrationsRunInOrderAndKeepTheData() {
    StoreConnection c(db_->settings());
    QCOMPARE(c.open(), QString());
    QCOMPARE(Schema::migrate(c, 1), QString());
    SchemaState state;
    QCOMPARE(Schema::inspect(c, &state), QString());
    QCOMPARE(state.version, 1);
    QVERIFY(!state.tables.contains(QStringLiteral("odometry")));
    QVERIFY(Catalog(c).ensureRobot(robotNamed(QStringLiteral("early robot"), 9)).ok());
    QCOMPARE(Schema::migrate(c), QString());
    QCOMPARE(Schema::inspect(c, &state), QString());
    QCOMPARE(state.version, Schema::latestVersion());
    QCOMPARE(countRows(c, QStringLiteral("robots")), 1);
    QVERIFY(state.tables.contains(QStringLiteral("odometry")));
  }

  // A database of schema 7 (before operator actions) with a session in it: migration 8 adds
  // operator_actions with its keys, keeps the session, and the table takes rows.
  void migrationAddsOperatorActionsToAnOlderDatabase() {
    QVERIFY(!Schema::tablesOf(7).contains(QStringLiteral("operator_actions")));
    QVERIFY(Schema::tablesOf(8).contains(QStringLiteral("operator_actions")));
    {
      StoreConnection old(db_->settings());
      QCOMPARE(old.open(), QString());
      QCOMPARE(Schema::migrate(old, 7), QString());
      QVERIFY(Catalog(old).createSession(QStringLiteral("before"), QStringLiteral("live"), 1).ok());
      SchemaState state;
      QCOMPARE(Schema::inspect(old, &state), QString());
      QVERIFY(!state.tables.contains(QStringLiteral("operator_actions")));
    }
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    SchemaState state;
    QCOMPARE(Schema::inspect(c, &state), QString());
    QCOMPARE(state.version, Schema::latestVersion());
    QVERIFY(state.tables.contains(QStringLiteral("operator_actions")));
    QCOMPARE(countRows(c, QStringLiteral("sessions")), 1);
    QCOMPARE(countRows(c, QStringLiteral("operator_actions")), 0);
    QStringList keys;
    for (const ForeignKey &k : Schema::foreignKeys())
      if (k.table == QLatin1String("operator_actions")) keys << k.column + QStringLiteral("→") + k.parent;
    QCOMPARE(keys, (QStringList{QStringLiteral("session_id→sessions"), QStringLiteral("robot_id→robots")}));
    const StoreCheckReport check = StoreCheck::run(c);
    QVERIFY2(check.ok(), qPrintable(check.toText()));
  }

  // A confirmed command goes through the recorder and the writer into operator_actions:
  // who, what, for which robot (its robots row), the hazard and the outcome; it counts in
  // `cairn db check` and exports as CSV. Nothing is recorded before the session begins.
  void recorderWritesOperatorActions() {
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    ReportWriter writer(db_->settings());
    QCOMPARE(writer.start(), QString());
    SessionRecorder recorder(db_->settings(), &writer);
    const OperatorAction sent{3,
                              1700000000.25,
                              QStringLiteral("ada"),
                              QStringLiteral("UpdateCommunicationSettings"),
                              QStringLiteral("switches robot 3's communication off"),
                              QStringLiteral("sent")};
    QVERIFY(!recorder.recordOperatorAction(sent));  // no session yet
    QCOMPARE(recorder.begin(QStringLiteral("actions")), QString());
    QVERIFY(recorder.recordOperatorAction(sent));
    QVERIFY(recorder.recordOperatorAction({4, 1700000001.5, QStringLiteral("ada"), QStringLiteral("Mode"),
                                           QStringLiteral("cancels robot 4's tour"),
                                           QStringLiteral("robot 4's link udp:5600 is down")}));
    QVERIFY(writer.flush());
    QCOMPARE(recorder.statistics().operatorActions, 2u);
    QSqlQuery q(c.database());
    QVERIFY(
        q.exec(QStringLiteral("SELECT a.session_id, r.network_id, a.time_s, a.operator, a.command, a.hazard, a.outcome "
                              "FROM operator_actions a JOIN robots r ON r.id = a.robot_id ORDER BY a.id")));
    QVERIFY(q.next());
    QCOMPARE(q.value(0).toLongLong(), recorder.sessionId());
    QCOMPARE(q.value(1).toInt(), 3);
    QCOMPARE(q.value(2).toDouble(), 1700000000.25);
    QCOMPARE(q.value(3).toString(), QStringLiteral("ada"));
    QCOMPARE(q.value(4).toString(), QStringLiteral("UpdateCommunicationSettings"));
    QCOMPARE(q.value(5).toString(), QStringLiteral("switches robot 3's communication off"));
    QCOMPARE(q.value(6).toString(), QStringLiteral("sent"));
    QVERIFY(q.next());
    QCOMPARE(q.value(1).toInt(), 4);
    QCOMPARE(q.value(4).toString(), QStringLiteral("Mode"));
    QCOMPARE(q.value(6).toString(), QStringLiteral("robot 4's link udp:5600 is down"));
    QVERIFY(!q.next());
    const StoreCheckReport check = StoreCheck::run(c);
    QVERIFY2(check.ok(), qPrintable(check.toText()));
    QVERIFY(check.rowCounts.contains({QStringLiteral("operator_actions"), 2}));
    QBuffer csv;
    QVERIFY(csv.open(QIODevice::WriteOnly));
    qint64 rows = 0;
    QCOMPARE(CsvExporter::exportTable(c, QStringLiteral("operator_actions"), csv, &rows), QString());
    QCOMPARE(rows, 2);
    const QList<QByteArray> lines = csv.data().split('\n');
    QCOMPARE(lines[0].trimmed(), QByteArray("id,session_id,robot_id,time_s,operator,command,hazard,outcome"));
    QVERIFY2(lines[1].contains("UpdateCommunicationSettings") && lines[1].contains("sent"), lines[1].constData());
    recorder.end();
  }

  void refusesANewerSchemaWithoutWriting() {
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    QCOMPARE(c.exec(QStringLiteral(
                 "INSERT INTO schema_version (version, description, applied_at_s) VALUES (99, 'from the future', 0)")),
             QString());
    const QString error = Schema::migrate(c);
    QVERIFY2(error.contains(QLatin1String("newer than this Cairn")) && error.contains(QLatin1String("99")), qPrintable(error));
    QVERIFY(error.contains(QLatin1String("nothing was written")));
    QCOMPARE(countRows(c, QStringLiteral("schema_version")), static_cast<qint64>(Schema::migrations().size()) + 1);
    // The writer refuses it the same way, and the caller keeps running.
    ReportWriter writer(db_->settings());
    QVERIFY(writer.start().contains(QLatin1String("newer than this Cairn")));
    const StoreCheckReport check = StoreCheck::run(c);
    QVERIFY(!check.ok());
    QVERIFY(check.error.contains(QLatin1String("99")));
  }

  void refusesAForeignDatabase() {
    StoreConnection c(db_->settings());
    QCOMPARE(c.open(), QString());
    QCOMPARE(c.exec(QStringLiteral("CREATE TABLE customers (id INTEGER, name TEXT)")), QString());
    const QString error = Schema::migrate(c);
    QVERIFY2(error.contains(QLatin1String("not a Cairn database")) && error.contains(QLatin1String("customers")),
             qPrintable(error));
    SchemaState state;
    Schema::inspect(c, &state);
    QCOMPARE(state.tables, QStringList{QStringLiteral("customers")});
  }

  void refusesAFileThatIsNotADatabase() {
    if (db_->isPostgres()) QSKIP("an SQLite file check; PostgreSQL has no database files to damage");
    const QString path = db_->folder() + QStringLiteral("/notes.db");
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(QByteArray(4096, 'x'));
    f.close();
    StoreConnection c(StoreSettings::sqliteFile(path));
    const QString error = c.open();
    QVERIFY2(error.contains(QLatin1String("is not an SQLite database")), qPrintable(error));
    QFile again(path);
    QVERIFY(again.open(QIODevice::ReadOnly));
    QCOMPARE(again.readAll(), QByteArray(4096, 'x'));  // untouched
  }

  void writerRoundTripsEveryReportTable() {
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const Team t = makeTeam(c);
    ReportBatch b;
    OdometryRow odo;
    odo.stamp = {t.session, t.robot1, 0, 1248444175.103};
    odo.x = 1.41277290;
    odo.y = -3.89107760;
    odo.theta = 0.1 + 0.2;
    odo.v = 0.086;
    odo.w = -0.398;
    b.odometry.push_back(odo);
    b.encoders.push_back({{t.session, t.robot1, 0, 1001}, -123456789, 987654321});
    b.laserScans.push_back(scan(t.session, t.robot1, t.laser1, 1002));
    b.ultrasonic.push_back({{t.session, t.robot1, 0, 1003}, {1000, 0}, {0.1715f, std::nanf("")}, 343});
    b.infrared.push_back({{t.session, t.robot1, 0, 1004}, {0.25f, 0.5f}});
    b.bumpers.push_back({{t.session, t.robot1, 0, 1005}, 4, 5});
    b.compass.push_back({{t.session, t.robot1, 0, 1006}, 359.99, 1, 2, 3, 45.5, false});
    b.imu.push_back({{t.session, t.robot1, 0, 1007}, 12.5, 0.1, 0.2, 9.81, 0.01, 0.02, 0.03});
    b.gps.push_back({{t.session, t.robot1, 0, 1008}, 43.6532, -79.3832, 76.5, 2, 9});
    b.battery.push_back({{t.session, t.robot1, 0, 1009}, 12.6, -1.5, 87});
    b.pointClouds.push_back({{t.session, t.robot1, 0, 1010}, {1, 2, 3, 4, 5, 6}});
    b.rangeBearing.push_back({{t.session, t.robot1, 0, 1011}, 14, 2, 3.787, -0.257});
    b.estimatedPoses.push_back({{t.session, t.robot1, 0, 1012}, 1, 2, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1}, QStringLiteral("ekf")});
    b.referencePoses.push_back({{t.session, t.robot1, 0, 1013}, 4, 5, 6, {}, QStringLiteral("truth")});
    // A table without a typed row: by its description, as the recorder writes it.
    b.sensorRows.push_back(
        {sensor_tables::find(QStringLiteral("vision_heading")), {t.session, t.robot1, 0, 1016}, {1015.7, 359.5, 0.3}});
    {
      QVariantList errors;
      for (int i = 0; i < 16; ++i) errors << (i == 5 ? QVariant() : QVariant(0.001 * i));  // a NULL σ among them
      b.sensorRows.push_back({sensor_tables::find(QStringLiteral("pose_fusion")), {t.session, t.robot1, 0, 1017}, errors});
    }
    RawPacketRow raw;
    raw.sessionId = t.session;
    raw.link = QStringLiteral("serial:/dev/ttyUSB0");
    raw.timeS = 1014;
    raw.robotNetworkId = 1;
    raw.packetType = 0x32;
    raw.frame = QByteArray::fromHex("2a2afe0401320037");
    b.rawPackets.push_back(raw);
    // A grid's compressed cells (bytes 0x00 and 0xff included) and a features row without any.
    const QByteArray cells = QByteArray::fromHex("00ff01ff0000ff7f80");
    b.mapSnapshots.push_back(
        {t.session, 0, 1015.25, QStringLiteral("occupancy_grid"), 3, QStringLiteral("{\"cols\": 3}"), cells});
    b.mapSnapshots.push_back({t.session, t.robot2, 1015.25, QStringLiteral("features"), 0, QStringLiteral("[]"), {}});
    const auto submitted = static_cast<qint64>(b.rowCount());
    {
      ReportWriter writer(db_->settings());
      QCOMPARE(writer.start(), QString());
      QVERIFY(writer.submit(std::move(b)));
      QVERIFY(writer.flush());
      QCOMPARE(static_cast<qint64>(writer.statistics().writtenRows), submitted);
    }
    for (const QString &table : Schema::reportTables()) QCOMPARE(countRows(c, table), 1);
    QCOMPARE(countRows(c, QStringLiteral("raw_packets")), 1);

    ReportQueries q(c);
    std::vector<OdometryRow> odometry;
    QCOMPARE(q.odometry({}, &odometry), QString());
    QCOMPARE(odometry.size(), 1u);
    // Doubles come back bit for bit on both engines: the replay and import tests rely on it.
    QCOMPARE(odometry[0].stamp, odo.stamp);
    QCOMPARE(odometry[0].x, odo.x);
    QCOMPARE(odometry[0].theta, 0.1 + 0.2);
    QCOMPARE(odometry[0].w, odo.w);
    QVERIFY(std::isnan(odometry[0].deviceTimeS));
    std::vector<LaserScanRow> scans;
    QCOMPARE(q.laserScans({}, &scans), QString());
    QCOMPARE(scans.size(), 1u);
    const LaserScanRow expected = scan(t.session, t.robot1, t.laser1, 1002);
    QCOMPARE(scans[0].ranges.size(), 361u);
    for (std::size_t i = 0; i < 361; ++i)
      QVERIFY(std::isnan(expected.ranges[i]) ? std::isnan(scans[0].ranges[i]) : scans[0].ranges[i] == expected.ranges[i]);
    QCOMPARE(scans[0].angleStep, expected.angleStep);
    QCOMPARE(scans[0].stamp.sensorId, t.laser1);
    std::vector<PoseRow> poses;
    QCOMPARE(q.poses(QStringLiteral("estimated_poses"), {}, &poses), QString());
    QCOMPARE(poses.size(), 1u);
    QCOMPARE(poses[0].covariance.size(), 9u);
    QCOMPARE(poses[0].source, QStringLiteral("ekf"));
    QSqlQuery frame(c.database());
    QVERIFY(frame.exec(QStringLiteral("SELECT frame, direction FROM raw_packets")) && frame.next());
    QCOMPARE(frame.value(0).toByteArray(), raw.frame);
    QCOMPARE(frame.value(1).toString(), QStringLiteral("in"));
    QSqlQuery map(c.database());
    QVERIFY(
        map.exec(QStringLiteral("SELECT session_id, robot_id, time_s, map_kind, feature_count, features_json, cells "
                                "FROM map_snapshots ORDER BY id")));
    QVERIFY(map.next());
    QCOMPARE(map.value(0).toLongLong(), t.session);
    QVERIFY(map.value(1).isNull());  // the team's map
    QCOMPARE(map.value(2).toDouble(), 1015.25);
    QCOMPARE(map.value(3).toString(), QStringLiteral("occupancy_grid"));
    QCOMPARE(map.value(4).toLongLong(), 3);
    QCOMPARE(map.value(5).toString(), QStringLiteral("{\"cols\": 3}"));
    QCOMPARE(map.value(6).toByteArray(), cells);
    QVERIFY(map.next());
    QCOMPARE(map.value(1).toLongLong(), t.robot2);
    QVERIFY(map.value(6).isNull());
    QVERIFY(!map.next());
  }

  void queriesBySensorTypeRobotTimeAndLatestPose() {
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const Team t = makeTeam(c);
    ReportBatch b;
    for (int i = 0; i < 50; ++i) {
      b.laserScans.push_back(scan(t.session, t.robot1, t.laser1, 100 + i, 16));
      b.laserScans.push_back(scan(t.session, t.robot2, t.laser2, 100.5 + i, 16));
      b.estimatedPoses.push_back({{t.session, t.robot1, 0, 100.0 + i}, 1.0 * i, 0, 0, {}, QStringLiteral("ekf")});
      b.estimatedPoses.push_back({{t.session, t.robot2, 0, 100.0 + 2 * i}, -1.0 * i, 0, 0, {}, QStringLiteral("ekf")});
    }
    QCOMPARE(BatchInserter(c).write(b), QString());
    ReportQueries q(c);
    std::vector<LaserScanRow> scans;
    ReportFilter window;
    window.fromS = 110;
    window.toS = 119.9;
    QCOMPARE(q.laserScans(window, &scans), QString());
    QCOMPARE(scans.size(), 20u);  // both robots: the whole team's scans in the window
    for (std::size_t i = 1; i < scans.size(); ++i) QVERIFY(scans[i - 1].stamp.timeS <= scans[i].stamp.timeS);
    window.robotId = t.robot2;
    QCOMPARE(q.laserScans(window, &scans), QString());
    QCOMPARE(scans.size(), 10u);
    for (const auto &s : scans) QCOMPARE(s.stamp.robotId, t.robot2);
    qint64 n = 0;
    ReportFilter oneRobot;
    oneRobot.sessionId = t.session;
    oneRobot.robotId = t.robot1;
    QCOMPARE(q.count(QStringLiteral("laser_scans"), oneRobot, &n), QString());
    QCOMPARE(n, 50);
    std::vector<PoseRow> latest;
    QCOMPARE(q.latestPoses(QStringLiteral("estimated_poses"), t.session, &latest), QString());
    QCOMPARE(latest.size(), 2u);
    QCOMPARE(latest[0].stamp.robotId, t.robot1);
    QCOMPARE(latest[0].stamp.timeS, 149.0);
    QCOMPARE(latest[0].x, 49.0);
    QCOMPARE(latest[1].stamp.timeS, 198.0);
    QCOMPARE(q.laserScans(ReportFilter{}, &scans), QString());
    QCOMPARE(scans.size(), 100u);
    QVERIFY(q.count(QStringLiteral("robots; DROP TABLE robots"), {}, &n).contains(QLatin1String("not a report table")));
  }

  void catalogKeepsModuleSettingsHistoryAndLayouts() {
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const Team t = makeTeam(c);
    Catalog catalog(c);
    ModuleSettingsChange change{t.robot1,
                                6,
                                QStringLiteral("compass"),
                                QJsonObject{{QStringLiteral("declination"), 2.5}},
                                QStringLiteral("operator"),
                                1000.5,
                                t.session};
    QCOMPARE(catalog.saveModuleSettings(change), QString());
    change.settings = QJsonObject{{QStringLiteral("declination"), -1.25}};
    change.changedBy = QStringLiteral("console");
    change.changedAtS = 1001.5;
    QCOMPARE(catalog.saveModuleSettings(change), QString());
    const auto current = catalog.moduleSettings(t.robot1, 6);
    QVERIFY(current);
    QCOMPARE(current->value(QStringLiteral("declination")).toDouble(), -1.25);
    QSqlQuery h(c.database());
    QVERIFY(h.exec(QStringLiteral("SELECT changed_by, changed_at_s FROM module_settings_history ORDER BY changed_at_s")));
    QVERIFY(h.next());
    QCOMPARE(h.value(0).toString(), QStringLiteral("operator"));
    QVERIFY(h.next());
    QCOMPARE(h.value(1).toDouble(), 1001.5);
    QVERIFY(!h.next());

    const auto layout = builtinRobotLayout();
    const IdResult stored = catalog.storeLayout(*layout, 5);
    QVERIFY(stored.ok());
    QCOMPARE(catalog.storeLayout(*layout, 6).id, stored.id);  // same name and version: kept once
    QCOMPARE(catalog.setRobotLayout(t.robot1, stored.id), QString());
    QSqlQuery j(c.database());
    QVERIFY(j.exec(QStringLiteral("SELECT layout_json FROM protocol_layouts")) && j.next());
    const auto parsed = parseLayout(j.value(0).toString().toUtf8());
    QVERIFY2(parsed.ok(), qPrintable(parsed.error));
    QCOMPARE(parsed.layout->packets().size(), layout->packets().size());
  }

  void overloadIsReportedAndAcceptedRowsAreAllWritten() {
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const Team t = makeTeam(c);
    ReportWriterOptions o;
    o.capacityRows = 100;
    o.flushIntervalMs = 200;
    ReportWriter writer(db_->settings(), o);
    QCOMPARE(writer.start(), QString());
    QSignalSpy overload(&writer, &ReportWriter::overloaded);
    int accepted = 0;
    for (int i = 0; i < 1000; ++i) {
      ReportBatch b;
      b.odometry.push_back({{t.session, t.robot1, 0, 1.0 * i}, 0, 0, 0, 0.1, 0, kNotMeasured});
      accepted += writer.submit(std::move(b)) ? 1 : 0;
    }
    QVERIFY(accepted < 1000);
    QVERIFY(overload.count() >= 1);
    QVERIFY(overload.first().at(1).toString().contains(QLatin1String("refused")));
    QVERIFY(writer.flush());
    const WriterStatistics s = writer.statistics();
    QCOMPARE(s.acceptedRows, static_cast<quint64>(accepted));
    QCOMPARE(s.rejectedRows, static_cast<quint64>(1000 - accepted));
    QCOMPARE(s.writtenRows, static_cast<quint64>(accepted));
    QCOMPARE(countRows(c, QStringLiteral("odometry")), accepted);
  }

  void aFailedWriteIsRetriedWithoutLosingRows() {
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const Team t = makeTeam(c);
    StoreSettings s = db_->settings();
    s.busyTimeoutMs = 50;
    ReportWriterOptions o;
    o.flushIntervalMs = 20;
    o.retryMinMs = 20;
    o.retryMaxMs = 100;
    ReportWriter writer(s, o);
    QCOMPARE(writer.start(), QString());
    QSignalSpy failed(&writer, &ReportWriter::writeFailed);
    QSignalSpy recovered(&writer, &ReportWriter::recovered);
    auto rows = [&](int from, int n) {
      ReportBatch b;
      for (int i = from; i < from + n; ++i)
        b.odometry.push_back({{t.session, t.robot1, 0, 1.0 * i}, 0, 0, 0, 0, 0, kNotMeasured});
      return b;
    };
    QVERIFY(writer.submit(rows(0, 10)));
    QVERIFY(writer.flush());
    if (db_->isPostgres()) {
      // The server drops the writer's connection, as a restart or a network loss would.
      QCOMPARE(db_->adminExec(QStringLiteral("SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE datname = '%1' "
                                             "AND pid <> pg_backend_pid()")
                                  .arg(s.database)),
               QString());
      QVERIFY(writer.submit(rows(10, 10)));
      QTRY_VERIFY_WITH_TIMEOUT(failed.count() >= 1, 5000);
      QVERIFY2(failed.first().at(0).toString().contains(QLatin1String("kept in memory")),
               qPrintable(failed.first().at(0).toString()));
    } else {
      // Another connection holds the write lock: the writer's transaction times out.
      StoreConnection blocker(db_->settings());
      QCOMPARE(blocker.open(), QString());
      QCOMPARE(blocker.exec(QStringLiteral("BEGIN IMMEDIATE")), QString());
      QVERIFY(writer.submit(rows(10, 10)));
      QTRY_VERIFY_WITH_TIMEOUT(failed.count() >= 1, 5000);
      QVERIFY(writer.submit(rows(20, 10)));  // still accepted while failing
      QVERIFY2(failed.first().at(0).toString().contains(QLatin1String("kept in memory")),
               qPrintable(failed.first().at(0).toString()));
      QCOMPARE(blocker.exec(QStringLiteral("ROLLBACK")), QString());
    }
    QVERIFY(writer.flush(10000));
    QTRY_VERIFY(recovered.count() >= 1);
    StoreConnection check(db_->settings());
    QCOMPARE(check.open(), QString());
    const qint64 expected = db_->isPostgres() ? 20 : 30;
    QCOMPARE(countRows(check, QStringLiteral("odometry")), expected);
    QCOMPARE(writer.statistics().writtenRows, static_cast<quint64>(expected));
    QVERIFY(writer.statistics().failedAttempts >= 1);
  }

  // Issue 20: a row the database refuses for its values held every later row back, retried
  // for ever. Now the refused rows alone are dropped (lost, refused by the database) and the
  // others written — SQLite (a trigger's RAISE) and PostgreSQL (a CHECK constraint on COPY).
  void rowsTheDatabaseRefusesAreDroppedAndTheOthersWritten() {
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const Team t = makeTeam(c);
    const QString refusal = db_->isPostgres()
                                ? QStringLiteral("ALTER TABLE odometry ADD CONSTRAINT x_in_building CHECK (x < 100)")
                                : QStringLiteral(
                                      "CREATE TRIGGER x_in_building BEFORE INSERT ON odometry WHEN NEW.x >= 100 "
                                      "BEGIN SELECT RAISE(ABORT, 'x_in_building'); END");
    QCOMPARE(c.exec(refusal), QString());
    ReportWriterOptions o;
    o.flushIntervalMs = 20;
    ReportWriter writer(db_->settings(), o);
    QCOMPARE(writer.start(), QString());
    QSignalSpy failed(&writer, &ReportWriter::writeFailed);
    const QList<int> refused{0, 17, 18, 63};
    ReportBatch b;
    for (int i = 0; i < 64; ++i)
      b.odometry.push_back({{t.session, t.robot1, 0, 1.0 * i}, refused.contains(i) ? 500.0 : 0.5 * i, 0, 0, 0, 0, kNotMeasured});
    for (int i = 0; i < 3; ++i) b.compass.push_back({{t.session, t.robot1, 0, 1.0 * i}, 1.0 * i, 0, 0, 0});
    QVERIFY(writer.submit(std::move(b)));
    QVERIFY(writer.flush(10000));
    ReportBatch later;
    for (int i = 64; i < 70; ++i) later.odometry.push_back({{t.session, t.robot1, 0, 1.0 * i}, 1.0, 0, 0, 0, 0, kNotMeasured});
    QVERIFY(writer.submit(std::move(later)));
    QVERIFY(writer.flush(10000));  // not held back behind the refused rows
    const WriterStatistics w = writer.statistics();
    QCOMPARE(w.refusedByDatabaseRows, quint64(refused.size()));
    QCOMPARE(w.lostRows, quint64(refused.size()));
    QCOMPARE(w.writtenRows, quint64(64 - refused.size() + 3 + 6));
    QTRY_VERIFY(!failed.isEmpty());  // queued from the writer's thread
    QVERIFY2(failed.last().at(0).toString().contains(QLatin1String("x_in_building")), qPrintable(failed.last().at(0).toString()));
    StoreConnection check(db_->settings());
    QCOMPARE(check.open(), QString());
    QCOMPARE(countRows(check, QStringLiteral("odometry")), qint64(64 - refused.size() + 6));
    QCOMPARE(countRows(check, QStringLiteral("compass")), qint64(3));
  }

  // Issue 20: a run into a full disk lost 2,421 rows and reported rows_refused 0. Rows the
  // writer could not write before it stopped are counted as lost now.
  void rowsUnwrittenAtTheStopAreCountedAsLost() {
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const Team t = makeTeam(c);
    // Every odometry insert fails from now on, and not for the rows' values (those are
    // dropped, rowsTheDatabaseRefuses… above): the table is gone, which is as lasting as a
    // full disk and, like it, retried until the stop.
    QCOMPARE(c.exec(QStringLiteral("ALTER TABLE odometry RENAME TO odometry_away")), QString());
    ReportWriterOptions o;
    o.flushIntervalMs = 20;
    o.retryMinMs = 20;
    o.retryMaxMs = 50;
    ReportWriter writer(db_->settings(), o);
    QCOMPARE(writer.start(), QString());
    QSignalSpy failed(&writer, &ReportWriter::writeFailed);
    ReportBatch b;
    for (int i = 0; i < 25; ++i) b.odometry.push_back({{t.session, t.robot1, 0, 1.0 * i}, 0, 0, 0, 0, 0, kNotMeasured});
    QVERIFY(writer.submit(std::move(b)));
    QTRY_VERIFY_WITH_TIMEOUT(failed.count() >= 1, 5000);
    QVERIFY(!writer.flush(200));
    const WriterStatistics s = writer.stop();
    QCOMPARE(s.writtenRows, quint64(0));
    QCOMPARE(s.lostRows, quint64(25));
    QCOMPARE(s.queuedRows + s.inFlightRows, std::size_t{0});
    ReportBatch late;
    late.odometry.push_back({{t.session, t.robot1, 0, 99.0}, 0, 0, 0, 0, 0, kNotMeasured});
    QVERIFY(!writer.submit(std::move(late)));  // after the stop: refused and counted, not queued for nobody
    QCOMPARE(writer.statistics().rejectedRows, quint64(1));
    QCOMPARE(writer.stop().lostRows, quint64(25));
  }

  void recorderMapsReportsByLayoutNameOntoSensorTables() {
    StoreConnection c(db_->settings());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const auto layout = builtinRobotLayout();
    ReportWriter writer(db_->settings());
    QCOMPARE(writer.start(), QString());
    SessionRecorder recorder(db_->settings(), &writer);
    QCOMPARE(recorder.begin(QStringLiteral("live test")), QString());
    auto report = [&](const char *name, const FieldInputs &values, qint64 atMs) {
      DecodedReport r;
      r.robot = 3;
      r.receivedAtMs = atMs;
      r.layout = layout;
      r.packetLayout = layout->findByName(name);
      const auto enc = encodePayload(*r.packetLayout, values);
      r.packet.kind = PacketKind::Report;
      r.packet.dst = 254;
      r.packet.src = 3;
      r.packet.type = r.packetLayout->type;
      r.packet.setPayload(enc.bytes);
      r.values = decodePayload(*r.packetLayout, r.packet.payload());
      return r;
    };
    const DecodedReport odo = report("DeadReckoningData",
                                     {{"time", {12.5}},
                                      {"x", {1.25}},
                                      {"y", {-0.5}},
                                      {"theta", {0.7854}},
                                      {"v", {0.2}},
                                      {"w", {-0.1}},
                                      {"left_ticks", {1000}},
                                      {"right_ticks", {-20}}},
                                     1700000000123);
    recorder.recordPackets(QStringLiteral("serial:/dev/pts/9"), {ReceivedPacket{odo.packet, odo.receivedAtMs}});
    recorder.recordReport(odo);
    recorder.recordReport(report("UltrasonicData", {{"count", {2}}, {"echo", {5831, 0}}}, 1700000000200));
    recorder.recordReport(report("CompassData",
                                 {{"heading", {90.5}}, {"mx", {1}}, {"my", {2}}, {"mz", {3}}, {"field", {50}}, {"accepted", {1}}},
                                 1700000000300));
    recorder.recordReport(report("Ack", {{"command", {0x51}}, {"module", {6}}, {"status", {0}}}, 1700000000400));
    LaserScan s;
    s.robot = 3;
    s.angleMin = -M_PI / 2;
    s.angleStep = M_PI / 360;
    s.ranges.assign(361, 2.5);
    s.receivedAt = 1700000000.5;
    recorder.recordLaserScan(s);
    QVERIFY(writer.flush());
    QCOMPARE(recorder.statistics().mappedReports, 3u);
    QCOMPARE(recorder.statistics().unmappedReports, 1u);
    for (const char *table : {"odometry", "encoders", "ultrasonic", "compass", "laser_scans", "raw_packets"})
      QCOMPARE(countRows(c, QLatin1String(table)), 1);
    ReportQueries q(c);
    std::vector<OdometryRow> odometry;
    QCOMPARE(q.odometry({}, &odometry), QString());
    QCOMPARE(odometry[0].stamp.timeS, 1700000000.123);
    QCOMPARE(odometry[0].x, 1.25);
    QCOMPARE(odometry[0].deviceTimeS, 12.5);
    QSqlQuery u(c.database());
    QVERIFY(u.exec(QStringLiteral("SELECT ranges FROM ultrasonic")) && u.next());
    std::vector<float> ranges;
    QVERIFY(decodeFloatBlob(u.value(0).toByteArray(), &ranges));
    QCOMPARE(ranges.size(), 2u);
    QVERIFY(std::abs(ranges[0] - 1.0f) < 1e-3);  // 5831 µs round trip at 343 m/s
    QVERIFY(std::isnan(ranges[1]));
    QSqlQuery names(c.database());
    QVERIFY(names.exec(
        QStringLiteral("SELECT r.name, s.sensor_type FROM sensors s JOIN robots r ON r.id = s.robot_id ORDER BY s.id")));
    QVERIFY(names.next());
    QCOMPARE(names.value(0).toString(), QStringLiteral("robot 3"));
    QCOMPARE(names.value(1).toString(), QStringLiteral("odometry"));
    recorder.end();
  }
};

QTEST_GUILESS_MAIN(TestStoreSuite)
#include "test_store_suite.moc"
