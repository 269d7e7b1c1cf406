// Importers and the database subcommands on small hand-made datasets: what is stored,
// all-or-nothing on a bad line (named by file and line), a missing folder, a damaged
// gzip file; export to CSV and `db check` on good, foreign, damaged and newer databases.
#include "cli/store_commands.h"
#include "store/carmen_importer.h"
#include "store/mrclam_importer.h"
#include "store/report_queries.h"
#include "store/schema.h"
#include "store/store_check.h"
#include "core/store/test_database.h"
#include "fuzz/corpus_replay.h"
#include "fuzz/dataset_import_fuzz.h"

#include <QDir>
#include <QFile>
#include <QSqlError>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QtTest>

using namespace cairn;

using cairn::test::countRows;

namespace {

const char *kHeader = "# UTIAS Multi-Robot Cooperative Localization and Mapping Dataset\n# Format\n";

void writeFile(const QString &path, const QByteArray &text) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly));
  f.write(text);
}

// Two robots, three landmarks: barcodes 5/14 are robots, 41/32/23 landmarks.
void writeMrclam(const QString &dir) {
  QDir().mkpath(dir);
  writeFile(dir + "/Barcodes.dat", QByteArray(kHeader) + "  1 \t 5\n  2 \t 14\n  3 \t 41\n  4 \t 32\n  5 \t 23\n");
  writeFile(dir + "/Landmark_Groundtruth.dat",
            QByteArray(kHeader) + "3 1.0 2.0 0.001 0.002\n4 -1.5 0.5 0.001 0.001\n5 0 0 0 0\n");
  for (int n = 1; n <= 2; ++n) {
    writeFile(
        dir + QStringLiteral("/Robot%1_Odometry.dat").arg(n),
        QByteArray(kHeader) + "1248444187.156 \t 0.086 \t -0.398\n1248444187.186 \t 0.1 \t 0\n1248444187.2 \t 0.2 \t 0.1\n");
    writeFile(dir + QStringLiteral("/Robot%1_Measurement.dat").arg(n),
              QByteArray(kHeader) + "1248444189.599 \t 41 \t 3.787 \t -0.257\n1248444189.6 \t 99 \t 1.0 \t 0.5\n");
    writeFile(dir + QStringLiteral("/Robot%1_Groundtruth.dat").arg(n),
              QByteArray(kHeader) + "1248444175.103 \t 1.41277290 \t -3.89107760 \t 2.26960000\n");
  }
}

QByteArray carmenLog() {
  QByteArray log = "# CARMEN Logfile\nPARAM robot_frontlaser_offset 0.0 nohost 0\n";
  log += "ODOM 0 0 0 0 0 0 0.000246 pippo 0.000246\nODOM 0.1 0 0.01 0.2 0.05 0 0.2 pippo 0.2\n";
  QByteArray ranges;
  for (int i = 0; i < 180; ++i) ranges += QByteArray::number(1.0 + i * 0.01) + ' ';
  log += "FLASER 180 " + ranges + "0.6 -0.03 -0.35 0.6 -0.03 -0.35 32.9068 pippo 32.9068\n";
  log += "NEFF 15\n";
  return log;
}

}  // namespace

class TestStoreImport : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;

  StoreSettings freshDb(const QString &name) { return StoreSettings::sqliteFile(tmp_.filePath(name)); }

 private slots:
  void mrclamImportStoresEveryRecordAsOneSession() {
    const QString dir = tmp_.filePath(QStringLiteral("mrclam"));
    writeMrclam(dir);
    StoreConnection c(freshDb(QStringLiteral("m.db")));
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const ImportSummary s = MrclamImporter(c).run(dir);
    QVERIFY2(s.ok(), qPrintable(s.error));
    QCOMPARE(countRows(c, QStringLiteral("odometry")), 6);
    QCOMPARE(countRows(c, QStringLiteral("range_bearing")), 4);
    QCOMPARE(countRows(c, QStringLiteral("reference_poses")), 2);
    QCOMPARE(countRows(c, QStringLiteral("reference_landmarks")), 3);
    QCOMPARE(countRows(c, QStringLiteral("barcodes")), 5);
    QCOMPARE(countRows(c, QStringLiteral("robots")), 2);
    QCOMPARE(s.rows.value(QStringLiteral("odometry")), 6);
    // Every odometry and range-bearing record is also a raw packet of the mrclam-robot layout, for replay.
    QCOMPARE(countRows(c, QStringLiteral("raw_packets")), 6 + 4);
    QCOMPARE(s.rows.value(QStringLiteral("raw_packets")), 6 + 4);
    std::vector<RangeBearingRow> seen;
    QCOMPARE(ReportQueries(c).rangeBearing({}, &seen), QString());
    QCOMPARE(seen.front().barcode, 41);
    QCOMPARE(seen.front().subject, 3);  // resolved through Barcodes.dat
    QCOMPARE(seen.back().subject, 0);   // barcode 99 names no subject
    QSqlQuery span(c.database());
    QVERIFY(span.exec(QStringLiteral("SELECT started_at_s, ended_at_s, source FROM sessions")) && span.next());
    QCOMPARE(span.value(0).toDouble(), 1248444175.103);
    QCOMPARE(span.value(1).toDouble(), 1248444189.6);
    QCOMPARE(span.value(2).toString(), QStringLiteral("mrclam"));
  }

  // Issue 20 (minor): a second import of a dataset made a second session of the same name.
  void reimportGetsADistinctSessionName() {
    QTemporaryDir tmp;
    const QString dir = tmp.filePath(QStringLiteral("mrclam6"));
    writeMrclam(dir);
    StoreConnection c(StoreSettings::sqliteFile(tmp.filePath(QStringLiteral("twice.db"))));
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const ImportSummary first = MrclamImporter(c).run(dir);
    QVERIFY2(first.ok(), qPrintable(first.error));
    QVERIFY(first.warnings.isEmpty());
    QCOMPARE(first.sessionName, QStringLiteral("mrclam6"));
    const ImportSummary second = MrclamImporter(c).run(dir);
    QVERIFY2(second.ok(), qPrintable(second.error));
    QCOMPARE(second.sessionName, QStringLiteral("mrclam6 (2)"));
    QCOMPARE(second.warnings.size(), 1);
    QVERIFY2(second.warnings.front().contains(QLatin1String("already has a session named 'mrclam6'")),
             qPrintable(second.warnings.front()));
    QSqlQuery q(c.database());
    QVERIFY(q.exec(QStringLiteral("SELECT name FROM sessions ORDER BY id")));
    QStringList names;
    while (q.next()) names << q.value(0).toString();
    QCOMPARE(names, (QStringList{QStringLiteral("mrclam6"), QStringLiteral("mrclam6 (2)")}));
  }

  void mrclamBadLineIsNamedAndNothingIsStored() {
    const QString dir = tmp_.filePath(QStringLiteral("mrclam-bad"));
    writeMrclam(dir);
    writeFile(dir + "/Robot2_Odometry.dat",
              QByteArray(kHeader) + "1248444187.156 \t 0.086 \t -0.398\n1248444187.186 \t zero \t 0\n");
    StoreConnection c(freshDb(QStringLiteral("mbad.db")));
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const ImportSummary s = MrclamImporter(c).run(dir);
    QVERIFY(!s.ok());
    QVERIFY2(s.error.contains(QLatin1String("Robot2_Odometry.dat:4")) && s.error.contains(QLatin1String("'zero'")),
             qPrintable(s.error));
    QCOMPARE(countRows(c, QStringLiteral("sessions")), 0);
    QCOMPARE(countRows(c, QStringLiteral("odometry")), 0);
    QVERIFY(MrclamImporter(c).run(tmp_.filePath(QStringLiteral("nowhere"))).error.contains(QLatin1String("no such folder")));
    QVERIFY(MrclamImporter(c).run(tmp_.path()).error.contains(QLatin1String("is not a MRCLAM dataset folder")));
  }

  // Issue 20: with Robot4_Odometry.dat missing robots 1-3 were imported and robot 5, complete
  // on disk, was left out without a word. Now the missing file is named and nothing is stored.
  void mrclamMissingRobotFileIsNamedAndNothingIsStored_data() {
    QTest::addColumn<QString>("removed");
    QTest::newRow("odometry of a middle robot") << QStringLiteral("Robot2_Odometry.dat");
    QTest::newRow("measurements of a middle robot") << QStringLiteral("Robot2_Measurement.dat");
    QTest::newRow("ground truth of the last robot") << QStringLiteral("Robot3_Groundtruth.dat");
    QTest::newRow("odometry of the first robot") << QStringLiteral("Robot1_Odometry.dat");
  }
  void mrclamMissingRobotFileIsNamedAndNothingIsStored() {
    QFETCH(QString, removed);
    QTemporaryDir tmp;
    const QString dir = tmp.filePath(QStringLiteral("mrclam-gap"));
    writeMrclam(dir);
    for (const char *kind : {"Odometry", "Measurement", "Groundtruth"})  // a third robot, complete
      QVERIFY(QFile::copy(dir + QStringLiteral("/Robot2_%1.dat").arg(QLatin1String(kind)),
                          dir + QStringLiteral("/Robot3_%1.dat").arg(QLatin1String(kind))));
    {
      StoreConnection c(StoreSettings::sqliteFile(tmp.filePath(QStringLiteral("all.db"))));
      QCOMPARE(Schema::openAndMigrate(c), QString());
      const ImportSummary s = MrclamImporter(c).run(dir);
      QVERIFY2(s.ok(), qPrintable(s.error));
      QCOMPARE(countRows(c, QStringLiteral("robots")), 3);
    }
    QVERIFY(QFile::remove(dir + QLatin1Char('/') + removed));
    StoreConnection c(StoreSettings::sqliteFile(tmp.filePath(QStringLiteral("gap.db"))));
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const ImportSummary s = MrclamImporter(c).run(dir);
    QVERIFY(!s.ok());
    QVERIFY2(s.error.contains(removed + QLatin1String(" is missing")), qPrintable(s.error));
    QCOMPARE(countRows(c, QStringLiteral("sessions")), 0);
    QCOMPARE(countRows(c, QStringLiteral("odometry")), 0);
    QCOMPARE(
        cli::runImportCommand({QStringLiteral("mrclam"), dir, QStringLiteral("--db"), tmp.filePath(QStringLiteral("gap.db"))}),
        1);
    QCOMPARE(countRows(c, QStringLiteral("sessions")), 0);
  }

  // Issue 20: one odometry line stamped 1.0 made a session from 1970 to 2009 whose replay
  // stalled. Times that are not finite, absurd or far out of order are bad lines now.
  void mrclamBadTimeIsNamedAndNothingIsStored_data() {
    QTest::addColumn<QByteArray>("odometry");
    QTest::addColumn<QString>("message");
    const QByteArray ok = "1248444187.156 \t 0.086 \t -0.398\n";
    QTest::newRow("out of order") << ok + "1.0 \t 0.1 \t 0\n" << QStringLiteral("Robot2_Odometry.dat:4: time 1.000 is");
    QTest::newRow("first line far before the rest")
        << QByteArray("1.0 \t 0.1 \t 0\n") + ok << QStringLiteral("Robot2_Odometry.dat:4: time 1248444187.156 is");
    QTest::newRow("nan") << ok + "nan \t 0.1 \t 0\n" << QStringLiteral("Robot2_Odometry.dat:4: 'nan' is not a finite number");
    QTest::newRow("inf") << ok + "inf \t 0.1 \t 0\n" << QStringLiteral("Robot2_Odometry.dat:4: 'inf' is not a finite number");
    // "nan" and "inf" parse as numbers: a velocity of nan reached the database's NOT NULL.
    QTest::newRow("nan velocity") << ok + "1248444187.186 \t nan \t 0\n"
                                  << QStringLiteral("Robot2_Odometry.dat:4: 'nan' is not a finite number");
    QTest::newRow("1e300") << ok + "1e300 \t 0.1 \t 0\n"
                           << QStringLiteral("Robot2_Odometry.dat:4: time 1e+300 s is not a plausible");
    QTest::newRow("-1e300") << "-1e300 \t 0.1 \t 0\n" + ok
                            << QStringLiteral("Robot2_Odometry.dat:3: time -1e+300 s is not a plausible");
  }
  void mrclamBadTimeIsNamedAndNothingIsStored() {
    QFETCH(QByteArray, odometry);
    QFETCH(QString, message);
    QTemporaryDir tmp;
    const QString dir = tmp.filePath(QStringLiteral("mrclam-time"));
    writeMrclam(dir);
    writeFile(dir + "/Robot2_Odometry.dat", QByteArray(kHeader) + odometry);
    StoreConnection c(StoreSettings::sqliteFile(tmp.filePath(QStringLiteral("t.db"))));
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const ImportSummary s = MrclamImporter(c).run(dir);
    QVERIFY(!s.ok());
    QVERIFY2(s.error.contains(message), qPrintable(s.error));
    QCOMPARE(countRows(c, QStringLiteral("sessions")), 0);
    QCOMPARE(countRows(c, QStringLiteral("raw_packets")), 0);
  }

  void carmenBadTimeIsNamedAndNothingIsStored() {
    QTemporaryDir tmp;
    StoreConnection c(StoreSettings::sqliteFile(tmp.filePath(QStringLiteral("t.db"))));
    QCOMPARE(Schema::openAndMigrate(c), QString());
    QByteArray ranges;
    for (int i = 0; i < 180; ++i) ranges += "1.5 ";
    auto flaser = [&](const char *t) { return "FLASER 180 " + ranges + "0.6 -0.03 -0.35 0.6 -0.03 -0.35 " + t + " pippo 5\n"; };
    // A scan far before the previous one: named; ODOM stamped 0 among the scans (as in the
    // shared "corrected" logs) is accepted, an ODOM stamped 1e300 is not.
    const QString scans = tmp.filePath(QStringLiteral("scans.log"));
    writeFile(scans, flaser("1000.5") + "ODOM 0 0 0 0 0 0 0 pippo 0\n" + flaser("1001") + flaser("10"));
    ImportSummary s = CarmenImporter(c).run(scans);
    QVERIFY2(!s.ok() && s.error.contains(QLatin1String("scans.log:4: time 10.000 is 991.000 s before")), qPrintable(s.error));
    const QString odom = tmp.filePath(QStringLiteral("odom.log"));
    writeFile(odom, flaser("1000.5") + "ODOM 0 0 0 0 0 0 0 pippo 0\nODOM 0 0 0 0 0 0 1e300 pippo 0\n");
    s = CarmenImporter(c).run(odom);
    QVERIFY2(!s.ok() && s.error.contains(QLatin1String("odom.log:3: time 1e+300 s is not a plausible")), qPrintable(s.error));
    QCOMPARE(countRows(c, QStringLiteral("sessions")), 0);
    writeFile(odom, flaser("1000.5") + "ODOM 0 0 0 0 0 0 0 pippo 0\n" + flaser("1001"));
    s = CarmenImporter(c).run(odom);
    QVERIFY2(s.ok(), qPrintable(s.error));
    QCOMPARE(countRows(c, QStringLiteral("odometry")), 1);
  }

  // "nan" and "inf" parse as numbers: a FLASER pose of nan failed at the database's NOT NULL
  // without naming the line, and a range of inf was stored as "no return".
  void carmenNonFiniteFieldIsNamedAndNothingIsStored_data() {
    QTest::addColumn<int>("field");
    QTest::addColumn<QByteArray>("value");
    QTest::newRow("range nan") << 8 << QByteArray("nan");
    QTest::newRow("range inf") << 3 << QByteArray("inf");
    QTest::newRow("pose x nan") << 183 << QByteArray("nan");
    QTest::newRow("odometry y -inf") << 187 << QByteArray("-inf");
  }
  void carmenNonFiniteFieldIsNamedAndNothingIsStored() {
    QFETCH(int, field);
    QFETCH(QByteArray, value);
    QTemporaryDir tmp;
    StoreConnection c(StoreSettings::sqliteFile(tmp.filePath(QStringLiteral("t.db"))));
    QCOMPARE(Schema::openAndMigrate(c), QString());
    QList<QByteArray> words{"FLASER", "180"};
    for (int i = 0; i < 180; ++i) words << "1.5";
    words << "0.6"
          << "-0.03"
          << "-0.35"
          << "0.6"
          << "-0.03"
          << "-0.35"
          << "1000.5"
          << "pippo"
          << "5";
    words[field - 1] = value;  // fields counted from 1, as the message counts them
    const QString path = tmp.filePath(QStringLiteral("nonfinite.log"));
    writeFile(path, "ODOM 0 0 0 0 0 0 1000 pippo 0\n" + words.join(' ') + "\n");
    const ImportSummary s = CarmenImporter(c).run(path);
    QVERIFY(!s.ok());
    QVERIFY2(s.error.contains(QStringLiteral("nonfinite.log:2: field %1 '%2' is not a finite number").arg(field).arg(value)),
             qPrintable(s.error));
    QCOMPARE(countRows(c, QStringLiteral("sessions")), 0);
    QCOMPARE(countRows(c, QStringLiteral("laser_scans")), 0);
  }

  void carmenImportStoresScansPosesAndOdometry() {
    const QString path = tmp_.filePath(QStringLiteral("small.log"));
    writeFile(path, carmenLog());
    StoreConnection c(freshDb(QStringLiteral("c.db")));
    QCOMPARE(Schema::openAndMigrate(c), QString());
    const ImportSummary s = CarmenImporter(c).run(path);
    QVERIFY2(s.ok(), qPrintable(s.error));
    QCOMPARE(s.skipped.value(QStringLiteral("NEFF")), 1);
    std::vector<LaserScanRow> scans;
    QCOMPARE(ReportQueries(c).laserScans({}, &scans), QString());
    QCOMPARE(scans.size(), 1u);
    QCOMPARE(scans[0].ranges.size(), 180u);
    QCOMPARE(scans[0].ranges[10], 1.1f);
    QCOMPARE(scans[0].stamp.timeS, 32.9068);
    QCOMPARE(scans[0].angleMin, -M_PI / 2);
    std::vector<PoseRow> poses;
    QCOMPARE(ReportQueries(c).poses(QStringLiteral("estimated_poses"), {}, &poses), QString());
    QCOMPARE(poses.size(), 1u);
    QCOMPARE(poses[0].theta, -0.35);
    std::vector<OdometryRow> odometry;
    QCOMPARE(ReportQueries(c).odometry({}, &odometry), QString());
    QCOMPARE(odometry.size(), 2u);
    QCOMPARE(countRows(c, QStringLiteral("raw_packets")), 2 + 2);  // two ODOM, one 180-range scan in two fragments
    QCOMPARE(odometry[1].v, 0.2);
    QCOMPARE(odometry[1].w, 0.05);
  }

  void carmenBadRecordAndDamagedGzipAreNamed() {
    const QString path = tmp_.filePath(QStringLiteral("bad.log"));
    writeFile(path, "ODOM 0 0 0 0 0 0 0.1 pippo 0.1\nFLASER 180 1 2 3\n");
    StoreConnection c(freshDb(QStringLiteral("cbad.db")));
    QCOMPARE(Schema::openAndMigrate(c), QString());
    ImportSummary s = CarmenImporter(c).run(path);
    QVERIFY2(s.error.contains(QLatin1String("bad.log:2")) && s.error.contains(QLatin1String("needs 191 fields")),
             qPrintable(s.error));
    QCOMPARE(countRows(c, QStringLiteral("odometry")), 0);
    // A gzip file cut short: zlib reports the damage, with the line it reached.
    const QString gz = tmp_.filePath(QStringLiteral("cut.log.gz"));
    QProcess gzip;
    gzip.start(QStringLiteral("gzip"), {QStringLiteral("-c")});
    QVERIFY(gzip.waitForStarted());
    QByteArray big;
    for (int i = 0; i < 2000; ++i) big += carmenLog();
    gzip.write(big);
    gzip.closeWriteChannel();
    QVERIFY(gzip.waitForFinished());
    const QByteArray compressed = gzip.readAllStandardOutput();
    writeFile(gz, compressed.left(compressed.size() / 2));
    s = CarmenImporter(c).run(gz);
    QVERIFY2(!s.ok() && s.error.contains(QLatin1String("cut.log.gz:")), qPrintable(s.error));
    QCOMPARE(countRows(c, QStringLiteral("laser_scans")), 0);
  }

  // Issue 20: /etc/passwd, an empty file or random bytes named .gz were imported as an empty
  // session with exit 0. Each is refused, the file named, nothing stored.
  void carmenNotALogIsRefused_data() {
    QTest::addColumn<QString>("name");
    QTest::addColumn<QByteArray>("content");
    QTest::addColumn<QString>("message");
    QTest::newRow("passwd") << QStringLiteral("passwd") << QByteArray("root:x:0:0:root:/root:/bin/bash\nbin:x:1:1::/:/bin/sh\n")
                            << QStringLiteral("not a CARMEN log");
    QTest::newRow("empty") << QStringLiteral("empty.log") << QByteArray() << QStringLiteral("not a CARMEN log");
    QTest::newRow("only comments and params")
        << QStringLiteral("params.log") << QByteArray("# CARMEN Logfile\nPARAM a 1 nohost 0\nNEFF 3\n")
        << QStringLiteral("not a CARMEN log");
    QByteArray noise;
    for (int i = 0; i < 4096; ++i) noise += char((i * 7919 + 13) % 251);
    QTest::newRow("random bytes named .gz") << QStringLiteral("noise.log.gz") << noise << QStringLiteral("not a gzip file");
    QTest::newRow("random bytes") << QStringLiteral("noise.log") << noise << QStringLiteral("not a CARMEN log");
  }
  void carmenNotALogIsRefused() {
    QFETCH(QString, name);
    QFETCH(QByteArray, content);
    QFETCH(QString, message);
    QTemporaryDir tmp;
    const QString path = tmp.filePath(name), db = tmp.filePath(QStringLiteral("c.db"));
    writeFile(path, content);
    {
      StoreConnection c(StoreSettings::sqliteFile(db));
      QCOMPARE(Schema::openAndMigrate(c), QString());
      const ImportSummary s = CarmenImporter(c).run(path);
      QVERIFY(!s.ok());
      QVERIFY2(s.error.contains(path) && s.error.contains(message), qPrintable(s.error));
      QCOMPARE(countRows(c, QStringLiteral("sessions")), 0);
    }
    QCOMPARE(cli::runImportCommand({QStringLiteral("carmen"), path, QStringLiteral("--db"), db}), 1);
    StoreConnection c(StoreSettings::sqliteFile(db));
    QCOMPARE(c.open(), QString());
    QCOMPARE(countRows(c, QStringLiteral("sessions")), 0);
  }

  // Issue 20: "not a Cairn database … nothing was written", yet the foreign file had been
  // switched to WAL for good. And `db check` called a foreign file with a schema_version
  // table "integrity ok". Both foreign files stay byte for byte as they were.
  void foreignDatabaseIsRefusedAndLeftUntouched_data() {
    QTest::addColumn<QStringList>("tables");
    QTest::newRow("customers") << QStringList{QStringLiteral("CREATE TABLE customers (id INTEGER, name TEXT)")};
    QTest::newRow("its own schema_version") << QStringList{
        QStringLiteral("CREATE TABLE schema_version (version INTEGER, note TEXT)"),
        QStringLiteral("INSERT INTO schema_version VALUES (3, 'theirs')"),
        QStringLiteral("CREATE TABLE customers (id INTEGER, name TEXT)")};
  }
  void foreignDatabaseIsRefusedAndLeftUntouched() {
    QFETCH(QStringList, tables);
    QTemporaryDir tmp;
    const QString path = tmp.filePath(QStringLiteral("foreign.db"));
    {
      QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("foreign"));
      db.setDatabaseName(path);
      QVERIFY(db.open());
      QSqlQuery q(db);
      for (const QString &sql : tables) QVERIFY2(q.exec(sql), qPrintable(q.lastError().text()));
      QVERIFY(q.exec(QStringLiteral("INSERT INTO customers VALUES (1, 'Ada')")));
      q.finish();
      db.close();
    }
    QSqlDatabase::removeDatabase(QStringLiteral("foreign"));
    auto bytes = [&] {
      QFile f(path);
      return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
    };
    const QByteArray before = bytes();
    QVERIFY(!before.isEmpty());
    const QString dir = tmp.filePath(QStringLiteral("mrclam"));
    writeMrclam(dir);
    QCOMPARE(cli::runImportCommand({QStringLiteral("mrclam"), dir, QStringLiteral("--db"), path}), 1);
    {
      StoreConnection c(StoreSettings::sqliteFile(path));
      const QString error = Schema::openAndMigrate(c);
      QVERIFY2(error.contains(QLatin1String("not a Cairn database")), qPrintable(error));
      const StoreCheckReport check = StoreCheck::run(c);
      QVERIFY(!check.ok());
    }
    QCOMPARE(cli::runDbCommand({QStringLiteral("check"), path}), 1);
    QVERIFY(bytes() == before);
    QVERIFY(!QFile::exists(path + QLatin1String("-wal")));
  }

  void dbCheckNamesMissingSchemaTables() {
    QTemporaryDir tmp;
    StoreConnection c(StoreSettings::sqliteFile(tmp.filePath(QStringLiteral("edited.db"))));
    QCOMPARE(Schema::openAndMigrate(c), QString());
    QCOMPARE(c.exec(QStringLiteral("DROP TABLE team_robots")), QString());
    QCOMPARE(c.exec(QStringLiteral("DELETE FROM schema_version WHERE version = 5")), QString());  // an older version, edited
    const StoreCheckReport check = StoreCheck::run(c);
    QVERIFY(!check.ok());
    QVERIFY2(check.problems.contains(QStringLiteral("table team_robots is missing")), qPrintable(check.toText()));
  }

  void subcommandsImportExportAndCheck() {
    const QString dir = tmp_.filePath(QStringLiteral("mrclam-cli"));
    writeMrclam(dir);
    const QString db = tmp_.filePath(QStringLiteral("cli.db"));
    QCOMPARE(cli::runImportCommand({QStringLiteral("mrclam"), dir, QStringLiteral("--db"), db}), 0);
    QCOMPARE(cli::runImportCommand({QStringLiteral("mrclam"), dir}), 2);  // no --db
    QCOMPARE(
        cli::runImportCommand({QStringLiteral("mrclam"), tmp_.filePath(QStringLiteral("missing")), QStringLiteral("--db"), db}),
        1);
    QCOMPARE(cli::runDbCommand({QStringLiteral("check"), db}), 0);
    const QString csv = tmp_.filePath(QStringLiteral("odometry.csv"));
    QCOMPARE(cli::runExportCommand({db, QStringLiteral("--table"), QStringLiteral("odometry"), QStringLiteral("--csv"), csv}), 0);
    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QList<QByteArray> lines = f.readAll().trimmed().split('\n');
    QCOMPARE(lines.size(), 7);
    QCOMPARE(lines[0], QByteArray("id,session_id,robot_id,sensor_id,time_s,x,y,theta,v,w,device_time_s"));
    QVERIFY2(lines[1].endsWith(",1248444187.156,,,,0.086,-0.398,"), lines[1].constData());
    QCOMPARE(cli::runExportCommand({db, QStringLiteral("--table"), QStringLiteral("customers"), QStringLiteral("--csv"), csv}),
             1);

    // A file that is not a database, a foreign database, a newer schema: refused, untouched.
    const QString junk = tmp_.filePath(QStringLiteral("junk.db"));
    writeFile(junk, QByteArray(2048, 'j'));
    QCOMPARE(cli::runDbCommand({QStringLiteral("check"), junk}), 1);
    QCOMPARE(cli::runImportCommand({QStringLiteral("mrclam"), dir, QStringLiteral("--db"), junk}), 1);
    QCOMPARE(QFileInfo(junk).size(), 2048);
    QCOMPARE(cli::runDbCommand({QStringLiteral("check"), tmp_.filePath(QStringLiteral("absent.db"))}), 1);
    QVERIFY(!QFile::exists(tmp_.filePath(QStringLiteral("absent.db"))));
    {
      StoreConnection c(StoreSettings::sqliteFile(tmp_.filePath(QStringLiteral("newer.db"))));
      QCOMPARE(Schema::openAndMigrate(c), QString());
      QCOMPARE(c.exec(QStringLiteral("INSERT INTO schema_version VALUES (42, 'future', 0)")), QString());
    }
    QCOMPARE(cli::runDbCommand({QStringLiteral("check"), tmp_.filePath(QStringLiteral("newer.db"))}), 1);
    QCOMPARE(
        cli::runImportCommand({QStringLiteral("mrclam"), dir, QStringLiteral("--db"), tmp_.filePath(QStringLiteral("newer.db"))}),
        1);
  }

  void fuzzEntriesTakeTheSeedCorpora() {
    // fuzz_mrclam_import's and fuzz_carmen_import's properties (tests/fuzz) on their seeds: a broken one aborts.
    QVERIFY(cairn::test::replayFuzzCorpus("mrclam_import", cairnFuzzMrclamImport) >= 3);
    QVERIFY(cairn::test::replayFuzzCorpus("carmen_import", cairnFuzzCarmenImport) >= 3);
  }
};

QTEST_GUILESS_MAIN(TestStoreImport)
#include "test_store_import.moc"
