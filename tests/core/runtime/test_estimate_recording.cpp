// SLAM's estimates recorded live (issue 15): the thesis-office scenario's two real robots
// run for a short while into a real SQLite file. estimated_poses must hold every robot's
// pose with its covariance at about the set rate; map_snapshots the map at the interval and
// at the end, the final one with the last snapshot's lines and the team grid's cells; and
// the CSV export must give back exactly what was recorded. Plus the row format on its own.
#include "runtime/map_snapshot_format.h"
#include "runtime/scenario.h"
#include "runtime/scenario_run.h"

#include "store/csv_exporter.h"
#include "store/float_blob.h"
#include "store/store_connection.h"

#include <QBuffer>
#include <QFileInfo>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <map>

using namespace cairn;
using namespace cairn::runtime;

namespace {
const QString kRobotProgram = QStringLiteral(CAIRN_BIN_DIR "/cairn-robot");
const QString kScenarios = QStringLiteral(CAIRN_SOURCE_DIR "/resources/scenarios");

struct RecordedPose {
  qint64 id = 0;
  double time = 0, x = 0, y = 0, theta = 0;
  std::vector<float> covariance;
};

struct RecordedMap {
  qint64 id = 0;
  double time = 0;
  QString kind;
  qint64 featureCount = 0;
  QString json;
  QByteArray cells;
};

// RFC 4180 records of a whole CSV text (quoted fields may hold commas, quotes, newlines).
QList<QStringList> parseCsv(const QString &text) {
  QList<QStringList> records;
  QStringList record;
  QString field;
  bool quoted = false;
  for (qsizetype i = 0; i < text.size(); ++i) {
    const QChar c = text[i];
    if (quoted) {
      if (c == QLatin1Char('"') && i + 1 < text.size() && text[i + 1] == QLatin1Char('"')) {
        field += c;
        ++i;
      } else if (c == QLatin1Char('"')) {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == QLatin1Char('"')) {
      quoted = true;
    } else if (c == QLatin1Char(',')) {
      record << field;
      field.clear();
    } else if (c == QLatin1Char('\n')) {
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

QList<QStringList> exported(StoreConnection &c, const QString &table) {
  QBuffer buffer;
  buffer.open(QIODevice::WriteOnly);
  qint64 rows = 0;
  const QString error = CsvExporter::exportTable(c, table, buffer, &rows);
  if (!error.isEmpty()) qWarning().noquote() << error;
  QList<QStringList> records = parseCsv(QString::fromUtf8(buffer.data()));
  if (records.size() != rows + 1) qWarning() << "exported" << rows << "rows, parsed" << records.size() - 1;
  return records;
}

ScenarioRunOptions shortRun(const QString &db, double duration) {
  QString error;
  auto scenario = loadScenario(kScenarios + QStringLiteral("/thesis-office.json"), &error);
  if (!scenario) qFatal("%s", qPrintable(error));
  ScenarioRunOptions options;
  options.scenario = *scenario;
  options.duration = duration;  // real time
  options.databaseUri = db;
  return options;
}

}  // namespace

class TestEstimateRecording : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    if (QFileInfo(kRobotProgram).isExecutable()) qputenv("CAIRN_ROBOT_BIN", kRobotProgram.toLocal8Bit());
  }
  void featuresAndGridRowsReadBackBitForBit();
  void brokenRowsAreRefused();
  void shortRunRecordsPosesAndMaps();
  void rateZeroRecordsNoPosesAndOnlyTheFinalMap();
};

void TestEstimateRecording::featuresAndGridRowsReadBackBitForBit() {
  slam::SlamSnapshot s;
  slam::SlamSnapshot::Line line;
  line.id = 7;
  line.params = {3.25, 0.1 + 0.2};
  line.covariance << 1e-4, 2e-6, 2e-6, 3e-5;
  line.segment.a = {1.0 / 3.0, -2.5};
  line.segment.b = {4.75, 9.0};
  line.observations = 12;
  s.lines = {line, line};
  s.lines[1].id = 8;
  slam::SlamSnapshot::Plane plane;
  plane.id = 9;
  plane.params = {2.0, M_PI / 7, -0.05};
  plane.covariance = Eigen::Matrix3d::Identity() * 1e-3;
  plane.covariance(0, 2) = plane.covariance(2, 0) = 1e-5;
  plane.boundary = {{0, 0, 0}, {1, 0, 0.5}, {1, 1, 2.0 / 3.0}};
  s.planes = {plane};
  slam::SlamSnapshot::Point point;
  point.id = 11;
  point.signature = 14;
  point.position = {-7.125, M_E};
  point.covariance << 0.01, -0.002, -0.002, 0.02;
  s.points = {point};

  const MapSnapshotRow row = map_snapshot::featuresRow(s);
  QCOMPARE(row.kind, QStringLiteral("features"));
  QCOMPARE(row.featureCount, 4);
  QVERIFY(row.cells.isEmpty());
  QString error;
  const auto back = map_snapshot::featuresOf(row.featuresJson, &error);
  QVERIFY2(back, qPrintable(error));
  QCOMPARE(back->lines.size(), 2u);
  QCOMPARE(back->lines[1].id, 8);
  QVERIFY(back->lines[0].params == line.params);
  QVERIFY(back->lines[0].covariance == line.covariance);
  QVERIFY(back->lines[0].segment.a == line.segment.a);
  QVERIFY(back->lines[0].segment.b == line.segment.b);
  QCOMPARE(back->lines[0].observations, 12);
  QCOMPARE(back->planes.size(), 1u);
  QVERIFY(back->planes[0].params == plane.params);
  QVERIFY(back->planes[0].covariance == plane.covariance);
  QCOMPARE(back->planes[0].boundary.size(), 3u);
  QVERIFY(back->planes[0].boundary[2] == plane.boundary[2]);
  QCOMPARE(back->points.size(), 1u);
  QCOMPARE(back->points[0].signature, 14);
  QVERIFY(back->points[0].position == point.position);
  QVERIFY(back->points[0].covariance == point.covariance);

  maps::OccupancyGrid grid(37, 21, 0.05, 0.05, {-1.5, 2.25});
  grid.setExtent(37 * 0.05 - 0.01, 21 * 0.05);
  for (int c = 0; c < 37; ++c) grid.set(c, 3, maps::CellState::Occupied);
  for (int r = 4; r < 21; ++r) grid.set(5, r, maps::CellState::Free);
  const MapSnapshotRow g = map_snapshot::gridRow(grid);
  QCOMPARE(g.kind, QStringLiteral("occupancy_grid"));
  QCOMPARE(g.featureCount, 37);
  QVERIFY(g.cells.size() < 37 * 21);  // compressed
  const auto decoded = map_snapshot::gridOf(g.featuresJson, g.cells, &error);
  QVERIFY2(decoded, qPrintable(error));
  QVERIFY(*decoded == grid);
}

void TestEstimateRecording::brokenRowsAreRefused() {
  QString error;
  QVERIFY(!map_snapshot::featuresOf(QStringLiteral("{\"type\": \"line\"}"), &error));
  QVERIFY2(error.contains(QLatin1String("not a JSON array")), qPrintable(error));
  QVERIFY(!map_snapshot::featuresOf(QStringLiteral("[{\"type\": \"line\", \"params\": [1]}]"), &error));
  QVERIFY2(error.contains(QLatin1String("feature 0")), qPrintable(error));
  maps::OccupancyGrid grid(4, 3, 0.1, 0.1);
  MapSnapshotRow g = map_snapshot::gridRow(grid);
  QVERIFY(!map_snapshot::gridOf(g.featuresJson, qCompress(QByteArray(11, 0)), &error));
  QVERIFY2(error.contains(QStringLiteral("11 cells, not 4 × 3")), qPrintable(error));
  QVERIFY(!map_snapshot::gridOf(g.featuresJson, qCompress(QByteArray(12, 7)), &error));
  QVERIFY2(error.contains(QLatin1String("holds 7")), qPrintable(error));
  g.featuresJson.replace(QLatin1String("qcompress-int8"), QLatin1String("png"));
  QVERIFY(!map_snapshot::gridOf(g.featuresJson, g.cells, &error));
  QVERIFY2(error.contains(QLatin1String("png")), qPrintable(error));
}

void TestEstimateRecording::shortRunRecordsPosesAndMaps() {
  if (!QFileInfo(kRobotProgram).isExecutable()) QSKIP("cairn-robot is not built (ninja cairn-robot)");
  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  const QString db = dir.filePath(QStringLiteral("team.sqlite"));
  ScenarioRunOptions options = shortRun(db, 12.0);
  options.estimateRateHz = 10.0;
  options.mapSnapshotInterval = 3.0;
  const ScenarioRunResult r = runScenario(options);
  QVERIFY2(r.ok, qPrintable(r.error));
  QCOMPARE(r.rowsRefused, 0u);
  QCOMPARE(r.rowsLost, 0u);

  StoreConnection c(StoreSettings::sqliteFile(db));
  QCOMPARE(c.open(), QString());
  QSqlQuery q(c.database());
  // Poses by network ID: the recorder names each robot's row by it.
  std::map<int, std::vector<RecordedPose>> poses;
  QVERIFY(
      q.exec(QStringLiteral("SELECT r.network_id, e.time_s, e.x, e.y, e.theta, e.covariance, e.source, e.session_id, e.id "
                            "FROM estimated_poses e JOIN robots r ON r.id = e.robot_id WHERE e.source = 'ekf' ORDER BY e.id")));
  qint64 rows = 0;
  while (q.next()) {
    ++rows;
    RecordedPose p{q.value(8).toLongLong(), q.value(1).toDouble(), q.value(2).toDouble(),
                   q.value(3).toDouble(),   q.value(4).toDouble(), {}};
    QVERIFY(decodeFloatBlob(q.value(5).toByteArray(), &p.covariance));
    QCOMPARE(q.value(6).toString(), QStringLiteral("ekf"));
    QCOMPARE(q.value(7).toLongLong(), r.sessionId);
    poses[q.value(0).toInt()].push_back(std::move(p));
  }
  QCOMPARE(rows, qint64(r.estimatedPoses));
  {
    // The pose-fusion filter's estimates beside SLAM's, at the same rate: its pose with a
    // covariance, and a pose_fusion row of sensor errors with their σ at the same instant.
    QVERIFY(
        q.exec(QStringLiteral("SELECT COUNT(*), SUM(p.gyro_bias_sigma > 0 AND p.left_scale_sigma > 0), "
                              "SUM(ABS(p.left_scale) < 0.05) FROM estimated_poses e JOIN pose_fusion p ON "
                              "p.robot_id = e.robot_id AND p.time_s = e.time_s AND p.session_id = e.session_id "
                              "WHERE e.source = 'pose_fusion'")));
    QVERIFY(q.next());
    const qint64 fused = q.value(0).toLongLong();
    qInfo("%lld pose-fusion estimates", fused);
    QVERIFY(fused > 0);
    QCOMPARE(fused, qint64(r.poseFusionEstimates));
    QCOMPARE(q.value(1).toLongLong(), fused);
    QCOMPARE(q.value(2).toLongLong(), fused);
  }
  QCOMPARE(int(poses.size()), int(options.scenario.robots.size()));
  for (const auto &[robot, track] : poses) {
    const QString who = QStringLiteral("robot %1: %2 poses").arg(robot).arg(track.size());
    QVERIFY2(track.size() >= 30, qPrintable(who));
    const double span = track.back().time - track.front().time;
    const double rate = double(track.size() - 1) / span;
    qInfo().noquote() << who << QStringLiteral("at %1 Hz over %2 s").arg(rate, 0, 'f', 2).arg(span, 0, 'f', 1);
    QVERIFY2(rate > 7.0 && rate < 13.0, qPrintable(who + QStringLiteral(" at %1 Hz over %2 s").arg(rate).arg(span)));
    // Epoch time within the run, one robot's times increasing.
    QVERIFY(track.front().time > 1.6e9);
    for (std::size_t i = 0; i < track.size(); ++i) {
      const RecordedPose &p = track[i];
      QVERIFY2(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta), qPrintable(who));
      QCOMPARE(p.covariance.size(), 9u);
      for (float v : p.covariance) QVERIFY(std::isfinite(v));
      QVERIFY2(p.covariance[0] > 0 && p.covariance[4] > 0 && p.covariance[8] > 0, qPrintable(who));
      QCOMPARE(p.covariance[1], p.covariance[3]);
      if (i)
        QVERIFY2(p.time > track[i - 1].time, qPrintable(who + QStringLiteral(": pose %1 (row %4) at %2 s after %3 s (row %5)")
                                                                  .arg(i)
                                                                  .arg(p.time, 0, 'f', 6)
                                                                  .arg(track[i - 1].time, 0, 'f', 6)));
    }
  }

  std::vector<RecordedMap> recordedMaps;
  QVERIFY(
      q.exec(QStringLiteral("SELECT id, time_s, map_kind, feature_count, features_json, cells, robot_id, session_id "
                            "FROM map_snapshots ORDER BY id")));
  while (q.next()) {
    recordedMaps.push_back({q.value(0).toLongLong(), q.value(1).toDouble(), q.value(2).toString(), q.value(3).toLongLong(),
                            q.value(4).toString(), q.value(5).toByteArray()});
    QVERIFY(q.value(6).isNull());  // the team's map
    QCOMPARE(q.value(7).toLongLong(), r.sessionId);
  }
  // Every 3 s of a 12 s run (the first after the robots joined) and the final one: features and grid each.
  QCOMPARE(qint64(recordedMaps.size()), 2 * qint64(r.mapSnapshots));
  QVERIFY2(r.mapSnapshots >= 3, qPrintable(QString::number(r.mapSnapshots)));
  const RecordedMap *lastFeatures = nullptr, *lastGrid = nullptr;
  for (const RecordedMap &m : recordedMaps) (m.kind == QLatin1String("features") ? lastFeatures : lastGrid) = &m;
  QVERIFY(lastFeatures && lastGrid);
  QCOMPARE(lastGrid->kind, QStringLiteral("occupancy_grid"));
  QCOMPARE(lastFeatures->time, lastGrid->time);
  QString error;
  const auto features = map_snapshot::featuresOf(lastFeatures->json, &error);
  QVERIFY2(features, qPrintable(error));
  QCOMPARE(int(features->lines.size()), r.report.features.lines);
  QCOMPARE(int(features->points.size()), r.report.features.points);
  QVERIFY(r.report.features.lines >= 3);
  QCOMPARE(lastFeatures->featureCount, qint64(features->lines.size() + features->planes.size() + features->points.size()));
  for (const auto &l : features->lines) QVERIFY(l.params.allFinite() && l.covariance.allFinite() && l.segment.length() > 0);
  const auto grid = map_snapshot::gridOf(lastGrid->json, lastGrid->cells, &error);
  QVERIFY2(grid, qPrintable(error));
  QVERIFY(grid->count(maps::CellState::Occupied) > 100);
  QVERIFY2(*grid == r.grid, "the final grid is not the team grid's occupancy at the end");
  QCOMPARE(lastGrid->featureCount, qint64(r.grid.count(maps::CellState::Occupied)));

  // `cairn export --table`: every value as recorded.
  const QList<QStringList> posesCsv = exported(c, QStringLiteral("estimated_poses"));
  QCOMPARE(posesCsv.value(0).join(QLatin1Char(',')),
           QStringLiteral("id,session_id,robot_id,sensor_id,time_s,x,y,theta,covariance,source"));
  QCOMPARE(qint64(posesCsv.size()), rows + r.poseFusionEstimates + 1);  // SLAM's and the pose-fusion filter's
  QVERIFY(q.exec(QStringLiteral("SELECT id, time_s, x, y, theta, covariance FROM estimated_poses ORDER BY id")));
  for (qsizetype i = 1; q.next(); ++i) {
    const QStringList &f = posesCsv[i];
    QCOMPARE(f.size(), 10);
    QCOMPARE(f[0].toLongLong(), q.value(0).toLongLong());
    QCOMPARE(f[4].toDouble(), q.value(1).toDouble());
    QCOMPARE(f[5].toDouble(), q.value(2).toDouble());
    QCOMPARE(f[6].toDouble(), q.value(3).toDouble());
    QCOMPARE(f[7].toDouble(), q.value(4).toDouble());
    std::vector<float> cov;
    QVERIFY(decodeFloatBlob(q.value(5).toByteArray(), &cov));
    const QStringList values = f[8].split(QLatin1Char(' '));
    QCOMPARE(values.size(), 9);
    for (int k = 0; k < 9; ++k) QCOMPARE(values[k].toFloat(), cov[std::size_t(k)]);
  }
  const QList<QStringList> mapsCsv = exported(c, QStringLiteral("map_snapshots"));
  QCOMPARE(mapsCsv.value(0).join(QLatin1Char(',')),
           QStringLiteral("id,session_id,robot_id,time_s,map_kind,feature_count,features_json,cells"));
  QCOMPARE(mapsCsv.size(), qsizetype(recordedMaps.size() + 1));
  for (std::size_t i = 0; i < recordedMaps.size(); ++i) {
    const QStringList &f = mapsCsv[qsizetype(i + 1)];
    QCOMPARE(f.size(), 8);
    QCOMPARE(f[0].toLongLong(), recordedMaps[i].id);
    QCOMPARE(f[3].toDouble(), recordedMaps[i].time);
    QCOMPARE(f[4], recordedMaps[i].kind);
    QCOMPARE(f[6], recordedMaps[i].json);
    QCOMPARE(QByteArray::fromHex(f[7].toLatin1()), recordedMaps[i].cells);
  }
  const QStringList &finalGrid = mapsCsv[qsizetype(lastGrid - recordedMaps.data() + 1)];
  const auto exportedGrid = map_snapshot::gridOf(finalGrid[6], QByteArray::fromHex(finalGrid[7].toLatin1()), &error);
  QVERIFY2(exportedGrid, qPrintable(error));
  QVERIFY(*exportedGrid == r.grid);
}

void TestEstimateRecording::rateZeroRecordsNoPosesAndOnlyTheFinalMap() {
  if (!QFileInfo(kRobotProgram).isExecutable()) QSKIP("cairn-robot is not built (ninja cairn-robot)");
  QTemporaryDir dir;
  QVERIFY(dir.isValid());
  const QString db = dir.filePath(QStringLiteral("team.sqlite"));
  ScenarioRunOptions options = shortRun(db, 5.0);
  options.estimateRateHz = 0.0;
  options.mapSnapshotInterval = 0.0;
  const ScenarioRunResult r = runScenario(options);
  QVERIFY2(r.ok, qPrintable(r.error));
  StoreConnection c(StoreSettings::sqliteFile(db));
  QCOMPARE(c.open(), QString());
  QSqlQuery q(c.database());
  QVERIFY(q.exec(QStringLiteral("SELECT COUNT(*) FROM estimated_poses")) && q.next());
  QCOMPARE(q.value(0).toLongLong(), 0);
  QVERIFY(q.exec(QStringLiteral("SELECT map_kind FROM map_snapshots ORDER BY id")));
  QStringList kinds;
  while (q.next()) kinds << q.value(0).toString();
  QCOMPARE(kinds, QStringList({QStringLiteral("features"), QStringLiteral("occupancy_grid")}));
  QCOMPARE(r.mapSnapshots, 1);
}

QTEST_GUILESS_MAIN(TestEstimateRecording)
#include "test_estimate_recording.moc"
