// The real datasets (slow): MRCLAM dataset 6 and the CARMEN logs imported, row counts
// equal to the data lines of the files. Skipped when the data folder is absent.
#include "store/carmen_importer.h"
#include "store/mrclam_importer.h"
#include "store/schema.h"
#include "core/store/test_database.h"
#include "store/store_check.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

using namespace cairn;

using cairn::test::countRows;

namespace {

QString dataDir() {
  const QString env = qEnvironmentVariable("CAIRN_DATA");
  return env.isEmpty() ? QStringLiteral("/work/shared/data") : env;
}

// Data lines of a MRCLAM file: everything but '#' comments and blank lines.
qint64 dataLines(const QString &path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return -1;
  qint64 n = 0;
  while (!f.atEnd()) {
    const QByteArray line = f.readLine().trimmed();
    if (!line.isEmpty() && !line.startsWith('#')) ++n;
  }
  return n;
}

}  // namespace

class TestStoreDatasets : public QObject {
  Q_OBJECT
 private slots:
  void mrclam6RowCountsMatchTheFiles() {
    const QString dir = dataDir() + QStringLiteral("/mrclam6");
    if (!QDir(dir).exists()) QSKIP(qPrintable(QStringLiteral("dataset not found at %1, skipped").arg(dir)));
    QTemporaryDir tmp;
    StoreConnection c(StoreSettings::sqliteFile(tmp.filePath(QStringLiteral("mrclam6.db"))));
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const ImportSummary s = MrclamImporter(c).run(dir);
    QVERIFY2(s.ok(), qPrintable(s.error));
    qint64 odometry = 0, measurements = 0, truth = 0;
    for (int n = 1; n <= 5; ++n) {
      odometry += dataLines(dir + QStringLiteral("/Robot%1_Odometry.dat").arg(n));
      measurements += dataLines(dir + QStringLiteral("/Robot%1_Measurement.dat").arg(n));
      truth += dataLines(dir + QStringLiteral("/Robot%1_Groundtruth.dat").arg(n));
    }
    qInfo("odometry %lld, range-bearing %lld, ground truth %lld", static_cast<long long>(odometry),
          static_cast<long long>(measurements), static_cast<long long>(truth));
    QCOMPARE(countRows(c, QStringLiteral("odometry")), odometry);
    QCOMPARE(countRows(c, QStringLiteral("range_bearing")), measurements);
    QCOMPARE(countRows(c, QStringLiteral("reference_poses")), truth);
    QCOMPARE(countRows(c, QStringLiteral("reference_landmarks")), dataLines(dir + QStringLiteral("/Landmark_Groundtruth.dat")));
    QCOMPARE(countRows(c, QStringLiteral("barcodes")), dataLines(dir + QStringLiteral("/Barcodes.dat")));
    QCOMPARE(countRows(c, QStringLiteral("robots")), 5);
    QSqlQuery unknown(c.database());
    QVERIFY(unknown.exec(QStringLiteral("SELECT COUNT(*) FROM range_bearing WHERE subject IS NULL")) && unknown.next());
    qInfo("range-bearing rows whose barcode names no subject: %lld", unknown.value(0).toLongLong());
    QVERIFY(StoreCheck::run(c).ok());
  }

  void carmenLogsImportEveryScanAndOdometryRecord() {
    const QString dir = dataDir() + QStringLiteral("/carmen");
    if (!QDir(dir).exists()) QSKIP(qPrintable(QStringLiteral("dataset not found at %1, skipped").arg(dir)));
    for (const QString &name : QDir(dir).entryList({QStringLiteral("*.log.gz")})) {
      QProcess zcat;
      zcat.start(QStringLiteral("gzip"), {QStringLiteral("-dc"), dir + '/' + name});
      QVERIFY(zcat.waitForFinished(60000));
      qint64 flaser = 0, odom = 0;
      for (const QByteArray &line : zcat.readAllStandardOutput().split('\n')) {
        if (line.startsWith("FLASER ")) ++flaser;
        if (line.startsWith("ODOM ")) ++odom;
      }
      QTemporaryDir tmp;
      StoreConnection c(StoreSettings::sqliteFile(tmp.filePath(QStringLiteral("carmen.db"))));
      QCOMPARE(Schema::openAndMigrate(c), QString());
      const ImportSummary s = CarmenImporter(c).run(dir + '/' + name);
      QVERIFY2(s.ok(), qPrintable(s.error));
      QCOMPARE(countRows(c, QStringLiteral("laser_scans")), flaser);
      QCOMPARE(countRows(c, QStringLiteral("estimated_poses")), flaser);
      QCOMPARE(countRows(c, QStringLiteral("odometry")), odom);
    }
  }
};

QTEST_GUILESS_MAIN(TestStoreDatasets)
#include "test_store_datasets.moc"
