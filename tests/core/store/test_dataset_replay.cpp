// Imported datasets replay (issue 3): a slice of MRCLAM dataset 6 imported into a real
// SQLite file carries its reports as raw packets of the mrclam-robot layout; replayed at
// 20× through a replay link into a coordinator and a SessionRecorder, it gives a second
// session with the same odometry and range-bearing rows (counts, times, values). A team
// robot known in team_robots is recorded under its own row; a recorder with default
// options does not record a replay link again. A CARMEN log replays to the same scans
// and odometry at the wire's precision. Skipped when the data folder is absent.

#include "support/dataset_files.h"
#include "links/link.h"
#include "protocol/layout_loader.h"
#include "store/carmen_importer.h"
#include "store/dataset_import.h"
#include "store/mrclam_importer.h"
#include "store/float_blob.h"
#include "store/replay_reader.h"
#include "store/report_writer.h"
#include "fleet/robot_catalog.h"
#include "store/schema.h"
#include "recording/session_recorder.h"
#include "team/coordinator.h"

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using namespace cairn;

namespace {

using cairn::testing::firstDatasetTime;
using cairn::testing::sliceMrclam;
QString dataDir() { return cairn::testing::datasetDir(); }

// Every row of `table` in one session as (network ID, values…), in a fixed order, with
// NULL as NaN so two sessions compare column by column.
using Row = QList<double>;
QList<Row> sessionRows(StoreConnection &c, const QString &table, const QStringList &columns, qint64 sessionId) {
  QList<Row> rows;
  QSqlQuery q(c.database());
  q.setForwardOnly(true);
  const QString cols = QStringLiteral("t.") + columns.join(QStringLiteral(", t."));
  if (!q.exec(
          QStringLiteral("SELECT r.network_id, t.time_s, %1 FROM %2 t JOIN robots r ON r.id = t.robot_id WHERE t.session_id = %3 "
                         "ORDER BY r.network_id, t.time_s, %1")
              .arg(cols, table)
              .arg(sessionId)))
    qFatal("%s", qPrintable(q.lastQuery()));
  while (q.next()) {
    Row row;
    for (int i = 0; i < columns.size() + 2; ++i) row << (q.value(i).isNull() ? std::nan("") : q.value(i).toDouble());
    rows << row;
  }
  return rows;
}

qint64 count(StoreConnection &c, const QString &table, qint64 sessionId) {
  QSqlQuery q(c.database());
  if (!q.exec(QStringLiteral("SELECT COUNT(*) FROM %1 WHERE session_id = %2").arg(table).arg(sessionId)) || !q.next()) return -1;
  return q.value(0).toLongLong();
}

// Column by column: equal times, values within `tolerance` (NULL only against NULL).
QString compareRows(const QList<Row> &a, const QList<Row> &b, double timeTolerance, double tolerance) {
  if (a.size() != b.size()) return QStringLiteral("%1 rows against %2").arg(a.size()).arg(b.size());
  for (qsizetype i = 0; i < a.size(); ++i)
    for (qsizetype j = 0; j < a[i].size(); ++j) {
      const double x = a[i][j], y = b[i][j];
      const double tol = j == 1 ? timeTolerance : j == 0 ? 0 : tolerance * std::max(1.0, std::abs(x));
      if (std::isnan(x) != std::isnan(y) || (!std::isnan(x) && std::abs(x - y) > tol))
        return QStringLiteral("row %1 column %2: %3 against %4").arg(i).arg(j).arg(x, 0, 'g', 17).arg(y, 0, 'g', 17);
    }
  return {};
}

// A replay link into a coordinator that decodes by the session's stored layouts, with a
// recorder copying it into a new session and one that must not record it.
struct ReplayCopy {
  ReplayCopy(const QString &db, qint64 sessionId, const QString &speed) : writer(StoreSettings::sqliteFile(db)) {
    error = writer.start();
    if (!error.isEmpty()) return;
    QHash<int, ProtocolLayoutPtr> layouts;
    if (error = ReplayReader::robotLayouts(StoreSettings::sqliteFile(db), sessionId, &layouts); !error.isEmpty()) return;
    layoutCount = layouts.size();
    coordinator = std::make_unique<Coordinator>(builtinRobotLayout());
    for (auto it = layouts.cbegin(); it != layouts.cend(); ++it)
      coordinator->setRobotLayout(static_cast<uint8_t>(it.key()), it.value());
    SessionRecorderOptions copying;
    copying.recordReplays = true;
    copy = std::make_unique<SessionRecorder>(StoreSettings::sqliteFile(db), &writer, copying);
    console = std::make_unique<SessionRecorder>(StoreSettings::sqliteFile(db), &writer);
    if (error = copy->begin(QStringLiteral("replayed copy"), QStringLiteral("replay")); !error.isEmpty()) return;
    if (error = console->begin(QStringLiteral("console")); !error.isEmpty()) return;
    const auto settings = LinkSettings::fromUri(QStringLiteral("replay:%1#%2@%3").arg(db).arg(sessionId).arg(speed), &error);
    if (!settings) return;
    link = std::make_unique<Link>(*settings);
    coordinator->addLink(link.get());
    for (SessionRecorder *r : {copy.get(), console.get()}) {
      r->attachCoordinator(coordinator.get());
      r->attachLink(link.get());
    }
    QObject::connect(link.get(), &Link::stateChanged, link.get(), [this](LinkState s, const QString &why) {
      if (s == LinkState::Closed && why.startsWith(QLatin1String("end of session"))) {
        ended = true;
        wallS = clock.elapsed() / 1000.0;
      }
      if (s == LinkState::Lost) lost = why;
    });
    clock.start();
    link->start();
  }
  QString error;
  ReportWriter writer;
  int layoutCount = 0;
  std::unique_ptr<Coordinator> coordinator;
  std::unique_ptr<SessionRecorder> copy, console;
  std::unique_ptr<Link> link;
  QElapsedTimer clock;
  bool ended = false;
  double wallS = 0;
  QString lost;
};

}  // namespace

class TestDatasetReplay : public QObject {
  Q_OBJECT
 private slots:
  void shippedDatasetLayoutsLoad() {
    for (const char *name : {"mrclam-robot", "carmen-robot"}) {
      const ProtocolLayoutPtr layout = datasetLayout(QLatin1String(name));
      QVERIFY2(layout, name);
      QVERIFY(layout->findByName("DeadReckoningData"));
    }
    QVERIFY(datasetLayout(QStringLiteral("mrclam-robot"))->findByName("RangeBearingData"));
    const PacketLayout *laser = datasetLayout(QStringLiteral("carmen-robot"))->findByName("LaserData");
    QVERIFY(laser);
    // The same fragment as the firmware's: a CARMEN scan is decoded by the same assembler.
    QCOMPARE(laser->type, builtinRobotLayout()->findByName("LaserData")->type);
    QVERIFY(!datasetLayout(QStringLiteral("no-such-robot")));
  }

  void mrclamSliceReplaysAt20xToTheSameReports() {
    const QString source = dataDir() + QStringLiteral("/mrclam6");
    if (!QDir(source).exists()) QSKIP(qPrintable(QStringLiteral("dataset not found at %1, skipped").arg(source)));
    QTemporaryDir tmp;
    QVERIFY(QDir().mkpath(tmp.filePath(QStringLiteral("slice"))));
    const double t0 = firstDatasetTime(source + QStringLiteral("/Robot1_Odometry.dat"));
    QVERIFY(t0 > 0);
    QVERIFY(sliceMrclam(source, tmp.filePath(QStringLiteral("slice")), t0 + 40.0));
    const QString db = tmp.filePath(QStringLiteral("team.db"));

    qint64 imported = 0;
    qint64 scoutRow = 0;
    {
      StoreConnection c(StoreSettings::sqliteFile(db));
      QCOMPARE(Schema::openAndMigrate(c), QString());
      const ImportSummary s = MrclamImporter(c).run(tmp.filePath(QStringLiteral("slice")), QStringLiteral("mrclam6 slice"));
      QVERIFY2(s.ok(), qPrintable(s.error));
      imported = s.sessionId;
      QVERIFY(s.rows.value(QStringLiteral("odometry")) > 5 * 1000);
      QVERIFY(s.rows.value(QStringLiteral("range_bearing")) > 50);
      QCOMPARE(s.rows.value(QStringLiteral("raw_packets")),
               s.rows.value(QStringLiteral("odometry")) + s.rows.value(QStringLiteral("range_bearing")));
      QCOMPARE(count(c, QStringLiteral("raw_packets"), imported), s.rows.value(QStringLiteral("raw_packets")));
      // Robot 2 is also a team robot (the wizard's row): the copy is recorded under it.
      RobotDefinition scout;
      scout.networkId = 2;
      scout.name = QStringLiteral("Scout");
      scout.robotClass = QStringLiteral("aerial");
      scout.kinematics = QStringLiteral("multirotor");
      scout.linkUri = QStringLiteral("udp:5610");
      const IdResult saved = RobotCatalog(c).saveTeamRobot(scout, 0, 1.0);
      QVERIFY2(saved.ok(), qPrintable(saved.error));
      scoutRow = saved.id;
    }
    std::vector<RecordedSession> sessions;
    QCOMPARE(ReplayReader::listSessions(StoreSettings::sqliteFile(db), &sessions), QString());
    QCOMPARE(sessions.size(), std::size_t{1});
    const double durationS = sessions[0].durationS();
    QVERIFY(durationS > 30 && durationS <= 40);

    ReplayCopy replay(db, imported, QStringLiteral("20x"));
    QVERIFY2(replay.error.isEmpty(), qPrintable(replay.error));
    QCOMPARE(replay.layoutCount, 5);
    QTRY_VERIFY_WITH_TIMEOUT(replay.ended || !replay.lost.isEmpty(), 60000);
    QVERIFY2(replay.lost.isEmpty(), qPrintable(replay.lost));
    // Paced at 20×: never ahead of the session clock (only a lower bound: a busy machine is later).
    QVERIFY2(replay.wallS >= 0.9 * durationS / 20, qPrintable(QStringLiteral("%1 s for %2 s").arg(replay.wallS).arg(durationS)));
    QCOMPARE(replay.coordinator->robots().size(), qsizetype{5});
    QVERIFY(replay.writer.flush(30000));
    const qint64 copied = replay.copy->sessionId(), console = replay.console->sessionId();
    replay.copy->end();
    replay.console->end();

    StoreConnection c(StoreSettings::sqliteFile(db));
    QCOMPARE(c.open(), QString());
    for (const QString &table : Schema::reportTables()) {
      if (table == QLatin1String("reference_poses")) continue;  // ground truth is no robot report
      QCOMPARE(count(c, table, copied), count(c, table, imported));
      QCOMPARE(count(c, table, console), qint64{0});
    }
    QCOMPARE(count(c, QStringLiteral("raw_packets"), copied), count(c, QStringLiteral("raw_packets"), imported));
    QCOMPARE(count(c, QStringLiteral("raw_packets"), console), qint64{0});
    // Same times (to the millisecond the dataset has) and values (its three decimals are
    // exact at the layout's 0.001 scale; only raw × scale rounding of a double differs).
    const QStringList odometry{QStringLiteral("x"), QStringLiteral("y"), QStringLiteral("theta"),
                               QStringLiteral("v"), QStringLiteral("w"), QStringLiteral("device_time_s")};
    const QList<Row> odoA = sessionRows(c, QStringLiteral("odometry"), odometry, imported);
    QVERIFY(!odoA.isEmpty());
    QCOMPARE(compareRows(odoA, sessionRows(c, QStringLiteral("odometry"), odometry, copied), 1e-6, 1e-12), QString());
    const QStringList rb{QStringLiteral("barcode"), QStringLiteral("subject"), QStringLiteral("range_m"),
                         QStringLiteral("bearing_rad")};
    QCOMPARE(compareRows(sessionRows(c, QStringLiteral("range_bearing"), rb, imported),
                         sessionRows(c, QStringLiteral("range_bearing"), rb, copied), 1e-6, 1e-12),
             QString());
    // The team robot's own row, name and class; the others as heard.
    QSqlQuery q(c.database());
    QVERIFY(q.exec(
        QStringLiteral("SELECT DISTINCT o.robot_id, r.name, r.robot_class FROM odometry o JOIN robots r ON r.id = o.robot_id "
                       "WHERE o.session_id = %1 AND r.network_id = 2")
            .arg(copied)));
    QVERIFY(q.next());
    QCOMPARE(q.value(0).toLongLong(), scoutRow);
    QCOMPARE(q.value(1).toString(), QStringLiteral("Scout"));
    QCOMPARE(q.value(2).toString(), QStringLiteral("aerial"));
    QVERIFY(!q.next());
  }

  void carmenLogReplaysToTheSameScansAndOdometry() {
    const QString log = dataDir() + QStringLiteral("/carmen/aces-corrected.log.gz");
    if (!QFile::exists(log)) QSKIP(qPrintable(QStringLiteral("dataset not found at %1, skipped").arg(log)));
    QTemporaryDir tmp;
    const QString db = tmp.filePath(QStringLiteral("carmen.db"));
    qint64 imported = 0;
    {
      StoreConnection c(StoreSettings::sqliteFile(db));
      QCOMPARE(Schema::openAndMigrate(c), QString());
      const ImportSummary s = CarmenImporter(c).run(log);
      QVERIFY2(s.ok(), qPrintable(s.error));
      imported = s.sessionId;
      // 180 ranges: two fragments per scan.
      QCOMPARE(s.rows.value(QStringLiteral("raw_packets")),
               s.rows.value(QStringLiteral("odometry")) + 2 * s.rows.value(QStringLiteral("laser_scans")));
    }
    ReplayCopy replay(db, imported, QStringLiteral("max"));
    QVERIFY2(replay.error.isEmpty(), qPrintable(replay.error));
    QTRY_VERIFY_WITH_TIMEOUT(replay.ended || !replay.lost.isEmpty(), 60000);
    QVERIFY2(replay.lost.isEmpty(), qPrintable(replay.lost));
    QVERIFY(replay.writer.flush(30000));
    const qint64 copied = replay.copy->sessionId();
    StoreConnection c(StoreSettings::sqliteFile(db));
    QCOMPARE(c.open(), QString());
    const QStringList odometry{QStringLiteral("x"), QStringLiteral("y"), QStringLiteral("theta"), QStringLiteral("v"),
                               QStringLiteral("w")};
    // f32 on the wire (7 digits), the replay's millisecond clock.
    QCOMPARE(compareRows(sessionRows(c, QStringLiteral("odometry"), odometry, imported),
                         sessionRows(c, QStringLiteral("odometry"), odometry, copied), 0.5e-3 + 1e-9, 1e-6),
             QString());
    const QStringList scan{QStringLiteral("angle_min"), QStringLiteral("range_count"), QStringLiteral("complete")};
    QCOMPARE(compareRows(sessionRows(c, QStringLiteral("laser_scans"), scan, imported),
                         sessionRows(c, QStringLiteral("laser_scans"), scan, copied), 0.5e-3 + 1e-9, 1e-9),
             QString());
    // Ranges to the millimetre, the 50 m "no return" of the log as no return.
    QSqlQuery a(c.database()), b(c.database());
    QVERIFY(
        a.exec(QStringLiteral("SELECT ranges, angle_step FROM laser_scans WHERE session_id = %1 ORDER BY time_s").arg(imported)));
    QVERIFY(
        b.exec(QStringLiteral("SELECT ranges, angle_step FROM laser_scans WHERE session_id = %1 ORDER BY time_s").arg(copied)));
    int scans = 0;
    while (a.next()) {
      QVERIFY(b.next());
      QVERIFY(std::abs(a.value(1).toDouble() - b.value(1).toDouble()) < 0.005 * M_PI / 180);
      std::vector<float> ra, rb;
      QVERIFY(decodeFloatBlob(a.value(0).toByteArray(), &ra));
      QVERIFY(decodeFloatBlob(b.value(0).toByteArray(), &rb));
      QCOMPARE(ra.size(), rb.size());
      for (std::size_t i = 0; i < ra.size(); ++i)
        if (std::isfinite(rb[i]))
          QVERIFY2(std::abs(ra[i] - rb[i]) <= 0.0005f, qPrintable(QStringLiteral("scan %1 beam %2").arg(scans).arg(i)));
        else
          QVERIFY(!(ra[i] > 0 && ra[i] <= 65.535f));
      ++scans;
    }
    QVERIFY(scans > 400);
  }
};

QTEST_GUILESS_MAIN(TestDatasetReplay)
#include "test_dataset_replay.moc"
