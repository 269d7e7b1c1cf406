// The central database of several coordinators (issue 17), run twice by CTest: on SQLite
// and on the real PostgreSQL server of the store_postgres fixture. Sessions tagged with
// their coordinator (migration 7, from an older database too); three coordinators writing
// at once lose no row and `cairn db check` stays clean; batches of every size around the
// statement limits arrive whole (multi-row INSERT on SQLite, binary COPY on PostgreSQL);
// a row breaking a constraint in the middle of a batch fails the batch, named, and the
// writer counts its rows as lost instead of dropping them; an import stays one transaction.
#include "core/store/coordinator_team.h"
#include "core/store/test_database.h"

#include "store/batch_inserter.h"
#include "store/catalog.h"
#include "store/csv_exporter.h"
#include "store/dataset_import.h"
#include "store/report_writer.h"
#include "store/schema.h"
#include "store/store_check.h"

#include <QBuffer>
#include <QSignalSpy>
#include <QSqlQuery>
#include <QtTest>

#include <thread>

using namespace cairn;
using cairn::test::CoordinatorTeam;
using cairn::test::countRows;

class TestStoreCoordinators : public test::DatabaseTest {
  Q_OBJECT

 private slots:
  void coordinatorComesFromTheUri() {
    const auto s = StoreSettings::fromUri(QStringLiteral("postgresql://u@db.example:5433/cairn?coordinator=team%20north"));
    QVERIFY(s.has_value());
    QCOMPARE(s->coordinator, QStringLiteral("team north"));
    QCOMPARE(s->database, QStringLiteral("cairn"));
    QString why;
    QVERIFY(!StoreSettings::fromUri(QStringLiteral("postgresql://u@h/cairn?coordinater=x"), &why));
    QVERIFY2(why.contains(QLatin1String("coordinater")), qPrintable(why));
  }

  // A database of schema 6 with a session in it: migration 7 adds the tag ('' for the
  // old session), a second migration changes nothing, new sessions carry the writer's.
  void migrationTagsSessionsOfAnOlderDatabase() {
    {
      StoreConnection old(db_->settings());
      QCOMPARE(old.open(), QString());
      QCOMPARE(Schema::migrate(old, 6), QString());
      QCOMPARE(old.exec(QStringLiteral("INSERT INTO sessions (name, source, started_at_s) VALUES ('old', 'live', 1)")),
               QString());
    }
    StoreSettings tagged = db_->settings();
    tagged.coordinator = QStringLiteral("north");
    StoreConnection c(tagged);
    QCOMPARE(Schema::openAndMigrate(c), QString());
    QCOMPARE(Schema::openAndMigrate(c), QString());
    QCOMPARE(countRows(c, QStringLiteral("schema_version")), static_cast<qint64>(Schema::migrations().size()));
    QVERIFY(Catalog(c).createSession(QStringLiteral("new"), QStringLiteral("live"), 2).ok());
    QSqlQuery q(c.database());
    QVERIFY(q.exec(QStringLiteral("SELECT name, coordinator FROM sessions ORDER BY id")));
    QVERIFY(q.next());
    QCOMPARE(q.value(0).toString(), QStringLiteral("old"));
    QCOMPARE(q.value(1).toString(), QString());
    QVERIFY(q.next());
    QCOMPARE(q.value(1).toString(), QStringLiteral("north"));
  }

  // Three coordinators start at once against one database (on PostgreSQL all three
  // migrate the empty database at the same moment) and write through their own writers
  // at once: every row arrives under its coordinator, and the check stays clean.
  void threeCoordinatorsWritingAtOnceLoseNoRow() {
    constexpr int kCoordinators = 3, kBatches = 20, kOdometry = 500, kScans = 10;
    std::vector<CoordinatorTeam> teams(kCoordinators);
    std::vector<QString> errors(kCoordinators);
    auto make = [&](int c) {
      errors[c] = test::makeCoordinatorTeam(db_->settings(), QStringLiteral("coordinator %1").arg(c + 1), 2, &teams[c]);
    };
    if (db_->isPostgres()) {
      std::vector<std::thread> starting;
      for (int c = 0; c < kCoordinators; ++c) starting.emplace_back(make, c);
      for (std::thread &t : starting) t.join();
    } else {
      for (int c = 0; c < kCoordinators; ++c) make(c);  // SQLite: one file, migrated by the first
    }
    for (const QString &e : errors) QCOMPARE(e, QString());
    std::vector<std::unique_ptr<ReportWriter>> writers;
    for (const CoordinatorTeam &team : teams) {
      writers.push_back(std::make_unique<ReportWriter>(team.settings));
      QCOMPARE(writers.back()->start(), QString());
    }
    std::vector<std::thread> writing;
    for (int c = 0; c < kCoordinators; ++c)
      writing.emplace_back([&, c] {
        for (int b = 0; b < kBatches; ++b) {
          ReportBatch batch = test::teamOdometry(teams[c], kOdometry, b * 10.0);
          batch.append(test::teamLaserScans(teams[c], kScans, 361, b * 10.0));
          writers[c]->submit(std::move(batch));
        }
      });
    for (std::thread &t : writing) t.join();
    for (auto &w : writers) {
      QVERIFY(w->flush(60000));
      const WriterStatistics s = w->stop();
      QCOMPARE(s.rejectedRows, 0u);
      QCOMPARE(s.lostRows, 0u);
      QCOMPARE(s.writtenRows, static_cast<quint64>(kBatches * (kOdometry + kScans)));
    }
    StoreConnection c(db_->settings());
    QCOMPARE(c.open(), QString());
    std::map<QString, qint64> odometry, scans;
    QCOMPARE(test::rowsByCoordinator(c, QStringLiteral("odometry"), &odometry), QString());
    QCOMPARE(test::rowsByCoordinator(c, QStringLiteral("laser_scans"), &scans), QString());
    QCOMPARE(odometry.size(), std::size_t{kCoordinators});
    for (const CoordinatorTeam &team : teams) {
      QCOMPARE(odometry[team.name], qint64{kBatches * kOdometry});
      QCOMPARE(scans[team.name], qint64{kBatches * kScans});
    }
    const StoreCheckReport check = StoreCheck::run(c);
    QVERIFY2(check.ok(), qPrintable(check.toText()));
    QCOMPARE(check.sessionsByCoordinator.size(), kCoordinators);
    for (int i = 0; i < kCoordinators; ++i) {
      QCOMPARE(check.sessionsByCoordinator[i].first, teams[i].name);
      QCOMPARE(check.sessionsByCoordinator[i].second, 1);
    }
    QVERIFY(check.toText().contains(QLatin1String("coordinator 2")));
    // The export shows who wrote each session.
    QBuffer csv;
    QVERIFY(csv.open(QIODevice::WriteOnly));
    QCOMPARE(CsvExporter::exportTable(c, QStringLiteral("sessions"), csv), QString());
    const QList<QByteArray> lines = csv.data().split('\n');
    QVERIFY2(lines[0].split(',').contains("coordinator"), lines[0].constData());
    for (const CoordinatorTeam &team : teams)  // the session of each, in the order they started
      QVERIFY2(csv.data().contains("," + team.name.toUtf8() + "\n"), csv.data().constData());
  }

  // Around the statement limits: one row; exactly one multi-row statement (SQLite) and
  // one more; exactly as many odometry rows as one PostgreSQL statement could bind
  // (65535 parameters / 10 columns), and one more — COPY has no such limit. Every row
  // arrives once, its values intact, the last one too.
  void batchesOfEverySizeArriveWhole() {
    StoreConnection c(db_->settings());
    CoordinatorTeam team;
    QCOMPARE(test::makeCoordinatorTeam(db_->settings(), QStringLiteral("sizes"), 3, &team), QString());
    QCOMPARE(c.open(), QString());
    BatchInserter inserter(c);
    constexpr int kParameterLimitRows = 65535 / 10;
    const int sizes[] = {1, BatchInserter::kRowsPerStatement, BatchInserter::kRowsPerStatement + 1, kParameterLimitRows,
                         kParameterLimitRows + 1};
    qint64 total = 0;
    double t0 = 0;
    for (int n : sizes) {
      ReportBatch b = test::teamOdometry(team, n, t0);
      b.odometry.back().v = kNotMeasured;  // NULL in the last row of every batch
      b.append(test::teamLaserScans(team, n % 50 + 1, 361, t0));
      QCOMPARE(inserter.write(b), QString());
      total += n;
      QCOMPARE(countRows(c, QStringLiteral("odometry")), total);
      QSqlQuery q(c.database());
      QVERIFY(q.exec(QStringLiteral("SELECT robot_id, x, v, device_time_s FROM odometry WHERE time_s = %1")
                         .arg(t0 + (n - 1) * 0.01, 0, 'g', 17)));
      QVERIFY2(q.next(), qPrintable(QStringLiteral("the last of %1 rows is missing").arg(n)));
      QCOMPARE(q.value(0).toLongLong(), team.robots[static_cast<std::size_t>(n - 1) % 3]);
      QCOMPARE(q.value(1).toDouble(), 0.001 * (n - 1));
      QVERIFY(q.value(2).isNull());
      QCOMPARE(q.value(3).toDouble(), 0.01 * (n - 1));
      QVERIFY(!q.next());
      t0 += n;
    }
    QCOMPARE(countRows(c, QStringLiteral("laser_scans")), qint64{2 + 15 + 16 + 4 + 5});
  }

  // A row in the middle of a batch that refers to no robot, or misses a NOT NULL value:
  // the write fails naming the table, none of the batch is kept, the next batch goes in;
  // through the writer the refused row alone is dropped (counted as lost, the database's
  // reason in writeFailed) and the 299 others are written — retrying it would hold every
  // later row back for ever (issue 20).
  void aBadRowInTheMiddleFailsTheWholeBatch() {
    CoordinatorTeam team;
    QCOMPARE(test::makeCoordinatorTeam(db_->settings(), QStringLiteral("strict"), 2, &team), QString());
    StoreConnection c(team.settings);
    QCOMPARE(c.open(), QString());
    BatchInserter inserter(c);
    ReportBatch orphan = test::teamOdometry(team, 300, 0);
    orphan.odometry[150].stamp.robotId = 987654;
    const QString refused = inserter.write(orphan);
    QVERIFY2(refused.contains(QLatin1String("odometry")), qPrintable(refused));
    QVERIFY2(refused.contains(QLatin1String("foreign key"), Qt::CaseInsensitive), qPrintable(refused));
    QCOMPARE(countRows(c, QStringLiteral("odometry")), 0);
    ReportBatch unangled = test::teamLaserScans(team, 40, 361, 0);
    unangled.laserScans[20].angleMin = kNotMeasured;  // NaN is NULL, and angle_min is NOT NULL
    const QString empty = inserter.write(unangled);
    QVERIFY2(empty.contains(QLatin1String("laser_scans")), qPrintable(empty));
    QCOMPARE(countRows(c, QStringLiteral("laser_scans")), 0);
    QCOMPARE(inserter.write(test::teamOdometry(team, 300, 0)), QString());
    QCOMPARE(countRows(c, QStringLiteral("odometry")), 300);

    ReportWriterOptions o;
    o.flushIntervalMs = 20;
    o.retryMinMs = 20;
    o.retryMaxMs = 50;
    ReportWriter writer(team.settings, o);
    QCOMPARE(writer.start(), QString());
    QSignalSpy failed(&writer, &ReportWriter::writeFailed);
    QVERIFY(inserter.lastErrorRefusedValues() == false);  // the last write went in
    QVERIFY(writer.submit(std::move(orphan)));
    QVERIFY(writer.flush(10000));
    QTRY_VERIFY_WITH_TIMEOUT(failed.count() >= 1, 5000);
    QVERIFY2(failed.last().at(0).toString().contains(QLatin1String("1 rows were refused")) &&
                 failed.last().at(0).toString().contains(QLatin1String("foreign key"), Qt::CaseInsensitive),
             qPrintable(failed.last().at(0).toString()));
    const WriterStatistics s = writer.stop();
    QCOMPARE(s.lostRows, 1u);
    QCOMPARE(s.refusedByDatabaseRows, 1u);
    QCOMPARE(s.writtenRows, 299u);
    QCOMPARE(countRows(c, QStringLiteral("odometry")), 300 + 299);
  }

  // An import is one transaction around the inserter's batches and the catalog's writes:
  // its rows and its session's span are kept together. The foreign-key checks the COPY
  // did without are back on right after it: a bad row the import writes itself later in
  // the same transaction is refused by the database, and nothing of the import is kept.
  void anImportKeepsItsTransactionAndItsChecks() {
    CoordinatorTeam team;
    QCOMPARE(test::makeCoordinatorTeam(db_->settings(), QStringLiteral("importer"), 2, &team), QString());
    StoreConnection c(team.settings);
    QCOMPARE(c.open(), QString());
    auto rows = [&](DatasetImport &imp, int n) {
      ReportBatch b = test::teamOdometry(team, n, 100);
      for (OdometryRow &r : b.odometry) r.stamp.sessionId = imp.sessionId();
      imp.batch().append(std::move(b));
      imp.span(100);
      imp.span(100 + n * 0.01);
    };
    const ImportSummary kept = DatasetImport::run(c, QStringLiteral("test"), [&](DatasetImport &imp) {
      if (QString e = imp.beginSession(QStringLiteral("imported"), QStringLiteral("test")); !e.isEmpty()) return e;
      rows(imp, 3000);
      return QString();
    });
    QVERIFY2(kept.ok(), qPrintable(kept.error));
    QCOMPARE(countRows(c, QStringLiteral("odometry")), 3000);
    QSqlQuery span(c.database());
    QVERIFY(span.exec(QStringLiteral("SELECT ended_at_s, coordinator FROM sessions WHERE name = 'imported'")) && span.next());
    QCOMPARE(span.value(0).toDouble(), 130.0);
    QCOMPARE(span.value(1).toString(), QStringLiteral("importer"));
    const ImportSummary refused = DatasetImport::run(c, QStringLiteral("test"), [&](DatasetImport &imp) {
      if (QString e = imp.beginSession(QStringLiteral("broken"), QStringLiteral("test")); !e.isEmpty()) return e;
      rows(imp, 20000);  // enough for the import to write them now (dataset_import.cpp)
      if (QString e = imp.flushIfFull(); !e.isEmpty()) return e;
      if (countRows(c, QStringLiteral("odometry")) != 23000) return QStringLiteral("the rows were not written yet");
      return c.exec(
          QStringLiteral("INSERT INTO odometry (session_id, robot_id, time_s) VALUES (%1, 987654, 1)").arg(imp.sessionId()));
    });
    QVERIFY(!refused.ok());
    QVERIFY2(refused.error.contains(QLatin1String("foreign key"), Qt::CaseInsensitive), qPrintable(refused.error));
    QCOMPARE(countRows(c, QStringLiteral("odometry")), 3000);
    QCOMPARE(countRows(c, QStringLiteral("sessions")), 2);  // the team's and the kept import's
  }
};

QTEST_GUILESS_MAIN(TestStoreCoordinators)
#include "test_store_coordinators.moc"
