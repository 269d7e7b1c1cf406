#include "store/batch_inserter.h"

#include "store/float_blob.h"
#include "store/postgres_copy.h"
#include "store/schema.h"

#include <QDateTime>
#include <QSqlError>
#include <QVariant>

#include <algorithm>
#include <cmath>

namespace cairn {

namespace {

/// A driver's error code that means the database refused the values, not the write:
/// PostgreSQL's SQLSTATE classes 22 (data exception) and 23 (integrity constraint
/// violation); SQLite's CONSTRAINT (19, also the code of a trigger's RAISE), MISMATCH (20)
/// and RANGE (25), primary or extended. FULL, IOERR, BUSY, a lost connection: not refusals.
bool refusesValues(const QString &nativeCode) {
  if (nativeCode.size() == 5)  // a SQLSTATE (SQLite's codes have at most four digits)
    return nativeCode.startsWith(QLatin1String("22")) || nativeCode.startsWith(QLatin1String("23"));
  bool ok = false;
  const int primary = nativeCode.toInt(&ok) & 0xff;  // a SQLite result code, primary or extended
  return ok && (primary == 19 || primary == 20 || primary == 25);
}

const QVariant kNullDouble{QMetaType(QMetaType::Double)};
const QVariant kNullInt{QMetaType(QMetaType::LongLong)};

QVariant real(double v) { return std::isnan(v) ? kNullDouble : QVariant(v); }
QVariant idOrNull(qint64 id) { return id == 0 ? kNullInt : QVariant(id); }

QVariant blob(const std::vector<float> &values) { return encodeFloatBlob(values); }
QVariant count(std::size_t n) { return static_cast<qint64>(n); }
QVariant flag(bool on) { return qint64{on ? 1 : 0}; }
// A NOT NULL text column: a null QString would be bound as NULL.
QVariant text(const QString &s) { return s.isNull() ? QVariant(QStringLiteral("")) : QVariant(s); }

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

// "INSERT INTO t (a, b) VALUES …" → "a, b", the column list COPY takes.
QString columnList(const QString &insertSql) {
  const qsizetype open = insertSql.indexOf(QLatin1Char('(')) + 1;
  return insertSql.mid(open, insertSql.indexOf(QLatin1Char(')'), open) - open);
}

CopyType copyType(ColumnType type) {
  switch (type) {
    case ColumnType::Real: return CopyType::Float8;
    case ColumnType::Integer: return CopyType::Int8;
    case ColumnType::SmallInt: return CopyType::Int2;
    case ColumnType::Text: return CopyType::Text;
    case ColumnType::FloatArray: return CopyType::Bytea;
  }
  return CopyType::Text;
}

constexpr auto kMapSnapshotInsert =
    "INSERT INTO map_snapshots (session_id, robot_id, time_s, map_kind, feature_count, features_json, cells) "
    "VALUES (?, ?, ?, ?, ?, ?, ?)";
const std::vector<CopyType> kMapSnapshotTypes{CopyType::Int8, CopyType::Int8, CopyType::Float8, CopyType::Text,
                                              CopyType::Int8, CopyType::Text, CopyType::Bytea};

constexpr auto kRawPacketInsert =
    "INSERT INTO raw_packets (session_id, link, time_s, direction, robot_network_id, packet_type, frame) "
    "VALUES (?, ?, ?, ?, ?, ?, ?)";
const std::vector<CopyType> kRawPacketTypes{CopyType::Int8, CopyType::Text, CopyType::Float8, CopyType::Text,
                                            CopyType::Int8, CopyType::Int8, CopyType::Bytea};

constexpr auto kOperatorActionInsert =
    "INSERT INTO operator_actions (session_id, robot_id, time_s, operator, command, hazard, outcome) "
    "VALUES (?, ?, ?, ?, ?, ?, ?)";
const std::vector<CopyType> kOperatorActionTypes{CopyType::Int8, CopyType::Int8, CopyType::Float8, CopyType::Text,
                                                 CopyType::Text, CopyType::Text, CopyType::Text};

// Prepared once by statement() for one row (multiRowSql leaves a one-row statement as it is).
constexpr auto kWriterCommitUpsert =
    "INSERT INTO writer_commits (writer, batch, row_count, committed_at_s) "
    "VALUES (?, ?, ?, ?) ON CONFLICT (writer) DO UPDATE SET batch = excluded.batch, row_count = excluded.row_count, "
    "committed_at_s = excluded.committed_at_s";

}  // namespace

BatchInserter::~BatchInserter() { reset(); }

qint64 BatchInserter::committedBatch(const QString &writer, QString *error) {
  QSqlQuery q(connection_.database());
  q.prepare(QStringLiteral("SELECT batch FROM writer_commits WHERE writer = ?"));
  q.bindValue(0, writer);
  if (!q.exec()) {
    *error = QStringLiteral("cannot read the commit ledger: %1").arg(q.lastError().text());
    return 0;
  }
  error->clear();
  return q.next() ? q.value(0).toLongLong() : 0;
}

void BatchInserter::reset() {
  statements_.clear();
  skipTriggers_.reset();
}

std::vector<BatchInserter::ReferencedKeys> BatchInserter::referencedKeys(const char *table, const QString &columns) {
  const QStringList names = columns.split(QStringLiteral(", "));
  std::vector<ReferencedKeys> keys;
  for (const ForeignKey &fk : Schema::foreignKeys())
    if (fk.table == QLatin1String(table))
      if (const qsizetype at = names.indexOf(fk.column); at >= 0) keys.push_back({&fk, static_cast<int>(at), {}});
  return keys;
}

QString BatchInserter::checkReferences(const char *table, ReferencedKeys &keys, std::set<std::pair<QString, qint64>> *verified) {
  std::sort(keys.ids.begin(), keys.ids.end());
  keys.ids.erase(std::unique(keys.ids.begin(), keys.ids.end()), keys.ids.end());
  std::erase_if(keys.ids, [&](qint64 id) { return verified->count({keys.key->parent, id}) > 0; });
  std::vector<qint64> missing;
  if (QString e = lockReferenced(connection_.database(), keys.key->parent, keys.key->parentColumn, keys.ids, &missing);
      !e.isEmpty())
    return QStringLiteral("%1: cannot check %2 against %3: %4").arg(QLatin1String(table), keys.key->column, keys.key->parent, e);
  if (!missing.empty()) {
    refusedValues_ = true;  // the rows name a parent that is not there: they can never be written
    return QStringLiteral("%1: %2 %3 refers to no row of %4 (foreign key %1.%2 → %4(%5)); no row was written")
        .arg(QLatin1String(table), keys.key->column)
        .arg(missing.front())
        .arg(keys.key->parent, keys.key->parentColumn);
  }
  for (qint64 id : keys.ids) verified->insert({keys.key->parent, id});
  return {};
}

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

QString BatchInserter::write(const ReportBatch &batch, const CommitMark *mark) {
  refusedValues_ = false;
  errorAtCommit_ = false;
  if (batch.empty()) return {};
  QSqlDatabase db = connection_.database();
  if (!db.transaction()) return QStringLiteral("cannot begin a transaction: %1").arg(db.lastError().text());
  QString error = insertAll(batch);
  if (error.isEmpty() && mark) {
    QSqlQuery *q = statement("writer_commits", QLatin1String(kWriterCommitUpsert), 1, &error);
    if (q) {
      q->bindValue(0, mark->writer);
      q->bindValue(1, mark->batch);
      q->bindValue(2, static_cast<qint64>(batch.rowCount()));
      q->bindValue(3, static_cast<double>(QDateTime::currentMSecsSinceEpoch()) / 1000.0);
      if (!q->exec()) error = QStringLiteral("writer_commits: cannot mark the batch: %1").arg(q->lastError().text());
    }
  }
  if (error.isEmpty() && !db.commit()) {
    error = QStringLiteral("commit failed: %1").arg(db.lastError().text());
    refusedValues_ = refusesValues(db.lastError().nativeErrorCode());  // a deferred constraint
    errorAtCommit_ = !refusedValues_;
  }
  if (!error.isEmpty()) {
    db.rollback();
    return error;
  }
  return {};
}

QString BatchInserter::insertAll(const ReportBatch &b) {
  refusedValues_ = false;
  QString error;
  const bool copy = canCopy(connection_.database());
  if (copy && !skipTriggers_) skipTriggers_ = maySkipTriggers(connection_.database());
  const bool skipTriggers = copy && *skipTriggers_;
  std::set<std::pair<QString, qint64>> verified;  // (parent table, id) checked in this batch
  QVariantList row;
  // One table's rows: `fill` puts row i's values, in the order of `sql`'s columns, into
  // `row`. PostgreSQL: one binary COPY. Otherwise multi-row INSERTs of up to
  // kRowsPerStatement rows, then one of the remainder.
  auto insert = [&](const char *table, const QString &sql, const std::vector<CopyType> &types, std::size_t rowCount,
                    auto fill) -> bool {
    if (rowCount == 0) return true;
    const int columns = static_cast<int>(types.size());
    auto next = [&](std::size_t i) -> bool {
      row.clear();
      if (!fill(i)) return false;
      if (row.size() == columns) return true;
      error = QStringLiteral("%1: a row has %2 values for %3 columns").arg(QLatin1String(table)).arg(row.size()).arg(columns);
      return false;
    };
    if (copy) {
      // Without the per-row foreign-key triggers, each key the rows refer to is checked
      // and locked once for the batch instead (lockReferenced), as the trigger would.
      const QString names = columnList(sql);
      std::vector<ReferencedKeys> keys = skipTriggers ? referencedKeys(table, names) : std::vector<ReferencedKeys>{};
      CopyEncoder rows(types);
      for (std::size_t i = 0; i < rowCount; ++i) {
        if (!next(i)) return false;
        rows.addRow(row);
        for (ReferencedKeys &k : keys)
          if (const QVariant &v = row[k.column]; !v.isNull() && (k.ids.empty() || k.ids.back() != v.toLongLong()))
            k.ids.push_back(v.toLongLong());
      }
      for (ReferencedKeys &k : keys)
        if (error = checkReferences(table, k, &verified); !error.isEmpty()) return false;
      QString sqlState;
      error = copyIn(connection_.database(), QLatin1String(table), names, rows.finish(), skipTriggers, &sqlState);
      refusedValues_ = !error.isEmpty() && refusesValues(sqlState);
      return error.isEmpty();
    }
    for (std::size_t first = 0; first < rowCount; first += kRowsPerStatement) {
      const int n = static_cast<int>(std::min<std::size_t>(kRowsPerStatement, rowCount - first));
      QSqlQuery *q = statement(table, sql, n, &error);
      if (!q) return false;
      for (int k = 0; k < n; ++k) {
        if (!next(first + static_cast<std::size_t>(k))) return false;
        for (int c = 0; c < columns; ++c) q->bindValue(k * columns + c, row[c]);
      }
      if (!q->exec()) {
        error = QStringLiteral("%1: insert failed: %2").arg(QLatin1String(table), q->lastError().text());
        refusedValues_ = refusesValues(q->lastError().nativeErrorCode());
        return false;
      }
    }
    return true;
  };
  // A report table's rows, by its description: the stamp, then one value per column.
  auto insertRows = [&](const SensorTable &table, std::size_t rowCount, auto stampOf, auto valuesOf) -> bool {
    std::vector<CopyType> types{CopyType::Int8, CopyType::Int8, CopyType::Int8, CopyType::Float8};
    for (const SensorColumn &c : table.columns) types.push_back(copyType(c.type));
    return insert(table.name, table.insertSql(), types, rowCount, [&](std::size_t i) {
      const ReportStamp &s = stampOf(i);
      row << s.sessionId << s.robotId << idOrNull(s.sensorId) << s.timeS << valuesOf(i);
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

  bool ok = insert("raw_packets", QLatin1String(kRawPacketInsert), kRawPacketTypes, b.rawPackets.size(),
                   [&](std::size_t i) {
                     const RawPacketRow &r = b.rawPackets[i];
                     row << r.sessionId << r.link << r.timeS << (r.outgoing ? QStringLiteral("out") : QStringLiteral("in"))
                         << r.robotNetworkId << r.packetType << r.frame;
                     return true;
                   }) &&
            typed("odometry", b.odometry, plain) && typed("encoders", b.encoders, plain) &&
            typed("laser_scans", b.laserScans, plain) && typed("ultrasonic", b.ultrasonic, plain) &&
            typed("infrared", b.infrared, plain) && typed("bumpers", b.bumpers, plain) && typed("compass", b.compass, plain) &&
            typed("imu", b.imu, plain) && typed("gps", b.gps, plain) && typed("battery", b.battery, plain) &&
            typed("point_clouds", b.pointClouds, plain) && typed("range_bearing", b.rangeBearing, plain) &&
            typed("estimated_poses", b.estimatedPoses, [](const PoseRow &r) { return values(r, true); }) &&
            typed("reference_poses", b.referencePoses, [](const PoseRow &r) { return values(r, false); });
  ok = ok &&
       insert("map_snapshots", QLatin1String(kMapSnapshotInsert), kMapSnapshotTypes, b.mapSnapshots.size(), [&](std::size_t i) {
         const MapSnapshotRow &r = b.mapSnapshots[i];
         row << r.sessionId << idOrNull(r.robotId) << r.timeS << r.kind << r.featureCount << r.featuresJson
             << (r.cells.isEmpty() ? QVariant(QMetaType(QMetaType::QByteArray)) : QVariant(r.cells));
         return true;
       });
  ok = ok && insert("operator_actions", QLatin1String(kOperatorActionInsert), kOperatorActionTypes, b.operatorActions.size(),
                    [&](std::size_t i) {
                      const OperatorActionRow &r = b.operatorActions[i];
                      row << r.sessionId << r.robotId << r.timeS << text(r.operatorName) << text(r.command) << text(r.hazard)
                          << text(r.outcome);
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
