// Issue 15: `cairn run --db` records SLAM's estimates too, and `cairn export` gives them
// back. The built binary runs the thesis-office scenario for a few seconds with a set
// estimate rate; the estimated_poses export must hold both robots at that rate, and the
// final map_snapshots grid must be the grid `--grid-out` saved, its features the report's.
#include "maps/mapinfo_format.h"
#include "runtime/map_snapshot_format.h"

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <map>

using namespace cairn;

namespace {
const QString kCairn = QStringLiteral(CAIRN_BIN_DIR "/cairn");

// RFC 4180 records (quoted fields may hold commas and doubled quotes).
QList<QStringList> parseCsv(const QString &text) {
  QList<QStringList> records;
  QStringList record;
  QString field;
  bool quoted = false;
  for (qsizetype i = 0; i < text.size(); ++i) {
    const QChar c = text[i];
    if (quoted && c == QLatin1Char('"') && i + 1 < text.size() && text[i + 1] == QLatin1Char('"')) {
      field += c;
      ++i;
    } else if (c == QLatin1Char('"')) {
      quoted = !quoted;
    } else if (!quoted && c == QLatin1Char(',')) {
      record << field;
      field.clear();
    } else if (!quoted && c == QLatin1Char('\n')) {
      record << field;
      records << record;
      record.clear();
      field.clear();
    } else {
      field += c;
    }
  }
  return records;
}

// `cairn ARGS…`: its exit code, stdout into *out.
int runCairn(const QStringList &args, QByteArray *out, QString *err) {
  QProcess p;
  p.start(kCairn, args);
  if (!p.waitForFinished(90000)) return -1;
  *out = p.readAllStandardOutput();
  *err = QString::fromUtf8(p.readAllStandardError());
  return p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
}
}  // namespace

class TestCliRunEstimates : public QObject {
  Q_OBJECT
 private slots:
  void runRecordsEstimatesAndExportGivesThemBack() {
    if (!QFile::exists(QStringLiteral(CAIRN_BIN_DIR "/cairn-robot"))) QSKIP("cairn-robot is not built");
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("team.db")), report = dir.filePath(QStringLiteral("run.json")),
                  gridFile = dir.filePath(QStringLiteral("grid.xml"));
    QByteArray out;
    QString err;
    QCOMPARE(runCairn({QStringLiteral("run"), QStringLiteral("--scenario"), QStringLiteral("thesis-office"),
                       QStringLiteral("--duration"), QStringLiteral("8"), QStringLiteral("--db"), db, QStringLiteral("--report"),
                       report, QStringLiteral("--estimate-rate"), QStringLiteral("4"), QStringLiteral("--map-interval"),
                       QStringLiteral("0"), QStringLiteral("--grid-out"), gridFile},
                      &out, &err),
             0);
    QFile f(report);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QJsonObject json = QJsonDocument::fromJson(f.readAll()).object();
    const QJsonObject recorder = json.value(QStringLiteral("recorder")).toObject();
    QCOMPARE(recorder.value(QStringLiteral("estimate_rate_hz")).toDouble(), 4.0);
    QCOMPARE(recorder.value(QStringLiteral("map_snapshots")).toInteger(), 1);  // only the final one

    QVERIFY2(runCairn({QStringLiteral("export"), db, QStringLiteral("--table"), QStringLiteral("estimated_poses"),
                       QStringLiteral("--csv"), QStringLiteral("-")},
                      &out, &err) == 0,
             qPrintable(err));
    const QList<QStringList> poses = parseCsv(QString::fromUtf8(out));
    // SLAM's (ekf) and the pose-fusion filter's (pose_fusion) poses.
    QCOMPARE(qint64(poses.size() - 1), recorder.value(QStringLiteral("estimated_poses")).toInteger() +
                                           recorder.value(QStringLiteral("pose_fusion_estimates")).toInteger());
    std::map<QString, std::vector<double>> times;  // robot_id → time_s
    for (qsizetype i = 1; i < poses.size(); ++i) {
      QCOMPARE(poses[i].size(), 10);
      QCOMPARE(poses[i][8].split(QLatin1Char(' ')).size(), 9);  // the covariance
      QVERIFY(poses[i][9] == QStringLiteral("ekf") || poses[i][9] == QStringLiteral("pose_fusion"));
      if (poses[i][9] == QStringLiteral("ekf")) times[poses[i][2]].push_back(poses[i][4].toDouble());
    }
    QCOMPARE(times.size(), 2u);
    for (const auto &[robot, t] : times) {
      QVERIFY2(t.size() >= 12, qPrintable(robot));
      const double rate = double(t.size() - 1) / (t.back() - t.front());
      QVERIFY2(rate > 4.0 * 0.7 && rate < 4.0 * 1.3, qPrintable(QStringLiteral("robot row %1: %2 Hz").arg(robot).arg(rate)));
    }

    const QString mapsCsv = dir.filePath(QStringLiteral("maps.csv"));
    QVERIFY2(runCairn({QStringLiteral("export"), db, QStringLiteral("--table"), QStringLiteral("map_snapshots"),
                       QStringLiteral("--csv"), mapsCsv},
                      &out, &err) == 0,
             qPrintable(err));
    QFile m(mapsCsv);
    QVERIFY(m.open(QIODevice::ReadOnly));
    const QList<QStringList> snapshots = parseCsv(QString::fromUtf8(m.readAll()));
    QCOMPARE(snapshots.size(), 3);  // header, features, grid
    QCOMPARE(snapshots[1][4], QStringLiteral("features"));
    QString error;
    const auto features = runtime::map_snapshot::featuresOf(snapshots[1][6], &error);
    QVERIFY2(features, qPrintable(error));
    QCOMPARE(int(features->lines.size()),
             json.value(QStringLiteral("features")).toObject().value(QStringLiteral("lines")).toInt());
    QCOMPARE(snapshots[2][4], QStringLiteral("occupancy_grid"));
    const auto grid = runtime::map_snapshot::gridOf(snapshots[2][6], QByteArray::fromHex(snapshots[2][7].toLatin1()), &error);
    QVERIFY2(grid, qPrintable(error));
    const auto saved = maps::readMapInfoFile(gridFile.toStdString());
    QVERIFY2(saved, saved.error().c_str());
    QVERIFY(grid->count(maps::CellState::Occupied) > 0);
    QVERIFY(grid->sameAs(saved.value(), 0.01));  // MAPINFO keeps centimetres
  }
};

QTEST_GUILESS_MAIN(TestCliRunEstimates)
#include "test_cli_run_estimates.moc"
