#include "store/carmen_importer.h"


#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSqlError>
#include <QSqlQuery>

#include <zlib.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace cairn {

namespace {

// gzgets over a gzip or plain file; reports a damaged stream with zlib's reason.
class GzLineReader {
 public:
  explicit GzLineReader(const QString &path) : file_(gzopen(QFile::encodeName(path).constData(), "rb")) {
    if (file_) gzbuffer(file_, 1 << 16);
  }
  ~GzLineReader() {
    if (file_) gzclose(file_);
  }
  bool isOpen() const { return file_ != nullptr; }
  /// False at the end or on an error (see error()).
  bool next(QByteArray *line) {
    line->clear();
    char buffer[8192];
    while (gzgets(file_, buffer, sizeof buffer)) {
      line->append(buffer);
      if (line->endsWith('\n')) return true;
    }
    return !line->isEmpty() && error().isEmpty();
  }
  QString error() const {
    int code = Z_OK;
    const char *message = gzerror(file_, &code);
    return code == Z_OK || code == Z_STREAM_END ? QString() : QString::fromUtf8(message);
  }

 private:
  gzFile file_;
};

bool parseNumbers(const QList<QByteArray> &parts, qsizetype from, qsizetype count, std::vector<double> *out, qsizetype *bad) {
  out->resize(static_cast<std::size_t>(count));
  for (qsizetype i = 0; i < count; ++i) {
    bool ok = false;
    (*out)[static_cast<std::size_t>(i)] = parts[from + i].toDouble(&ok);
    if (!ok) {
      *bad = from + i;
      return false;
    }
  }
  return true;
}

}  // namespace

ImportSummary CarmenImporter::run(const QString &path, const QString &sessionName) {
  return DatasetImport::run(connection_, QStringLiteral("carmen"),
                            [&](DatasetImport &import) { return importAll(path, sessionName, import); });
}

QString CarmenImporter::importAll(const QString &path, const QString &sessionName, DatasetImport &import) {
  const QFileInfo info(path);
  if (!info.exists()) return QStringLiteral("%1: no such file").arg(path);
  GzLineReader reader(path);
  if (!reader.isOpen()) return QStringLiteral("%1: cannot open").arg(path);
  QString base = info.fileName();
  for (const char *suffix : {".gz", ".log"})
    if (base.endsWith(QLatin1String(suffix))) base.chop(static_cast<qsizetype>(qstrlen(suffix)));

  if (QString error = import.beginSession(sessionName.isEmpty() ? base : sessionName, QStringLiteral("carmen")); !error.isEmpty())
    return error;
  const qint64 sessionId = import.sessionId();
  // One robot, radio ID 1 in the raw packets.
  RobotRecord record;
  record.name = QStringLiteral("carmen %1").arg(base);
  record.networkId = 1;
  DatasetRobot robot;
  if (QString error = import.addRobot(record, datasetLayout(QStringLiteral("carmen-robot")),
                                      {{QStringLiteral("laser"), QStringLiteral("front laser")},
                                       {QStringLiteral("odometry"), QStringLiteral("odometry")}},
                                      &robot);
      !error.isEmpty())
    return error;
  const qint64 laserSensor = robot.sensor(QStringLiteral("laser")), odometrySensor = robot.sensor(QStringLiteral("odometry"));
  ImportSummary *summary = &import.summary();
  ReportBatch &batch = import.batch();

  QJsonObject params;
  QByteArray line;
  qint64 lineNo = 0;
  std::vector<double> numbers;
  auto where = [&] { return QStringLiteral("%1:%2").arg(path).arg(lineNo); };
  while (reader.next(&line)) {
    ++lineNo;
    const QByteArray text = line.trimmed();
    if (text.isEmpty() || text.startsWith('#')) continue;
    const QList<QByteArray> parts = text.simplified().split(' ');
    const QByteArray &kind = parts.front();
    qsizetype bad = 0;
    if (kind == "FLASER") {
      // FLASER n r1..rn x y θ odom_x odom_y odom_θ timestamp hostname logger_timestamp
      bool ok = parts.size() >= 2;
      const int n = ok ? parts[1].toInt(&ok) : 0;
      if (!ok || n <= 0) return QStringLiteral("%1: FLASER needs a range count, found '%2'").arg(where(), QString::fromUtf8(parts.value(1)));
      if (parts.size() != n + 11)
        return QStringLiteral("%1: FLASER with %2 ranges needs %3 fields, found %4").arg(where()).arg(n).arg(n + 11).arg(parts.size());
      if (!parseNumbers(parts, 2, n + 7, &numbers, &bad))
        return QStringLiteral("%1: field %2 '%3' is not a number").arg(where()).arg(bad + 1).arg(QString::fromUtf8(parts[bad].left(40)));
      const double t = numbers[static_cast<std::size_t>(n + 6)];
      LaserScanRow scan;
      scan.stamp = {sessionId, robot.id, laserSensor, t};
      scan.angleMin = -std::numbers::pi / 2;
      scan.angleStep = std::numbers::pi / n;
      scan.ranges.assign(numbers.begin(), numbers.begin() + n);
      if (QString error = import.logLaserScan(robot, t, scan.angleMin, scan.angleStep, scan.ranges); !error.isEmpty())
        return QStringLiteral("%1: %2").arg(where(), error);
      batch.laserScans.push_back(std::move(scan));
      PoseRow pose;
      pose.stamp = {sessionId, robot.id, laserSensor, t};
      pose.x = numbers[static_cast<std::size_t>(n)];
      pose.y = numbers[static_cast<std::size_t>(n + 1)];
      pose.theta = numbers[static_cast<std::size_t>(n + 2)];
      pose.source = QStringLiteral("carmen_flaser");
      batch.estimatedPoses.push_back(std::move(pose));
      ++summary->rows[QStringLiteral("laser_scans")];
      ++summary->rows[QStringLiteral("estimated_poses")];
      import.span(t);
    } else if (kind == "ODOM") {
      // ODOM x y θ tv rv accel timestamp hostname logger_timestamp
      if (parts.size() != 10) return QStringLiteral("%1: ODOM needs 10 fields, found %2").arg(where()).arg(parts.size());
      if (!parseNumbers(parts, 1, 7, &numbers, &bad))
        return QStringLiteral("%1: field %2 '%3' is not a number").arg(where()).arg(bad + 1).arg(QString::fromUtf8(parts[bad].left(40)));
      OdometryRow r;
      r.stamp = {sessionId, robot.id, odometrySensor, numbers[6]};
      r.x = numbers[0];
      r.y = numbers[1];
      r.theta = numbers[2];
      r.v = numbers[3];
      r.w = numbers[4];
      if (QString error = import.logReport(robot, "DeadReckoningData", {{"x", {r.x}}, {"y", {r.y}}, {"theta", {r.theta}}, {"v", {r.v}}, {"w", {r.w}}},
                                           numbers[6]);
          !error.isEmpty())
        return QStringLiteral("%1: %2").arg(where(), error);
      batch.odometry.push_back(r);
      ++summary->rows[QStringLiteral("odometry")];
      import.span(numbers[6]);
    } else if (kind == "PARAM") {
      if (parts.size() < 3) return QStringLiteral("%1: PARAM needs a name and a value").arg(where());
      params.insert(QString::fromUtf8(parts[1]), QString::fromUtf8(parts[2]));
    } else {
      ++summary->skipped[QString::fromUtf8(kind.left(32))];
    }
    if (QString error = import.flushIfFull(); !error.isEmpty()) return error;
  }
  if (const QString error = reader.error(); !error.isEmpty())
    return QStringLiteral("%1:%2: the file is damaged (%3)").arg(path).arg(lineNo + 1).arg(error);
  {
    QSqlQuery q(connection_.database());
    q.prepare(QStringLiteral("UPDATE sessions SET notes = ? WHERE id = ?"));
    q.addBindValue(QString::fromUtf8(QJsonDocument(QJsonObject{{QStringLiteral("carmen_params"), params},
                                                               {QStringLiteral("imported_from"), info.absoluteFilePath()}})
                                         .toJson(QJsonDocument::Compact)));
    q.addBindValue(sessionId);
    if (!q.exec()) return q.lastError().text();
  }
  return {};
}

}  // namespace cairn
