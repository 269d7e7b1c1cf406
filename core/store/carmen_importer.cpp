#include "carmen_importer.h"

#include "batch_inserter.h"
#include "catalog.h"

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

constexpr std::size_t kRowsPerInsert = 20000;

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
  ImportSummary summary;
  QSqlDatabase db = connection_.database();
  if (!db.transaction()) {
    summary.error = QStringLiteral("cannot begin the import transaction: %1").arg(db.lastError().text());
    return summary;
  }
  summary.error = importAll(path, sessionName, &summary);
  if (summary.error.isEmpty() && !db.commit()) summary.error = QStringLiteral("commit failed: %1").arg(db.lastError().text());
  if (!summary.error.isEmpty()) {
    db.rollback();
    summary.rows.clear();
    summary.sessionId = 0;
  }
  return summary;
}

QString CarmenImporter::importAll(const QString &path, const QString &sessionName, ImportSummary *summary) {
  const QFileInfo info(path);
  if (!info.exists()) return QStringLiteral("%1: no such file").arg(path);
  GzLineReader reader(path);
  if (!reader.isOpen()) return QStringLiteral("%1: cannot open").arg(path);
  QString base = info.fileName();
  for (const char *suffix : {".gz", ".log"})
    if (base.endsWith(QLatin1String(suffix))) base.chop(static_cast<qsizetype>(qstrlen(suffix)));

  Catalog catalog(connection_);
  const IdResult session =
      catalog.createSession(sessionName.isEmpty() ? base : sessionName, QStringLiteral("carmen"), 0, {});
  if (!session.ok()) return session.error;
  summary->sessionId = session.id;
  RobotRecord record;
  record.name = QStringLiteral("carmen %1").arg(base);
  const IdResult robot = catalog.ensureRobot(record);
  if (!robot.ok()) return robot.error;
  const IdResult laser = catalog.ensureSensor(robot.id, QStringLiteral("laser"), QStringLiteral("front laser"));
  if (!laser.ok()) return laser.error;
  const IdResult odometry = catalog.ensureSensor(robot.id, QStringLiteral("odometry"), QStringLiteral("odometry"));
  if (!odometry.ok()) return odometry.error;

  BatchInserter inserter(connection_);
  ReportBatch batch;
  QJsonObject params;
  double first = std::numeric_limits<double>::infinity(), last = -first;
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
      scan.stamp = {session.id, robot.id, laser.id, t};
      scan.angleMin = -std::numbers::pi / 2;
      scan.angleStep = std::numbers::pi / n;
      scan.ranges.assign(numbers.begin(), numbers.begin() + n);
      batch.laserScans.push_back(std::move(scan));
      PoseRow pose;
      pose.stamp = {session.id, robot.id, laser.id, t};
      pose.x = numbers[static_cast<std::size_t>(n)];
      pose.y = numbers[static_cast<std::size_t>(n + 1)];
      pose.theta = numbers[static_cast<std::size_t>(n + 2)];
      pose.source = QStringLiteral("carmen_flaser");
      batch.estimatedPoses.push_back(std::move(pose));
      ++summary->rows[QStringLiteral("laser_scans")];
      ++summary->rows[QStringLiteral("estimated_poses")];
      first = std::min(first, t);
      last = std::max(last, t);
    } else if (kind == "ODOM") {
      // ODOM x y θ tv rv accel timestamp hostname logger_timestamp
      if (parts.size() != 10) return QStringLiteral("%1: ODOM needs 10 fields, found %2").arg(where()).arg(parts.size());
      if (!parseNumbers(parts, 1, 7, &numbers, &bad))
        return QStringLiteral("%1: field %2 '%3' is not a number").arg(where()).arg(bad + 1).arg(QString::fromUtf8(parts[bad].left(40)));
      OdometryRow r;
      r.stamp = {session.id, robot.id, odometry.id, numbers[6]};
      r.x = numbers[0];
      r.y = numbers[1];
      r.theta = numbers[2];
      r.v = numbers[3];
      r.w = numbers[4];
      batch.odometry.push_back(r);
      ++summary->rows[QStringLiteral("odometry")];
      first = std::min(first, numbers[6]);
      last = std::max(last, numbers[6]);
    } else if (kind == "PARAM") {
      if (parts.size() < 3) return QStringLiteral("%1: PARAM needs a name and a value").arg(where());
      params.insert(QString::fromUtf8(parts[1]), QString::fromUtf8(parts[2]));
    } else {
      ++summary->skipped[QString::fromUtf8(kind.left(32))];
    }
    if (batch.rowCount() >= kRowsPerInsert) {
      if (QString error = inserter.insert(batch); !error.isEmpty()) return error;
      batch.clear();
    }
  }
  if (const QString error = reader.error(); !error.isEmpty())
    return QStringLiteral("%1:%2: the file is damaged (%3)").arg(path).arg(lineNo + 1).arg(error);
  if (QString error = inserter.insert(batch); !error.isEmpty()) return error;
  inserter.reset();
  {
    QSqlQuery q(connection_.database());
    q.prepare(QStringLiteral("UPDATE sessions SET notes = ? WHERE id = ?"));
    q.addBindValue(QString::fromUtf8(QJsonDocument(QJsonObject{{QStringLiteral("carmen_params"), params},
                                                               {QStringLiteral("imported_from"), info.absoluteFilePath()}})
                                         .toJson(QJsonDocument::Compact)));
    q.addBindValue(session.id);
    if (!q.exec()) return q.lastError().text();
  }
  if (std::isfinite(first)) return catalog.setSessionSpan(session.id, first, last);
  return {};
}

}  // namespace cairn
