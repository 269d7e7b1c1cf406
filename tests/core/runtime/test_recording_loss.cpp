// Issue 20: a recording into a full disk lost rows and said nothing in its counters (the
// run report's rows_refused was 0, `cairn run` exited 0). The rows a recording could not
// write are counted as lost and named as a problem; TeamRuntimeStatus and ScenarioRunResult
// carry them to the report and the exit code. No robots needed: rows go to the writer.
#include "runtime/recording_session.h"
#include "store/report_writer.h"
#include "store/schema.h"
#include "store/store_connection.h"
#include "team/coordinator.h"

#include "protocol/layout_loader.h"

#include <QSignalSpy>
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
      // Sessions can begin; every report row fails as on a full disk.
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
};

QTEST_GUILESS_MAIN(TestRecordingLoss)
#include "test_recording_loss.moc"
