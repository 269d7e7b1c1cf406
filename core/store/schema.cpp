#include "store/schema.h"

#include "store/sensor_tables.h"

#include <QDateTime>
#include <QRegularExpression>
#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

#include <algorithm>
#include <map>
#include <mutex>

namespace cairn {

namespace {

// The report tables' statements, from their descriptions (sensor_tables.h).
QStringList reportTablesOf(int version) {
  QStringList statements;
  for (const SensorTable *t : sensor_tables::createdBy(version)) statements << t->createStatements();
  return statements;
}

Migration identityTables() {
  return {1,
          QStringLiteral("robots, sensors, protocol layouts, module settings, sessions, raw packet log"),
          {QStringLiteral("CREATE TABLE protocol_layouts (id {pk}, name TEXT NOT NULL, version BIGINT NOT NULL, "
                          "layout_json TEXT NOT NULL, stored_at_s DOUBLE PRECISION NOT NULL, UNIQUE (name, version))"),
           QStringLiteral("CREATE TABLE robots (id {pk}, network_id BIGINT, name TEXT NOT NULL UNIQUE, "
                          "robot_class TEXT NOT NULL DEFAULT 'ground', kinematics TEXT NOT NULL DEFAULT 'differential', "
                          "parameters_json TEXT NOT NULL DEFAULT '{}', model_ref TEXT, "
                          "layout_id BIGINT REFERENCES protocol_layouts(id))"),
           QStringLiteral("CREATE TABLE sensors (id {pk}, robot_id BIGINT NOT NULL REFERENCES robots(id), "
                          "sensor_type TEXT NOT NULL, name TEXT NOT NULL, "
                          "x DOUBLE PRECISION NOT NULL DEFAULT 0, y DOUBLE PRECISION NOT NULL DEFAULT 0, "
                          "z DOUBLE PRECISION NOT NULL DEFAULT 0, roll DOUBLE PRECISION NOT NULL DEFAULT 0, "
                          "pitch DOUBLE PRECISION NOT NULL DEFAULT 0, yaw DOUBLE PRECISION NOT NULL DEFAULT 0, "
                          "settings_json TEXT NOT NULL DEFAULT '{}', UNIQUE (robot_id, name))"),
           QStringLiteral("CREATE TABLE sessions (id {pk}, name TEXT NOT NULL, source TEXT NOT NULL, "
                          "started_at_s DOUBLE PRECISION NOT NULL, ended_at_s DOUBLE PRECISION, notes TEXT NOT NULL DEFAULT '')"),
           QStringLiteral("CREATE TABLE module_settings (robot_id BIGINT NOT NULL REFERENCES robots(id), "
                          "module BIGINT NOT NULL, module_name TEXT NOT NULL, settings_json TEXT NOT NULL, "
                          "changed_at_s DOUBLE PRECISION NOT NULL, changed_by TEXT NOT NULL, PRIMARY KEY (robot_id, module))"),
           QStringLiteral("CREATE TABLE module_settings_history (id {pk}, robot_id BIGINT NOT NULL REFERENCES robots(id), "
                          "module BIGINT NOT NULL, module_name TEXT NOT NULL, settings_json TEXT NOT NULL, "
                          "changed_at_s DOUBLE PRECISION NOT NULL, changed_by TEXT NOT NULL, "
                          "session_id BIGINT REFERENCES sessions(id))"),
           QStringLiteral(
               "CREATE INDEX idx_module_settings_history_robot ON module_settings_history (robot_id, module, changed_at_s)"),
           // direction: 'in' (report from a robot) or 'out' (command to it); frame: every byte from the header to the checksum.
           QStringLiteral("CREATE TABLE raw_packets (id {pk}, session_id BIGINT NOT NULL REFERENCES sessions(id), "
                          "link TEXT NOT NULL, time_s DOUBLE PRECISION NOT NULL, direction TEXT NOT NULL, "
                          "robot_network_id BIGINT NOT NULL, packet_type BIGINT NOT NULL, frame {blob} NOT NULL)"),
           QStringLiteral("CREATE INDEX idx_raw_packets_session_time ON raw_packets (session_id, time_s)")}};
}

Migration sensorTables() {
  // Arrays are blobs of little-endian float32 (float_blob.h): compact, and identical in both engines.
  return {2, QStringLiteral("one report table per sensor type"), reportTablesOf(2)};
}

Migration posesAndMaps() {
  QStringList s = reportTablesOf(3);
  s << QStringLiteral(
           "CREATE TABLE reference_landmarks (id {pk}, session_id BIGINT NOT NULL REFERENCES sessions(id), "
           "subject BIGINT NOT NULL, x DOUBLE PRECISION NOT NULL, y DOUBLE PRECISION NOT NULL, "
           "x_std DOUBLE PRECISION, y_std DOUBLE PRECISION, UNIQUE (session_id, subject))")
    << QStringLiteral(
           "CREATE TABLE barcodes (id {pk}, session_id BIGINT NOT NULL REFERENCES sessions(id), "
           "subject BIGINT NOT NULL, barcode BIGINT NOT NULL, robot_id BIGINT REFERENCES robots(id), "
           "UNIQUE (session_id, barcode))")
    // features_json: [{"type": "line", "params": [rho, alpha], "covariance": [..], "endpoints": [..]}, …]
    << QStringLiteral(
           "CREATE TABLE map_snapshots (id {pk}, session_id BIGINT NOT NULL REFERENCES sessions(id), "
           "robot_id BIGINT REFERENCES robots(id), time_s DOUBLE PRECISION NOT NULL, map_kind TEXT NOT NULL, "
           "feature_count BIGINT NOT NULL, features_json TEXT NOT NULL)")
    << QStringLiteral("CREATE INDEX idx_map_snapshots_session_time ON map_snapshots (session_id, time_s)");
  return {3, QStringLiteral("estimated and reference poses, landmarks, barcodes, map snapshots"), s};
}

// The robots the team is made of (the robot wizard): one row per radio ID, so an ID is
// unique in the team while dataset robots (MRCLAM, CARMEN) keep theirs in robots.network_id.
Migration teamRobots() {
  return {4,
          QStringLiteral("team robots: radio ID, link and the robot's row"),
          {QStringLiteral("CREATE TABLE team_robots (network_id BIGINT PRIMARY KEY, "
                          "robot_id BIGINT NOT NULL UNIQUE REFERENCES robots(id), link_uri TEXT NOT NULL DEFAULT '', "
                          "updated_at_s DOUBLE PRECISION NOT NULL)")}};
}

// Reports no sensor table takes: packet name and type, decoded fields as JSON (sensor_tables.h).
Migration genericReports() {
  return {5, QStringLiteral("generic reports: what no sensor table takes, with its decoded fields"), reportTablesOf(5)};
}

// The online occupancy grid beside the SLAM features (issue 15): its cells, compressed
// (runtime/map_snapshot_format.h), in a row of map_kind 'occupancy_grid' whose
// features_json holds the geometry. NULL for kinds without cells.
Migration mapSnapshotCells() {
  return {6,
          QStringLiteral("map snapshots: cells of an occupancy grid"),
          {QStringLiteral("ALTER TABLE map_snapshots ADD COLUMN cells {blob}")}};
}

// Several coordinators share one central database (issue 17): each session says which
// one wrote it (StoreSettings::coordinator); '' for sessions recorded before.
Migration sessionCoordinator() {
  return {7,
          QStringLiteral("sessions: the coordinator that wrote them"),
          {QStringLiteral("ALTER TABLE sessions ADD COLUMN coordinator TEXT NOT NULL DEFAULT ''"),
           QStringLiteral("CREATE INDEX idx_sessions_coordinator ON sessions (coordinator)")}};
}

// Guarded commands an operator confirmed (issue 21): who sent what to which robot, the
// hazard the console named, and the outcome ("sent", or why it was not sent). The packet
// itself is in raw_packets; this row is what says a person chose it.
Migration operatorActions() {
  return {8,
          QStringLiteral("operator actions: confirmed hazardous commands and who sent them"),
          {QStringLiteral("CREATE TABLE operator_actions (id {pk}, session_id BIGINT NOT NULL REFERENCES sessions(id), "
                          "robot_id BIGINT NOT NULL REFERENCES robots(id), time_s DOUBLE PRECISION NOT NULL, "
                          "operator TEXT NOT NULL, command TEXT NOT NULL, hazard TEXT NOT NULL, outcome TEXT NOT NULL)"),
           QStringLiteral("CREATE INDEX idx_operator_actions_session_time ON operator_actions (session_id, time_s)")}};
}

// The report writer's commit ledger (issue 20): each of its transactions also sets its
// writer's row to the transaction's batch number. When a COMMIT's reply is lost (the
// connection drops after the server committed), the writer reads its row after
// reconnecting: the batch is either there, or not written at all, never written twice.
Migration writerCommits() {
  return {9,
          QStringLiteral("writer commits: the last batch each report writer committed"),
          {QStringLiteral("CREATE TABLE writer_commits (writer TEXT PRIMARY KEY, batch BIGINT NOT NULL, "
                          "row_count BIGINT NOT NULL, committed_at_s DOUBLE PRECISION NOT NULL)")}};
}

// Pose fusion (issue 16): the vision heading's own table (before, its reports went to
// generic_reports) and the filter's sensor-error estimates.
Migration poseFusionTables() {
  return {10, QStringLiteral("pose fusion: vision headings with their frame's time, the filter's sensor-error estimates"),
          reportTablesOf(10)};
}

QStringList existingTables(StoreConnection &connection) {
  QStringList tables = connection.database().tables(QSql::Tables);
  tables.removeIf([](const QString &t) { return t.startsWith(QLatin1String("sqlite_")); });
  for (QString &t : tables) t = t.toLower();
  std::sort(tables.begin(), tables.end());
  return tables;
}

}  // namespace

const std::vector<Migration> &Schema::migrations() {
  static const std::vector<Migration> list{identityTables(), sensorTables(),     posesAndMaps(),       teamRobots(),
                                           genericReports(), mapSnapshotCells(), sessionCoordinator(), operatorActions(),
                                           writerCommits(),  poseFusionTables()};
  return list;
}

int Schema::latestVersion() { return migrations().back().version; }

QStringList Schema::tables() {
  QStringList list{QStringLiteral("schema_version"),
                   QStringLiteral("protocol_layouts"),
                   QStringLiteral("robots"),
                   QStringLiteral("sensors"),
                   QStringLiteral("sessions"),
                   QStringLiteral("module_settings"),
                   QStringLiteral("module_settings_history"),
                   QStringLiteral("raw_packets")};
  list << reportTables() << QStringLiteral("reference_landmarks") << QStringLiteral("barcodes") << QStringLiteral("map_snapshots")
       << QStringLiteral("team_robots") << QLatin1String(sensor_tables::generic().name) << QStringLiteral("operator_actions");
  return list;
}

QStringList Schema::reportTables() { return sensor_tables::reportTableNames(); }

QStringList Schema::tablesOf(int version) {
  static const QRegularExpression create(QStringLiteral("^CREATE TABLE (\\w+) \\("));
  QStringList list;
  if (version <= 0) return list;
  list << QStringLiteral("schema_version");
  for (const Migration &m : migrations()) {
    if (m.version > version) break;
    for (const QString &statement : m.statements)
      if (const QRegularExpressionMatch table = create.match(statement); table.hasMatch()) list << table.captured(1);
  }
  return list;
}

const std::vector<ForeignKey> &Schema::foreignKeys(int version) {
  static const QRegularExpression create(QStringLiteral("^CREATE TABLE (\\w+) \\("));
  static const QRegularExpression reference(
      QStringLiteral("(\\w+) BIGINT(?: NOT NULL)?(?: UNIQUE)? REFERENCES (\\w+)\\((\\w+)\\)"));
  // Parsed once per version: the inserter asks for every batch.
  static std::map<int, std::vector<ForeignKey>> cache;
  static std::mutex guard;
  if (version < 0) version = latestVersion();
  const std::lock_guard lock(guard);
  auto [it, made] = cache.try_emplace(version);
  if (!made) return it->second;
  for (const Migration &m : migrations()) {
    if (m.version > version) break;
    for (const QString &statement : m.statements) {
      const QRegularExpressionMatch table = create.match(statement);
      if (!table.hasMatch()) continue;
      for (auto r = reference.globalMatch(statement); r.hasNext();) {
        const QRegularExpressionMatch k = r.next();
        it->second.push_back({table.captured(1), k.captured(1), k.captured(2), k.captured(3)});
      }
    }
  }
  return it->second;
}

QString Schema::inspect(StoreConnection &connection, SchemaState *state) {
  SchemaState found;
  found.tables = existingTables(connection);
  const QString where = connection.settings().describe();
  if (state) *state = found;
  if (!found.tables.contains(QLatin1String("schema_version"))) {
    if (!found.tables.isEmpty())
      return QStringLiteral(
                 "%1 is not a Cairn database: it holds tables (%2) but no schema_version; "
                 "nothing was written — choose another file or database")
          .arg(where, found.tables.mid(0, 6).join(QStringLiteral(", ")));
    if (state) *state = found;
    return {};
  }
  {
    QSqlQuery q(connection.database());
    if (!q.exec(QStringLiteral("SELECT MAX(version) FROM schema_version")) || !q.next())
      return QStringLiteral("%1: cannot read schema_version: %2").arg(where, q.lastError().text());
    found.version = q.value(0).toInt();
  }
  if (found.version > latestVersion())
    return QStringLiteral(
               "%1 has schema version %2, newer than this Cairn knows (%3); "
               "open it with a newer Cairn — nothing was written")
        .arg(where)
        .arg(found.version)
        .arg(latestVersion());
  // A schema_version table alone does not make a Cairn database: one whose version's first
  // tables (robots, sessions, …) are all missing is someone else's.
  if (found.version > 0) {
    QStringList missing;
    for (const QString &table : tablesOf(1))
      if (!found.tables.contains(table)) missing << table;
    if (missing.size() == tablesOf(1).size() - 1)
      return QStringLiteral(
                 "%1 is not a Cairn database: it has a schema_version table (version %2) but none of the "
                 "schema's tables (%3); nothing was written — choose another file or database")
          .arg(where)
          .arg(found.version)
          .arg(missing.join(QStringLiteral(", ")));
  }
  if (state) *state = found;
  return {};
}

QString Schema::migrate(StoreConnection &connection, int targetVersion) {
  if (targetVersion < 0) targetVersion = latestVersion();
  // Coordinators starting at once against one server would otherwise both see the old
  // version and run the same migration twice (the second fails): on PostgreSQL they take
  // turns on an advisory lock, and each reads the version only once it holds it. The
  // lock goes with the connection if the process dies.
  constexpr qint64 kMigrationLock = 4341920617;  // any number of our own
  const bool pg = connection.engine() == StoreEngine::Postgres;
  auto lock = [&](const char *call) {
    return connection.exec(QStringLiteral("SELECT %1(%2)").arg(QLatin1String(call)).arg(kMigrationLock));
  };
  if (pg)
    if (QString error = lock("pg_advisory_lock"); !error.isEmpty())
      return QStringLiteral("%1: cannot take the migration lock: %2").arg(connection.settings().describe(), error);
  const QString error = migrateLocked(connection, targetVersion);
  if (pg) lock("pg_advisory_unlock");
  return error;
}

QString Schema::migrateLocked(StoreConnection &connection, int targetVersion) {
  SchemaState state;
  if (QString error = inspect(connection, &state); !error.isEmpty()) return error;
  if (state.version >= targetVersion) return {};
  QSqlDatabase db = connection.database();
  auto failed = [&](const Migration &m, const QString &why) {
    db.rollback();
    return QStringLiteral("%1: migration to schema version %2 (%3) failed, nothing of it was kept: %4")
        .arg(connection.settings().describe())
        .arg(m.version)
        .arg(m.description, why);
  };
  if (state.version == 0) {
    if (QString error = connection.exec(QStringLiteral("CREATE TABLE IF NOT EXISTS schema_version (version BIGINT PRIMARY KEY, "
                                                       "description TEXT NOT NULL, applied_at_s DOUBLE PRECISION NOT NULL)"));
        !error.isEmpty())
      return QStringLiteral("%1: cannot create schema_version: %2").arg(connection.settings().describe(), error);
  }
  for (const Migration &m : migrations()) {
    if (m.version <= state.version || m.version > targetVersion) continue;
    if (!db.transaction()) return failed(m, db.lastError().text());
    for (const QString &statement : m.statements)
      if (QString error = connection.exec(connection.dialect(statement)); !error.isEmpty()) return failed(m, error);
    {
      QSqlQuery q(db);
      q.prepare(QStringLiteral("INSERT INTO schema_version (version, description, applied_at_s) VALUES (?, ?, ?)"));
      q.addBindValue(m.version);
      q.addBindValue(m.description);
      q.addBindValue(QDateTime::currentMSecsSinceEpoch() / 1000.0);
      if (!q.exec()) return failed(m, q.lastError().text());
    }
    if (!db.commit()) return failed(m, db.lastError().text());
  }
  return {};
}

QString Schema::openAndMigrate(StoreConnection &connection) {
  if (QString error = connection.open(); !error.isEmpty()) return error;
  return migrate(connection);
}

}  // namespace cairn
