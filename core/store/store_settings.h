#pragma once
// Where the team database lives: an SQLite file (the default, in the user's data
// location) or a PostgreSQL server when the team spans machines (SPEC §5, issue 3).

#include <QString>

#include <optional>

namespace cairn {

enum class StoreEngine { Sqlite, Postgres };
QString toString(StoreEngine engine);

/// Durability of an SQLite commit. Normal survives a crash of the process (WAL);
/// Full also survives a power cut, at the cost of an fsync per transaction.
enum class SqliteSync { Normal, Full };

/// Immutable snapshot handed to each connection (the writer opens its own on its thread).
struct StoreSettings {
  StoreEngine engine = StoreEngine::Sqlite;
  QString sqlitePath;                          ///< the database file
  QString host = QStringLiteral("127.0.0.1");  ///< PostgreSQL server
  int port = 5432;
  QString database = QStringLiteral("cairn");
  QString user = QStringLiteral("postgres");
  QString password;
  int busyTimeoutMs = 2000;  ///< SQLite: how long a write waits for another writer's lock
  int connectTimeoutS = 5;   ///< PostgreSQL: connect timeout
  SqliteSync sqliteSync = SqliteSync::Normal;
  bool readOnly = false;  ///< check and export never create or change a file
  /// Who writes: every session this connection creates is tagged with it (sessions.coordinator,
  /// migration 7), so rows of several coordinators in one central database tell who wrote them.
  QString coordinator;

  /// "FILE", "sqlite:FILE" or "postgresql://USER[:PASSWORD]@HOST[:PORT]/DATABASE[?coordinator=NAME]".
  static std::optional<StoreSettings> fromUri(const QString &uri, QString *error = nullptr);
  static StoreSettings sqliteFile(const QString &path);
  /// The default database file: <user data location>/cairn.db.
  static QString defaultSqlitePath();
  /// For messages: the file, or the server and database, never the password.
  QString describe() const;
};

}  // namespace cairn
