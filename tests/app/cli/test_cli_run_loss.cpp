// Issue 20: `cairn run --db` into a full disk printed "retrying", lost the rows, exited 0
// and reported rows_refused 0. The built binary against a database whose report inserts
// fail (a trigger on every table the run's reports go to): exit 1, the loss on stderr and
// in the report's recorder.rows_lost. A trigger's RAISE is a refusal of the rows, so the
// writer drops exactly those and still writes the few rows of tables without one.
#include "store/schema.h"
#include "store/store_connection.h"

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

using namespace cairn;

const QString kCairn = QStringLiteral(CAIRN_BIN_DIR "/cairn");

class TestCliRunLoss : public QObject {
  Q_OBJECT
 private slots:
  void rowsLostToAFullDiskFailTheRun() {
    if (!QFile::exists(QStringLiteral(CAIRN_BIN_DIR "/cairn-robot"))) QSKIP("cairn-robot is not built");
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("full.db")), report = dir.filePath(QStringLiteral("run.json"));
    {
      StoreConnection c(StoreSettings::sqliteFile(db));
      QCOMPARE(Schema::openAndMigrate(c), QString());
      // The disk fills once the session has begun: every row the run records fails (its
      // reports, raw packets, and the estimates and map snapshots of SLAM).
      QStringList tables = Schema::reportTables();
      tables << QStringLiteral("raw_packets") << QStringLiteral("estimated_poses") << QStringLiteral("map_snapshots");
      tables.removeDuplicates();
      for (const QString &table : tables)
        QCOMPARE(c.exec(QStringLiteral("CREATE TRIGGER disk_full_%1 BEFORE INSERT ON %1 "
                                       "BEGIN SELECT RAISE(ABORT, 'database or disk is full'); END")
                            .arg(table)),
                 QString());
    }
    QProcess p;
    p.start(kCairn,
            {QStringLiteral("run"), QStringLiteral("--scenario"), QStringLiteral("thesis-office"), QStringLiteral("--duration"),
             QStringLiteral("4"), QStringLiteral("--db"), db, QStringLiteral("--report"), report});
    QVERIFY(p.waitForFinished(90000));
    const QString stderrText = QString::fromUtf8(p.readAllStandardError());
    QCOMPARE(p.exitStatus(), QProcess::NormalExit);
    QCOMPARE(p.exitCode(), 1);
    QVERIFY2(stderrText.contains(QLatin1String("is incomplete")) && stderrText.contains(QLatin1String("rows lost")),
             qPrintable(stderrText.right(2000)));
    QFile f(report);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QJsonObject recorder = QJsonDocument::fromJson(f.readAll()).object().value(QStringLiteral("recorder")).toObject();
    QVERIFY2(recorder.value(QStringLiteral("rows_lost")).toInteger() > 0, qPrintable(QJsonDocument(recorder).toJson()));
    // Nearly every row goes to a table with a trigger: far more lost than written.
    QVERIFY2(
        recorder.value(QStringLiteral("rows_lost")).toInteger() > 10 * recorder.value(QStringLiteral("rows_written")).toInteger(),
        qPrintable(QJsonDocument(recorder).toJson()));
  }
};

QTEST_GUILESS_MAIN(TestCliRunLoss)
#include "test_cli_run_loss.moc"
