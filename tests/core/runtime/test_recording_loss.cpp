// Issue 20: a recording into a full disk lost rows and said nothing in its counters (the
// run report's rows_refused was 0, `cairn run` exited 0). The rows a recording could not
// write are counted as lost and named as a problem; TeamRuntimeStatus and ScenarioRunResult
// carry them to the report and the exit code. And a row the database refuses for its values
// (a constraint) held every later row back for ever, retried without end: now the refused
// rows alone are dropped, counted as lost, and the rest is written. No robots needed: rows
// go to the writer.
#include "runtime/recording_session.h"
#include "store/catalog.h"
#include "store/report_writer.h"
#include "store/schema.h"
#include "store/store_connection.h"
#include "team/coordinator.h"

#include "protocol/layout_loader.h"

#include <QSignalSpy>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

using namespace cairn;
using namespace cairn::runtime;

class TestRecordingLoss : public QObject {
  Q_OBJECT
 private slots:
  void rowsAFullDiskRefusesAreCountedAsLost() {
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("full.db"));
    {
      StoreConnection c(StoreSettings::sqliteFile(db));
      QCOMPARE(Schema::openAndMigrate(c), QString());
      // Sessions can begin; every report row fails (a trigger's RAISE is a constraint error:
      // the rows are refused for good, not retried).
      QCOMPARE(c.exec(QStringLiteral("CREATE TRIGGER disk_full BEFORE INSERT ON odometry "
                                     "BEGIN SELECT RAISE(ABORT, 'database or disk is full'); END")),
               QString());
    }
    Coordinator coordinator(builtinRobotLayout());
    RecordingSession recording({db, QStringLiteral("full disk"), QStringLiteral("test"), {}});
    QSignalSpy problems(&recording, &RecordingSession::problem);
    QCOMPARE(recording.begin(&coordinator), QString());
    ReportBatch b;
    for (int i = 0; i < 40; ++i) b.odometry.push_back({{recording.sessionId(), 0, 0, 1.0 * i}, 0, 0, 0, 0, 0, kNotMeasured});
    QVERIFY(recording.writer()->submit(std::move(b)));
    QTRY_VERIFY_WITH_TIMEOUT(!problems.isEmpty(), 5000);  // "… failed … retrying"
    recording.end();
    const RecordingCounters counters = recording.counters();
    QCOMPARE(counters.lost, quint64(40));
    QCOMPARE(counters.queued, quint64(0));
    QVERIFY2(problems.last().at(0).toString().contains(QLatin1String("40 rows could not be written")),
             qPrintable(problems.last().at(0).toString()));
  }

  void rowsTheDatabaseRefusesAreDroppedAloneAndTheRestWritten() {
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("refusing.db"));
    qint64 robot = 0;
    {
      StoreConnection c(StoreSettings::sqliteFile(db));
      QCOMPARE(Schema::openAndMigrate(c), QString());
      RobotRecord r;
      r.name = QStringLiteral("robot 1");
      r.networkId = 1;
      const IdResult id = Catalog(c).ensureRobot(r);
      QVERIFY2(id.ok(), qPrintable(id.error));
      robot = id.id;
      QCOMPARE(c.exec(QStringLiteral("CREATE TRIGGER odd_x BEFORE INSERT ON odometry WHEN NEW.x > 100 "
                                     "BEGIN SELECT RAISE(ABORT, 'x beyond the building'); END")),
               QString());
    }
    Coordinator coordinator(builtinRobotLayout());
    RecordingSession recording({db, QStringLiteral("refusing"), QStringLiteral("test"), {}});
    QSignalSpy problems(&recording, &RecordingSession::problem);
    QCOMPARE(recording.begin(&coordinator), QString());
    const qint64 session = recording.sessionId();
    ReportBatch b;
    const QList<int> refused{7, 23, 41};
    for (int i = 0; i < 50; ++i)
      b.odometry.push_back({{session, robot, 0, 1.0 * i}, refused.contains(i) ? 1000.0 : double(i), 0, 0, 0, 0, kNotMeasured});
    for (int i = 0; i < 5; ++i) b.compass.push_back({{session, robot, 0, 1.0 * i}, 10.0 * i, 0, 0, 0});
    QVERIFY(recording.writer()->submit(std::move(b)));
    QVERIFY(recording.writer()->flush(10000));
    // Later rows are not held back behind the refused ones.
    ReportBatch later;
    for (int i = 50; i < 60; ++i) later.odometry.push_back({{session, robot, 0, 1.0 * i}, double(i), 0, 0, 0, 0, kNotMeasured});
    QVERIFY(recording.writer()->submit(std::move(later)));
    QVERIFY(recording.writer()->flush(10000));
    const WriterStatistics w = recording.writer()->statistics();
    QCOMPARE(w.refusedByDatabaseRows, quint64(3));
    QCOMPARE(w.writtenRows, quint64(50 - 3 + 5 + 10));
    auto named = [&problems] {
      for (const QList<QVariant> &p : problems)
        if (p.at(0).toString().contains(QLatin1String("x beyond the building"))) return true;
      return false;
    };
    QTRY_VERIFY2(named(), "the database's reason was not passed on");  // queued from the writer's thread
    recording.end();
    QCOMPARE(recording.counters().lost, quint64(3));
    StoreConnection c(StoreSettings::sqliteFile(db));
    QCOMPARE(c.open(), QString());
    QSqlQuery q(c.database());
    QVERIFY(q.exec(QStringLiteral("SELECT count(*), sum(x) FROM odometry")));
    QVERIFY(q.next());
    QCOMPARE(q.value(0).toInt(), 57);
    double expected = 0;
    for (int i = 0; i < 60; ++i) expected += refused.contains(i) ? 0.0 : i;
    QCOMPARE(q.value(1).toDouble(), expected);  // exactly the good rows, none twice
  }
};

QTEST_GUILESS_MAIN(TestRecordingLoss)
#include "test_recording_loss.moc"
