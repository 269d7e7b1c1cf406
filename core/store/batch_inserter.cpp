#include "store/batch_inserter.h"

#include "store/float_blob.h"

#include <QSqlError>
#include <QVariant>

#include <cmath>

namespace cairn {

namespace {

const QVariant kNullDouble{QMetaType(QMetaType::Double)};
const QVariant kNullInt{QMetaType(QMetaType::LongLong)};

QVariant real(double v) { return std::isnan(v) ? kNullDouble : QVariant(v); }
QVariant idOrNull(qint64 id) { return id == 0 ? kNullInt : QVariant(id); }

QVariant blob(const std::vector<float> &values) { return encodeFloatBlob(values); }
QVariant count(std::size_t n) { return static_cast<qint64>(n); }
QVariant flag(bool on) { return qint64{on ? 1 : 0}; }

// The typed rows of report_rows.h as their table's values, in the column order of its
// description (sensor_tables.cpp); insertAll checks the count.
QVariantList values(const OdometryRow &r) {
  return {real(r.x), real(r.y), real(r.theta), real(r.v), real(r.w), real(r.deviceTimeS)};
}
QVariantList values(const EncoderRow &r) { return {r.leftTicks, r.rightTicks}; }
QVariantList values(const LaserScanRow &r) {
  return {r.angleMin, r.angleStep, count(r.ranges.size()), blob(r.ranges), real(r.maxRange), flag(r.complete)};
}
QVariantList values(const UltrasonicRow &r) { return {count(r.echoUs.size()), blob(r.echoUs), blob(r.ranges), r.speedOfSound}; }
QVariantList values(const InfraredRow &r) { return {count(r.ranges.size()), blob(r.ranges)}; }
QVariantList values(const BumperRow &r) { return {r.sensorCount, r.pressedMask}; }
QVariantList values(const CompassRow &r) {
  return {real(r.headingDeg), real(r.mx), real(r.my), real(r.mz), real(r.field), flag(r.accepted)};
}
QVariantList values(const ImuRow &r) {
  return {real(r.deviceTimeS), real(r.ax), real(r.ay), real(r.az), real(r.gx), real(r.gy), real(r.gz)};
}
QVariantList values(const GpsRow &r) { return {r.latitudeDeg, r.longitudeDeg, real(r.altitudeM), r.fix, r.satellites}; }
QVariantList values(const BatteryRow &r) { return {r.voltage, real(r.current), real(r.chargePercent)}; }
QVariantList values(const PointCloudRow &r) { return {count(r.xyz.size() / 3), blob(r.xyz)}; }
QVariantList values(const RangeBearingRow &r) { return {r.barcode, idOrNull(r.subject), r.rangeM, r.bearingRad}; }
QVariantList values(const PoseRow &r, bool withCovariance) {
  if (!withCovariance) return {r.x, r.y, r.theta, r.source};
  return {r.x, r.y, r.theta, r.covariance.empty() ? QVariant(QMetaType(QMetaType::QByteArray)) : blob(r.covariance), r.source};
}

// "INSERT … VALUES (?, ?)" → "INSERT … VALUES (?, ?), (?, ?), …" for `rows` rows.
QString multiRowSql(const QString &one, int rows) {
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

constexpr auto kMapSnapshotInsert =
    "INSERT INTO map_snapshots (session_id, robot_id, time_s, map_kind, feature_count, features_json, cells) "
    "VALUES (?, ?, ?, ?, ?, ?, ?)";

constexpr auto kRawPacketInsert =
    "INSERT INTO raw_packets (session_id, link, time_s, direction, robot_network_id, packet_type, frame) "
    "VALUES (?, ?, ?, ?, ?, ?, ?)";

}  // namespace

BatchInserter::~BatchInserter() { reset(); }

void BatchInserter::reset() { statements_.clear(); }

QSqlQuery *BatchInserter::statement(const char *table, const QString &sql, int rows, QString *error) {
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
  auto insert = [&](const char *table, const QString &sql, int columns, std::size_t rowCount, auto bind) -> bool {
    for (std::size_t first = 0; first < rowCount; first += kRowsPerStatement) {
      const int n = static_cast<int>(std::min<std::size_t>(kRowsPerStatement, rowCount - first));
      QSqlQuery *q = statement(table, sql, n, &error);
      if (!q) return false;
      for (int k = 0; k < n; ++k)
        if (!bind(*q, first + static_cast<std::size_t>(k), k * columns)) return false;
      if (!q->exec()) {
        error = QStringLiteral("%1: insert failed: %2").arg(QLatin1String(table), q->lastError().text());
        return false;
      }
    }
    return true;
  };
  // A report table's rows, by its description: the stamp, then one value per column.
  auto insertRows = [&](const SensorTable &table, std::size_t rowCount, auto stampOf, auto valuesOf) -> bool {
    const int columns = 4 + static_cast<int>(table.columns.size());
    return insert(table.name, table.insertSql(), columns, rowCount, [&](QSqlQuery &q, std::size_t i, int base) {
      const ReportStamp &s = stampOf(i);
      const QVariantList v = valuesOf(i);
      if (v.size() != columns - 4) {
        error = QStringLiteral("%1: a row has %2 values for %3 columns")
                    .arg(QLatin1String(table.name))
                    .arg(v.size())
                    .arg(columns - 4);
        return false;
      }
      q.bindValue(base, s.sessionId);
      q.bindValue(base + 1, s.robotId);
      q.bindValue(base + 2, idOrNull(s.sensorId));
      q.bindValue(base + 3, s.timeS);
      for (int c = 0; c < v.size(); ++c) q.bindValue(base + 4 + c, v[c]);
      return true;
    });
  };
  auto typed = [&](const char *name, const auto &rows, auto valuesOf) -> bool {
    if (rows.empty()) return true;
    const SensorTable *table = sensor_tables::find(QLatin1String(name));
    return insertRows(
        *table, rows.size(), [&](std::size_t i) -> const ReportStamp & { return rows[i].stamp; },
        [&](std::size_t i) { return valuesOf(rows[i]); });
  };
  auto plain = [](const auto &r) { return values(r); };

  bool ok = insert("raw_packets", QLatin1String(kRawPacketInsert), 7, b.rawPackets.size(),
                   [&](QSqlQuery &q, std::size_t i, int base) {
                     const RawPacketRow &r = b.rawPackets[i];
                     q.bindValue(base + 0, r.sessionId);
                     q.bindValue(base + 1, r.link);
                     q.bindValue(base + 2, r.timeS);
                     q.bindValue(base + 3, r.outgoing ? QStringLiteral("out") : QStringLiteral("in"));
                     q.bindValue(base + 4, r.robotNetworkId);
                     q.bindValue(base + 5, r.packetType);
                     q.bindValue(base + 6, r.frame);
                     return true;
                   }) &&
            typed("odometry", b.odometry, plain) && typed("encoders", b.encoders, plain) &&
            typed("laser_scans", b.laserScans, plain) && typed("ultrasonic", b.ultrasonic, plain) &&
            typed("infrared", b.infrared, plain) && typed("bumpers", b.bumpers, plain) && typed("compass", b.compass, plain) &&
            typed("imu", b.imu, plain) && typed("gps", b.gps, plain) && typed("battery", b.battery, plain) &&
            typed("point_clouds", b.pointClouds, plain) && typed("range_bearing", b.rangeBearing, plain) &&
            typed("estimated_poses", b.estimatedPoses, [](const PoseRow &r) { return values(r, true); }) &&
            typed("reference_poses", b.referencePoses, [](const PoseRow &r) { return values(r, false); });
  ok = ok && insert("map_snapshots", QLatin1String(kMapSnapshotInsert), 7, b.mapSnapshots.size(),
                    [&](QSqlQuery &q, std::size_t i, int base) {
                      const MapSnapshotRow &r = b.mapSnapshots[i];
                      q.bindValue(base + 0, r.sessionId);
                      q.bindValue(base + 1, idOrNull(r.robotId));
                      q.bindValue(base + 2, r.timeS);
                      q.bindValue(base + 3, r.kind);
                      q.bindValue(base + 4, r.featureCount);
                      q.bindValue(base + 5, r.featuresJson);
                      q.bindValue(base + 6, r.cells.isEmpty() ? QVariant(QMetaType(QMetaType::QByteArray)) : QVariant(r.cells));
                      return true;
                    });
  // Rows by description, table by table in the order they came (ids follow arrival).
  for (const SensorTable &table : sensor_tables::all()) {
    if (!ok) break;
    std::vector<const SensorRow *> rows;
    for (const SensorRow &r : b.sensorRows)
      if (r.table == &table) rows.push_back(&r);
    if (rows.empty()) continue;
    ok = insertRows(
        table, rows.size(), [&](std::size_t i) -> const ReportStamp & { return rows[i]->stamp; },
        [&](std::size_t i) { return rows[i]->values; });
  }
  return ok ? QString() : error;
}

}  // namespace cairn
