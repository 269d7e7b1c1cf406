#pragma once
// The versioned schema of the team database and its migrations (SPEC §5, issue 3).
// Migrations are ordered steps; each runs in one transaction and records itself in
// schema_version. A database newer than this code, or one that is not Cairn's, is
// refused before anything is written.

#include "store/store_connection.h"

#include <QString>
#include <QStringList>

#include <vector>

namespace cairn {

struct Migration {
  int version = 0;
  QString description;
  QStringList statements;  ///< SQL with {pk}/{blob} placeholders (StoreConnection::dialect)
};

/// A foreign key as the schema declares it: table.column references parent(parentColumn).
struct ForeignKey {
  QString table, column, parent, parentColumn;
};

struct SchemaState {
  int version = 0;     ///< 0: an empty database, nothing created yet
  QStringList tables;  ///< every table found, sorted
};

class Schema {
 public:
  static const std::vector<Migration> &migrations();
  static int latestVersion();

  /// Every table of the latest schema, in creation order (parents before children).
  static QStringList tables();
  /// Tables whose rows are sensor reports: session_id, robot_id, sensor_id, time_s first
  /// (sensor_tables.h; generic_reports has those columns too but is not listed here).
  static QStringList reportTables();
  /// The tables a database at schema `version` has (schema_version and every table its
  /// migrations up to `version` create); none for 0.
  static QStringList tablesOf(int version);
  /// The foreign keys the schema up to `version` declares (default: the latest), read from
  /// its CREATE TABLE statements: what a database must hold whatever its catalog says.
  static const std::vector<ForeignKey> &foreignKeys(int version = -1);

  /// Reads the version. Fails with a message when the database is foreign (tables but
  /// no schema_version, or a schema_version but none of the schema's tables) or newer
  /// than latestVersion().
  static QString inspect(StoreConnection &connection, SchemaState *state);
  /// Brings the database to `targetVersion` (default: the latest). Writes nothing when
  /// inspect() fails.
  static QString migrate(StoreConnection &connection, int targetVersion = -1);
  /// Opens the connection and migrates: what every writer of the database calls first.
  static QString openAndMigrate(StoreConnection &connection);

 private:
  static QString migrateLocked(StoreConnection &connection, int targetVersion);
};

}  // namespace cairn
