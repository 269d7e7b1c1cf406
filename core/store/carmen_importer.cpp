#include "store/carmen_importer.h"

#include <QFile>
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
    if (!ok || !std::isfinite((*out)[static_cast<std::size_t>(i)])) {  // "nan" and "inf" parse too
      *bad = from + i;
      return false;
    }
  }
  return true;
}

// One line of the log being read, and where its rows go.
struct LogLine {
  const QString &path;
  qint64 lineNo;
  DatasetImport &import;
  DatasetRobot &robot;
  qint64 laserSensor, odometrySensor;
  std::vector<double> &numbers;  ///< the parsed fields, reused from line to line
  // FLASER times must be in order. ODOM times need only be plausible: the "corrected" logs
  // (Intel, ACES, …) carry ODOM records stamped 0 or out of order among the scans.
  TimeOrder &laserTimes, &odometryTimes;
  /// "FILE:LINE", built only for a message.
  QString where() const { return QStringLiteral("%1:%2").arg(path).arg(lineNo); }
  QString notANumber(const QList<QByteArray> &parts, qsizetype bad) const {
    return QStringLiteral("%1: field %2 '%3' is not a finite number")
        .arg(where())
        .arg(bad + 1)
        .arg(QString::fromUtf8(parts[bad].left(40)));
  }
};

// FLASER n r1..rn x y θ odom_x odom_y odom_θ timestamp hostname logger_timestamp
QString importFlaser(const LogLine &line, const QList<QByteArray> &parts) {
  DatasetImport &import = line.import;
  DatasetRobot &robot = line.robot;
  std::vector<double> &numbers = line.numbers;
  const qint64 sessionId = import.sessionId();
  qsizetype bad = 0;
  bool ok = parts.size() >= 2;
  const int n = ok ? parts[1].toInt(&ok) : 0;
  if (!ok || n <= 0)
    return QStringLiteral("%1: FLASER needs a range count, found '%2'").arg(line.where(), QString::fromUtf8(parts.value(1)));
  if (parts.size() != n + 11)
    return QStringLiteral("%1: FLASER with %2 ranges needs %3 fields, found %4")
        .arg(line.where())
        .arg(n)
        .arg(n + 11)
        .arg(parts.size());
  if (!parseNumbers(parts, 2, n + 7, &numbers, &bad)) return line.notANumber(parts, bad);
  const double t = numbers[static_cast<std::size_t>(n + 6)];
  if (QString error = line.laserTimes.check(t); !error.isEmpty()) return QStringLiteral("%1: %2").arg(line.where(), error);
  LaserScanRow scan;
  scan.stamp = {sessionId, robot.id, line.laserSensor, t};
  scan.angleMin = -std::numbers::pi / 2;
  scan.angleStep = std::numbers::pi / n;
  scan.ranges.assign(numbers.begin(), numbers.begin() + n);
  if (QString error = import.logLaserScan(robot, t, scan.angleMin, scan.angleStep, scan.ranges); !error.isEmpty())
    return QStringLiteral("%1: %2").arg(line.where(), error);
  ReportBatch &batch = import.batch();
  batch.laserScans.push_back(std::move(scan));
  PoseRow pose;
  pose.stamp = {sessionId, robot.id, line.laserSensor, t};
  pose.x = numbers[static_cast<std::size_t>(n)];
  pose.y = numbers[static_cast<std::size_t>(n + 1)];
  pose.theta = numbers[static_cast<std::size_t>(n + 2)];
  pose.source = QStringLiteral("carmen_flaser");
  batch.estimatedPoses.push_back(std::move(pose));
  ImportSummary &summary = import.summary();
  ++summary.rows[QStringLiteral("laser_scans")];
  ++summary.rows[QStringLiteral("estimated_poses")];
  import.span(t);
  return {};
}

// ODOM x y θ tv rv accel timestamp hostname logger_timestamp
QString importOdom(const LogLine &line, const QList<QByteArray> &parts) {
  DatasetImport &import = line.import;
  std::vector<double> &numbers = line.numbers;
  qsizetype bad = 0;
  if (parts.size() != 10) return QStringLiteral("%1: ODOM needs 10 fields, found %2").arg(line.where()).arg(parts.size());
  if (!parseNumbers(parts, 1, 7, &numbers, &bad)) return line.notANumber(parts, bad);
  if (QString error = line.odometryTimes.check(numbers[6]); !error.isEmpty())
    return QStringLiteral("%1: %2").arg(line.where(), error);
  OdometryRow r;
  r.stamp = {import.sessionId(), line.robot.id, line.odometrySensor, numbers[6]};
  r.x = numbers[0];
  r.y = numbers[1];
  r.theta = numbers[2];
  r.v = numbers[3];
  r.w = numbers[4];
  if (QString error =
          import.logReport(line.robot, "DeadReckoningData",
                           {{"x", {r.x}}, {"y", {r.y}}, {"theta", {r.theta}}, {"v", {r.v}}, {"w", {r.w}}}, numbers[6]);
      !error.isEmpty())
    return QStringLiteral("%1: %2").arg(line.where(), error);
  import.batch().odometry.push_back(r);
  ++import.summary().rows[QStringLiteral("odometry")];
  import.span(numbers[6]);
  return {};
}

}  // namespace

ImportSummary CarmenImporter::run(const QString &path, const QString &sessionName) {
  return DatasetImport::run(connection_, QStringLiteral("carmen"),
                            [&](DatasetImport &import) { return importAll(path, sessionName, import); });
}

namespace {

// One robot, radio ID 1 in the raw packets, named after the file.
QString addCarmenRobot(const QString &base, DatasetImport &import, DatasetRobot &robot) {
  RobotRecord record;
  record.name = QStringLiteral("carmen %1").arg(base);
  record.networkId = 1;
  return import.addRobot(
      record, datasetLayout(QStringLiteral("carmen-robot")),
      {{QStringLiteral("laser"), QStringLiteral("front laser")}, {QStringLiteral("odometry"), QStringLiteral("odometry")}},
      &robot);
}

// Every line in turn: FLASER and ODOM become rows, PARAM goes into params, the rest is
// counted as skipped. lineNo ends as the number of lines read (for a damaged stream).
QString importLines(GzLineReader &reader, const QString &path, DatasetRobot &robot, DatasetImport &import, QJsonObject &params,
                    qint64 &lineNo) {
  std::vector<double> numbers;
  TimeOrder laserTimes, odometryTimes(false);
  LogLine current{
      path,    0,          import,       robot, robot.sensor(QStringLiteral("laser")), robot.sensor(QStringLiteral("odometry")),
      numbers, laserTimes, odometryTimes};
  QByteArray line;
  while (reader.next(&line)) {
    current.lineNo = ++lineNo;
    const QByteArray text = line.trimmed();
    if (text.isEmpty() || text.startsWith('#')) continue;
    const QList<QByteArray> parts = text.simplified().split(' ');
    const QByteArray &kind = parts.front();
    if (kind == "FLASER") {
      if (QString error = importFlaser(current, parts); !error.isEmpty()) return error;
    } else if (kind == "ODOM") {
      if (QString error = importOdom(current, parts); !error.isEmpty()) return error;
    } else if (kind == "PARAM") {
      if (parts.size() < 3) return QStringLiteral("%1: PARAM needs a name and a value").arg(current.where());
      params.insert(QString::fromUtf8(parts[1]), QString::fromUtf8(parts[2]));
    } else {
      ++import.summary().skipped[QString::fromUtf8(kind.left(32))];
    }
    if (QString error = import.flushIfFull(); !error.isEmpty()) return error;
  }
  return {};
}

}  // namespace

// The PARAM lines and the file's path, as the session's notes.
QString CarmenImporter::saveNotes(qint64 sessionId, const QJsonObject &params, const QFileInfo &info) {
  QSqlQuery q(connection_.database());
  q.prepare(QStringLiteral("UPDATE sessions SET notes = ? WHERE id = ?"));
  q.addBindValue(QString::fromUtf8(QJsonDocument(QJsonObject{{QStringLiteral("carmen_params"), params},
                                                             {QStringLiteral("imported_from"), info.absoluteFilePath()}})
                                       .toJson(QJsonDocument::Compact)));
  q.addBindValue(sessionId);
  if (!q.exec()) return q.lastError().text();
  return {};
}

QString CarmenImporter::importAll(const QString &path, const QString &sessionName, DatasetImport &import) {
  const QFileInfo info(path);
  if (!info.exists()) return QStringLiteral("%1: no such file").arg(path);
  // zlib reads a file without the gzip magic as plain text: a .gz that is not gzip is damaged.
  if (path.endsWith(QLatin1String(".gz"), Qt::CaseInsensitive)) {
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly)) return QStringLiteral("%1: cannot open").arg(path);
    if (!file.read(2).startsWith("\x1f\x8b")) return QStringLiteral("%1: named .gz but not a gzip file").arg(path);
  }
  GzLineReader reader(path);
  if (!reader.isOpen()) return QStringLiteral("%1: cannot open").arg(path);
  QString base = info.fileName();
  for (const char *suffix : {".gz", ".log"})
    if (base.endsWith(QLatin1String(suffix))) base.chop(static_cast<qsizetype>(qstrlen(suffix)));

  if (QString error = import.beginSession(sessionName.isEmpty() ? base : sessionName, QStringLiteral("carmen")); !error.isEmpty())
    return error;
  DatasetRobot robot;
  if (QString error = addCarmenRobot(base, import, robot); !error.isEmpty()) return error;

  QJsonObject params;
  qint64 lineNo = 0;
  if (QString error = importLines(reader, path, robot, import, params, lineNo); !error.isEmpty()) return error;
  if (const QString error = reader.error(); !error.isEmpty())
    return QStringLiteral("%1:%2: the file is damaged (%3)").arg(path).arg(lineNo + 1).arg(error);
  // Anything parses as "lines of unknown kinds": without one ODOM or FLASER it is no log to store.
  if (import.summary().rows.isEmpty()) {
    QStringList kinds;
    for (auto it = import.summary().skipped.cbegin(); it != import.summary().skipped.cend() && kinds.size() < 3; ++it)
      kinds << QStringLiteral("'%1'").arg(it.key());
    return QStringLiteral("%1: not a CARMEN log: no ODOM or FLASER line in %2 lines%3")
        .arg(path)
        .arg(lineNo)
        .arg(kinds.isEmpty() ? QString()
                             : QStringLiteral(" (its lines start with words such as %1)").arg(kinds.join(QStringLiteral(", "))));
  }
  return saveNotes(import.sessionId(), params, info);
}

}  // namespace cairn
