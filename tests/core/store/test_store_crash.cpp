// Crash safety (issue 3): a writer process streaming reports is killed with SIGKILL
// mid-stream; the reopened database passes the integrity check and holds every report
// submitted more than one batch interval before the kill, with no gaps.
#include "store/report_queries.h"
#include "store/store_check.h"

#include <QDateTime>
#include <QProcess>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

#include <csignal>

using namespace cairn;

class TestStoreCrash : public QObject {
  Q_OBJECT
 private slots:
  void everyReportOlderThanOneBatchSurvivesSigkill() {
    constexpr int kFlushIntervalMs = 100;
    constexpr double kSlackS = 0.25;  // commit time on a shared, busy machine
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("crash.db"));
    QProcess writer;
    writer.start(QStringLiteral(CAIRN_BIN_DIR "/store_crash_writer"), {path, QString::number(kFlushIntervalMs)});
    QVERIFY2(writer.waitForStarted(), qPrintable(writer.errorString()));
    QVERIFY(writer.waitForReadyRead(10000));
    QCOMPARE(writer.readLine().trimmed(), QByteArray("ready"));
    QTest::qWait(1500);
    const double killedAt = QDateTime::currentMSecsSinceEpoch() / 1000.0;
    ::kill(static_cast<pid_t>(writer.processId()), SIGKILL);
    QVERIFY(writer.waitForFinished(5000));
    QCOMPARE(writer.exitStatus(), QProcess::CrashExit);

    StoreConnection c(StoreSettings::sqliteFile(path));
    QCOMPARE(c.open(), QString());
    const StoreCheckReport check = StoreCheck::run(c);
    QVERIFY2(check.ok(), qPrintable(check.toText()));
    QSqlQuery q(c.database());
    QVERIFY(q.exec(QStringLiteral("SELECT COUNT(*), MIN(v), MAX(v), MAX(time_s) FROM odometry")) && q.next());
    const qint64 rows = q.value(0).toLongLong();
    const double newest = q.value(3).toDouble();
    qInfo("%lld rows survived; newest %.3f s before the kill", static_cast<long long>(rows), killedAt - newest);
    QVERIFY(rows > 1000);
    QCOMPARE(q.value(1).toLongLong(), 0);
    QCOMPARE(q.value(2).toLongLong(), rows - 1);  // no gaps: batches commit whole, in order
    QVERIFY2(newest >= killedAt - kFlushIntervalMs / 1000.0 - kSlackS,
             qPrintable(QStringLiteral("newest row %1 s before the kill").arg(killedAt - newest)));
  }
};

QTEST_GUILESS_MAIN(TestStoreCrash)
#include "test_store_crash.moc"
