#include "batch_inserter.h"

#include "float_blob.h"

#include <QSqlError>
#include <QVariant>

#include <cmath>

namespace cairn {

namespace {

const QVariant kNullDouble{QMetaType(QMetaType::Double)};
const QVariant kNullInt{QMetaType(QMetaType::LongLong)};

QVariant real(double v) { return std::isnan(v) ? kNullDouble : QVariant(v); }
QVariant idOrNull(qint64 id) { return id == 0 ? kNullInt : QVariant(id); }

// Binds the four columns every report row starts with, from position `base`; returns the next position.
int bindStamp(QSqlQuery &q, const ReportStamp &s, int base) {
  q.bindValue(base, s.sessionId);
  q.bindValue(base + 1, s.robotId);
  q.bindValue(base + 2, idOrNull(s.sensorId));
  q.bindValue(base + 3, s.timeS);
  return base + 4;
}

// "INSERT … VALUES (?, ?)" → "INSERT … VALUES (?, ?), (?, ?), …" for `rows` rows.
QString multiRowSql(const char *sql, int rows) {
  const QString one = QString::fromLatin1(sql);
  const qsizetype at = one.lastIndexOf(QLatin1String("VALUES ")) + 7;
  const QString group = one.mid(at);
  QString out = one.left(at);
  out.reserve(at + rows * (group.size() + 2));
  for (int i = 0; i < rows; ++i) {
    if (i) out += QLatin1String(", ");
    out += group;
  }
  return out;
}

// Rows per statement: one round trip for many rows matters on PostgreSQL (each EXECUTE
// is a round trip) and saves per-statement work on SQLite too.
constexpr int kRowsPerStatement = 64;

#define CAIRN_REPORT_INSERT(table, columns, marks) \
  "INSERT INTO " table " (session_id, robot_id, sensor_id, time_s, " columns ") VALUES (?, ?, ?, ?, " marks ")"

}  // namespace

BatchInserter::~BatchInserter() { reset(); }

void BatchInserter::reset() { statements_.clear(); }

QSqlQuery *BatchInserter::statement(const char *table, const char *sql, int rows, QString *error) {
  const auto key = std::make_pair(table, rows);
  auto it = statements_.find(key);
  if (it != statements_.end()) return it->second.get();
  auto q = std::make_unique<QSqlQuery>(connection_.database());
  q->setForwardOnly(true);
  if (!q->prepare(multiRowSql(sql, rows))) {
    *error = QStringLiteral("%1: cannot prepare the insert: %2").arg(QLatin1String(table), q->lastError().text());
    return nullptr;
  }
  return statements_.emplace(key, std::move(q)).first->second.get();
}

QString BatchInserter::write(const ReportBatch &batch) {
  if (batch.empty()) return {};
  QSqlDatabase db = connection_.database();
  if (!db.transaction()) return QStringLiteral("cannot begin a transaction: %1").arg(db.lastError().text());
  QString error = insertAll(batch);
  if (error.isEmpty() && !db.commit()) error = QStringLiteral("commit failed: %1").arg(db.lastError().text());
  if (!error.isEmpty()) {
    db.rollback();
    return error;
  }
  return {};
}

QString BatchInserter::insertAll(const ReportBatch &b) {
  QString error;
  // Inserts up to kRowsPerStatement rows per statement; `bind` binds one row's columns
  // from a base position, and `columns` is how many it binds.
  auto insert = [&](const char *table, const char *sql, const auto &rows, auto bind) -> bool {
    const int columns = static_cast<int>(QString::fromLatin1(sql).count(QLatin1Char('?')));
    for (std::size_t first = 0; first < rows.size(); first += kRowsPerStatement) {
      const int n = static_cast<int>(std::min<std::size_t>(kRowsPerStatement, rows.size() - first));
      QSqlQuery *q = statement(table, sql, n, &error);
      if (!q) return false;
      for (int k = 0; k < n; ++k) bind(*q, rows[first + static_cast<std::size_t>(k)], k * columns);
      if (!q->exec()) {
        error = QStringLiteral("%1: insert failed: %2").arg(QLatin1String(table), q->lastError().text());
        return false;
      }
    }
    return true;
  };

  const bool ok =
      insert("raw_packets",
             "INSERT INTO raw_packets (session_id, link, time_s, direction, robot_network_id, packet_type, frame) "
             "VALUES (?, ?, ?, ?, ?, ?, ?)",
             b.rawPackets,
             [](QSqlQuery &q, const RawPacketRow &r, int base) {
               q.bindValue(base + 0, r.sessionId);
               q.bindValue(base + 1, r.link);
               q.bindValue(base + 2, r.timeS);
               q.bindValue(base + 3, r.outgoing ? QStringLiteral("out") : QStringLiteral("in"));
               q.bindValue(base + 4, r.robotNetworkId);
               q.bindValue(base + 5, r.packetType);
               q.bindValue(base + 6, r.frame);
             }) &&
      insert("odometry", CAIRN_REPORT_INSERT("odometry", "x, y, theta, v, w, device_time_s", "?, ?, ?, ?, ?, ?"),
             b.odometry,
             [](QSqlQuery &q, const OdometryRow &r, int base) {
               int i = bindStamp(q, r.stamp, base);
               for (double v : {r.x, r.y, r.theta, r.v, r.w, r.deviceTimeS}) q.bindValue(i++, real(v));
             }) &&
      insert("encoders", CAIRN_REPORT_INSERT("encoders", "left_ticks, right_ticks", "?, ?"), b.encoders,
             [](QSqlQuery &q, const EncoderRow &r, int base) {
               const int i = bindStamp(q, r.stamp, base);
               q.bindValue(i, r.leftTicks);
               q.bindValue(i + 1, r.rightTicks);
             }) &&
      insert("laser_scans",
             CAIRN_REPORT_INSERT("laser_scans", "angle_min, angle_step, range_count, ranges, max_range, complete",
                                 "?, ?, ?, ?, ?, ?"),
             b.laserScans,
             [](QSqlQuery &q, const LaserScanRow &r, int base) {
               const int i = bindStamp(q, r.stamp, base);
               q.bindValue(i, r.angleMin);
               q.bindValue(i + 1, r.angleStep);
               q.bindValue(i + 2, static_cast<qint64>(r.ranges.size()));
               q.bindValue(i + 3, encodeFloatBlob(r.ranges));
               q.bindValue(i + 4, real(r.maxRange));
               q.bindValue(i + 5, r.complete ? 1 : 0);
             }) &&
      insert("ultrasonic",
             CAIRN_REPORT_INSERT("ultrasonic", "sensor_count, echo_us, ranges, speed_of_sound", "?, ?, ?, ?"),
             b.ultrasonic,
             [](QSqlQuery &q, const UltrasonicRow &r, int base) {
               const int i = bindStamp(q, r.stamp, base);
               q.bindValue(i, static_cast<qint64>(r.echoUs.size()));
               q.bindValue(i + 1, encodeFloatBlob(r.echoUs));
               q.bindValue(i + 2, encodeFloatBlob(r.ranges));
               q.bindValue(i + 3, r.speedOfSound);
             }) &&
      insert("infrared", CAIRN_REPORT_INSERT("infrared", "sensor_count, ranges", "?, ?"), b.infrared,
             [](QSqlQuery &q, const InfraredRow &r, int base) {
               const int i = bindStamp(q, r.stamp, base);
               q.bindValue(i, static_cast<qint64>(r.ranges.size()));
               q.bindValue(i + 1, encodeFloatBlob(r.ranges));
             }) &&
      insert("bumpers", CAIRN_REPORT_INSERT("bumpers", "sensor_count, pressed_mask", "?, ?"), b.bumpers,
             [](QSqlQuery &q, const BumperRow &r, int base) {
               const int i = bindStamp(q, r.stamp, base);
               q.bindValue(i, r.sensorCount);
               q.bindValue(i + 1, r.pressedMask);
             }) &&
      insert("compass", CAIRN_REPORT_INSERT("compass", "heading_deg, mx, my, mz, field, accepted", "?, ?, ?, ?, ?, ?"),
             b.compass,
             [](QSqlQuery &q, const CompassRow &r, int base) {
               int i = bindStamp(q, r.stamp, base);
               for (double v : {r.headingDeg, r.mx, r.my, r.mz, r.field}) q.bindValue(i++, real(v));
               q.bindValue(i, r.accepted ? 1 : 0);
             }) &&
      insert("imu", CAIRN_REPORT_INSERT("imu", "device_time_s, ax, ay, az, gx, gy, gz", "?, ?, ?, ?, ?, ?, ?"), b.imu,
             [](QSqlQuery &q, const ImuRow &r, int base) {
               int i = bindStamp(q, r.stamp, base);
               for (double v : {r.deviceTimeS, r.ax, r.ay, r.az, r.gx, r.gy, r.gz}) q.bindValue(i++, real(v));
             }) &&
      insert("gps",
             CAIRN_REPORT_INSERT("gps", "latitude_deg, longitude_deg, altitude_m, fix, satellites", "?, ?, ?, ?, ?"),
             b.gps,
             [](QSqlQuery &q, const GpsRow &r, int base) {
               const int i = bindStamp(q, r.stamp, base);
               q.bindValue(i, r.latitudeDeg);
               q.bindValue(i + 1, r.longitudeDeg);
               q.bindValue(i + 2, real(r.altitudeM));
               q.bindValue(i + 3, r.fix);
               q.bindValue(i + 4, r.satellites);
             }) &&
      insert("battery", CAIRN_REPORT_INSERT("battery", "voltage, current, charge_percent", "?, ?, ?"), b.battery,
             [](QSqlQuery &q, const BatteryRow &r, int base) {
               const int i = bindStamp(q, r.stamp, base);
               q.bindValue(i, r.voltage);
               q.bindValue(i + 1, real(r.current));
               q.bindValue(i + 2, real(r.chargePercent));
             }) &&
      insert("point_clouds", CAIRN_REPORT_INSERT("point_clouds", "point_count, points", "?, ?"), b.pointClouds,
             [](QSqlQuery &q, const PointCloudRow &r, int base) {
               const int i = bindStamp(q, r.stamp, base);
               q.bindValue(i, static_cast<qint64>(r.xyz.size() / 3));
               q.bindValue(i + 1, encodeFloatBlob(r.xyz));
             }) &&
      insert("range_bearing", CAIRN_REPORT_INSERT("range_bearing", "barcode, subject, range_m, bearing_rad", "?, ?, ?, ?"),
             b.rangeBearing,
             [](QSqlQuery &q, const RangeBearingRow &r, int base) {
               const int i = bindStamp(q, r.stamp, base);
               q.bindValue(i, r.barcode);
               q.bindValue(i + 1, idOrNull(r.subject));
               q.bindValue(i + 2, r.rangeM);
               q.bindValue(i + 3, r.bearingRad);
             }) &&
      insert("estimated_poses", CAIRN_REPORT_INSERT("estimated_poses", "x, y, theta, covariance, source", "?, ?, ?, ?, ?"),
             b.estimatedPoses,
             [](QSqlQuery &q, const PoseRow &r, int base) {
               const int i = bindStamp(q, r.stamp, base);
               q.bindValue(i, r.x);
               q.bindValue(i + 1, r.y);
               q.bindValue(i + 2, r.theta);
               q.bindValue(i + 3, r.covariance.empty() ? QVariant(QMetaType(QMetaType::QByteArray)) : QVariant(encodeFloatBlob(r.covariance)));
               q.bindValue(i + 4, r.source);
             }) &&
      insert("reference_poses", CAIRN_REPORT_INSERT("reference_poses", "x, y, theta, source", "?, ?, ?, ?"),
             b.referencePoses, [](QSqlQuery &q, const PoseRow &r, int base) {
               const int i = bindStamp(q, r.stamp, base);
               q.bindValue(i, r.x);
               q.bindValue(i + 1, r.y);
               q.bindValue(i + 2, r.theta);
               q.bindValue(i + 3, r.source);
             });
  return ok ? QString() : error;
}

}  // namespace cairn
