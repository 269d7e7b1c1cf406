#include "store/report_queries.h"

#include "store/float_blob.h"
#include "store/schema.h"

#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

#include <cmath>

namespace cairn {

namespace {

// WHERE clause and its values for a filter; the time bounds are left out when open.
QString whereClause(const ReportFilter &f, QVariantList *values) {
  QStringList terms;
  if (f.sessionId) {
    terms << QStringLiteral("session_id = ?");
    *values << *f.sessionId;
  }
  if (f.robotId) {
    terms << QStringLiteral("robot_id = ?");
    *values << *f.robotId;
  }
  if (std::isfinite(f.fromS)) {
    terms << QStringLiteral("time_s >= ?");
    *values << f.fromS;
  }
  if (std::isfinite(f.toS)) {
    terms << QStringLiteral("time_s <= ?");
    *values << f.toS;
  }
  return terms.isEmpty() ? QString() : QStringLiteral(" WHERE ") + terms.join(QStringLiteral(" AND "));
}

double realOrNaN(const QVariant &v) { return v.isNull() ? kNotMeasured : v.toDouble(); }

ReportStamp stampOf(const QSqlQuery &q) {
  return {q.value(0).toLongLong(), q.value(1).toLongLong(), q.value(2).isNull() ? 0 : q.value(2).toLongLong(),
          q.value(3).toDouble()};
}

// Runs "SELECT session_id, robot_id, sensor_id, time_s, <columns> FROM table WHERE … ORDER BY time_s, id"
// and hands each row to `read`.
template <typename Read>
QString select(StoreConnection &c, const QString &table, const QString &columns, const ReportFilter &f, Read read) {
  if (!Schema::reportTables().contains(table)) return QStringLiteral("'%1' is not a report table").arg(table);
  QVariantList values;
  QString sql = QStringLiteral("SELECT session_id, robot_id, sensor_id, time_s, %1 FROM %2").arg(columns, table) +
                whereClause(f, &values) +
                (f.newestFirst ? QStringLiteral(" ORDER BY time_s DESC, id DESC") : QStringLiteral(" ORDER BY time_s, id"));
  if (f.limit > 0) sql += QStringLiteral(" LIMIT %1").arg(f.limit);
  QSqlQuery q(c.database());
  q.setForwardOnly(true);
  if (!q.prepare(sql)) return QStringLiteral("%1: %2").arg(table, q.lastError().text());
  for (const QVariant &v : values) q.addBindValue(v);
  if (!q.exec()) return QStringLiteral("%1: %2").arg(table, q.lastError().text());
  while (q.next())
    if (QString error = read(q); !error.isEmpty()) return QStringLiteral("%1: %2").arg(table, error);
  return {};
}

}  // namespace

QString ReportQueries::laserScans(const ReportFilter &f, std::vector<LaserScanRow> *rows) {
  rows->clear();
  return select(connection_, QStringLiteral("laser_scans"),
                QStringLiteral("angle_min, angle_step, range_count, ranges, max_range, complete"), f,
                [&](const QSqlQuery &q) -> QString {
                  LaserScanRow r;
                  r.stamp = stampOf(q);
                  r.angleMin = q.value(4).toDouble();
                  r.angleStep = q.value(5).toDouble();
                  if (!decodeFloatBlob(q.value(7).toByteArray(), &r.ranges) ||
                      static_cast<qint64>(r.ranges.size()) != q.value(6).toLongLong())
                    return QStringLiteral("a scan at %1 s has a damaged ranges blob").arg(r.stamp.timeS, 0, 'f', 3);
                  r.maxRange = realOrNaN(q.value(8));
                  r.complete = q.value(9).toInt() != 0;
                  rows->push_back(std::move(r));
                  return {};
                });
}

QString ReportQueries::odometry(const ReportFilter &f, std::vector<OdometryRow> *rows) {
  rows->clear();
  return select(connection_, QStringLiteral("odometry"), QStringLiteral("x, y, theta, v, w, device_time_s"), f,
                [&](const QSqlQuery &q) -> QString {
                  OdometryRow r;
                  r.stamp = stampOf(q);
                  r.x = realOrNaN(q.value(4));
                  r.y = realOrNaN(q.value(5));
                  r.theta = realOrNaN(q.value(6));
                  r.v = realOrNaN(q.value(7));
                  r.w = realOrNaN(q.value(8));
                  r.deviceTimeS = realOrNaN(q.value(9));
                  rows->push_back(r);
                  return {};
                });
}

QString ReportQueries::rangeBearing(const ReportFilter &f, std::vector<RangeBearingRow> *rows) {
  rows->clear();
  return select(connection_, QStringLiteral("range_bearing"), QStringLiteral("barcode, subject, range_m, bearing_rad"), f,
                [&](const QSqlQuery &q) -> QString {
                  RangeBearingRow r;
                  r.stamp = stampOf(q);
                  r.barcode = q.value(4).toLongLong();
                  r.subject = q.value(5).isNull() ? 0 : q.value(5).toLongLong();
                  r.rangeM = q.value(6).toDouble();
                  r.bearingRad = q.value(7).toDouble();
                  rows->push_back(r);
                  return {};
                });
}

QString ReportQueries::poses(const QString &table, const ReportFilter &f, std::vector<PoseRow> *rows) {
  rows->clear();
  const bool estimated = table == QLatin1String("estimated_poses");
  if (!estimated && table != QLatin1String("reference_poses"))
    return QStringLiteral("'%1' is not a pose table (estimated_poses, reference_poses)").arg(table);
  return select(connection_, table,
                estimated ? QStringLiteral("x, y, theta, source, covariance") : QStringLiteral("x, y, theta, source"), f,
                [&](const QSqlQuery &q) -> QString {
                  PoseRow r;
                  r.stamp = stampOf(q);
                  r.x = q.value(4).toDouble();
                  r.y = q.value(5).toDouble();
                  r.theta = q.value(6).toDouble();
                  r.source = q.value(7).toString();
                  if (estimated && !q.value(8).isNull()) decodeFloatBlob(q.value(8).toByteArray(), &r.covariance);
                  rows->push_back(std::move(r));
                  return {};
                });
}

QString ReportQueries::latestPoses(const QString &table, std::optional<qint64> sessionId, std::vector<PoseRow> *rows) {
  rows->clear();
  std::vector<qint64> robots;
  {
    QSqlQuery q(connection_.database());
    if (!q.exec(QStringLiteral("SELECT id FROM robots ORDER BY id"))) return q.lastError().text();
    while (q.next()) robots.push_back(q.value(0).toLongLong());
  }
  // One indexed lookup per robot (robot_id, time_s): cheap however long the table grows.
  for (qint64 robot : robots) {
    ReportFilter f;
    f.robotId = robot;
    f.sessionId = sessionId;
    f.limit = 1;
    f.newestFirst = true;
    std::vector<PoseRow> newest;
    if (QString error = poses(table, f, &newest); !error.isEmpty()) return error;
    if (!newest.empty()) rows->push_back(std::move(newest.front()));
  }
  return {};
}

QString ReportQueries::count(const QString &table, const ReportFilter &f, qint64 *rows) {
  *rows = 0;
  if (!Schema::reportTables().contains(table)) return QStringLiteral("'%1' is not a report table").arg(table);
  QVariantList values;
  QSqlQuery q(connection_.database());
  q.prepare(QStringLiteral("SELECT COUNT(*) FROM %1").arg(table) + whereClause(f, &values));
  for (const QVariant &v : values) q.addBindValue(v);
  if (!q.exec() || !q.next()) return QStringLiteral("%1: %2").arg(table, q.lastError().text());
  *rows = q.value(0).toLongLong();
  return {};
}

QString ReportQueries::latestMapSnapshotId(qint64 sessionId, const QString &kind, double timeS, qint64 *id) {
  *id = 0;
  QSqlQuery q(connection_.database());
  q.setForwardOnly(true);
  // idx_map_snapshots_session_time serves the session and the time bound.
  q.prepare(
      QStringLiteral("SELECT id FROM map_snapshots WHERE session_id = ? AND time_s <= ? AND map_kind = ? AND "
                     "robot_id IS NULL ORDER BY time_s DESC, id DESC LIMIT 1"));
  q.addBindValue(sessionId);
  q.addBindValue(timeS);
  q.addBindValue(kind);
  if (!q.exec()) return QStringLiteral("map_snapshots: %1").arg(q.lastError().text());
  if (q.next()) *id = q.value(0).toLongLong();
  return {};
}

QString ReportQueries::mapSnapshot(qint64 id, MapSnapshotRow *row) {
  QSqlQuery q(connection_.database());
  q.setForwardOnly(true);
  q.prepare(
      QStringLiteral("SELECT session_id, robot_id, time_s, map_kind, feature_count, features_json, cells "
                     "FROM map_snapshots WHERE id = ?"));
  q.addBindValue(id);
  if (!q.exec()) return QStringLiteral("map_snapshots: %1").arg(q.lastError().text());
  if (!q.next()) return QStringLiteral("map_snapshots: no row %1").arg(id);
  row->sessionId = q.value(0).toLongLong();
  row->robotId = q.value(1).isNull() ? 0 : q.value(1).toLongLong();
  row->timeS = q.value(2).toDouble();
  row->kind = q.value(3).toString();
  row->featureCount = q.value(4).toLongLong();
  row->featuresJson = q.value(5).toString();
  row->cells = q.value(6).isNull() ? QByteArray() : q.value(6).toByteArray();
  return {};
}

}  // namespace cairn
