#include "store/store_connection.h"

#include <QAtomicInteger>
#include <QDir>
#include <QFileInfo>
#include <QSqlError>
#include <QSqlQuery>
#include <QStringList>

namespace cairn {

namespace {
QAtomicInteger<quint64> connectionCounter;

QString errorText(const QSqlError &e) {
  const QString text = e.text().trimmed();
  return text.isEmpty() ? QStringLiteral("unknown database error") : text;
}
}  // namespace

StoreConnection::StoreConnection(StoreSettings settings)
    : settings_(std::move(settings)), name_(QStringLiteral("cairn-store-%1").arg(++connectionCounter)) {}

StoreConnection::~StoreConnection() { close(); }

QString StoreConnection::open() {
  close();
  if (settings_.engine == StoreEngine::Sqlite) {
    if (settings_.sqlitePath.isEmpty()) return QStringLiteral("no database file given");
    const QFileInfo file(settings_.sqlitePath);
    if (settings_.readOnly && !file.exists()) return QStringLiteral("%1: no such database file").arg(settings_.sqlitePath);
    if (!file.exists() && !file.absoluteDir().exists())
      return QStringLiteral("%1: the folder %2 does not exist").arg(settings_.sqlitePath, file.absolutePath());
    bool mayWriteJournalMode = false;
    // Scoped so that no handle to the connection is left when close() removes it.
    const QString error = [&]() -> QString {
      QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), name_);
      db.setDatabaseName(settings_.sqlitePath);
      QString options = QStringLiteral("QSQLITE_BUSY_TIMEOUT=%1").arg(settings_.busyTimeoutMs);
      if (settings_.readOnly) options += QStringLiteral(";QSQLITE_OPEN_READONLY");
      db.setConnectOptions(options);
      if (!db.open()) return QStringLiteral("%1: cannot open: %2").arg(settings_.sqlitePath, errorText(db.lastError()));
      // SQLite opens lazily: the first read of the header tells a database from another file.
      QSqlQuery probe(db);
      if (!probe.exec(QStringLiteral("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite\\_%' "
                                     "ESCAPE '\\'")))
        return QStringLiteral("%1 is not an SQLite database or is damaged (%2); nothing was written")
            .arg(settings_.sqlitePath, errorText(probe.lastError()));
      QStringList tables;
      while (probe.next()) tables << probe.value(0).toString().toLower();
      // Only a new file, or one with Cairn's first tables, may be switched to WAL: the
      // journal mode is written into the file, and a foreign database refused later
      // (Schema::inspect: "nothing was written") must stay byte for byte as it was.
      mayWriteJournalMode = tables.isEmpty() || tables == QStringList{QStringLiteral("schema_version")} ||
                            (tables.contains(QStringLiteral("schema_version")) && tables.contains(QStringLiteral("robots")) &&
                             tables.contains(QStringLiteral("sessions")) && tables.contains(QStringLiteral("raw_packets")));
      return {};
    }();
    if (!error.isEmpty()) {
      close();
      return error;
    }
    if (!settings_.readOnly) {
      // WAL: readers never block the writer, and a killed process loses no committed batch.
      // synchronous and foreign_keys hold for this connection only and write nothing.
      QStringList pragmas{settings_.sqliteSync == SqliteSync::Full ? QStringLiteral("PRAGMA synchronous=FULL")
                                                                   : QStringLiteral("PRAGMA synchronous=NORMAL"),
                          QStringLiteral("PRAGMA foreign_keys=ON")};
      if (mayWriteJournalMode) pragmas.prepend(QStringLiteral("PRAGMA journal_mode=WAL"));
      for (const QString &pragma : pragmas) {
        if (const QString failed = exec(pragma); !failed.isEmpty()) {
          close();
          return QStringLiteral("%1: %2").arg(settings_.sqlitePath, failed);
        }
      }
    }
    return {};
  }
  const QString pgError = [&]() -> QString {
    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QPSQL"), name_);
    db.setHostName(settings_.host);
    db.setPort(settings_.port);
    db.setDatabaseName(settings_.database);
    db.setUserName(settings_.user);
    db.setPassword(settings_.password);
    db.setConnectOptions(QStringLiteral("connect_timeout=%1").arg(settings_.connectTimeoutS));
    if (!db.open()) return QStringLiteral("%1: cannot connect: %2").arg(settings_.describe(), errorText(db.lastError()));
    return {};
  }();
  if (!pgError.isEmpty()) {
    close();
    return pgError;
  }
  if (const QString failed = exec(QStringLiteral("SET client_min_messages TO WARNING")); !failed.isEmpty()) {
    close();
    return QStringLiteral("%1: %2").arg(settings_.describe(), failed);
  }
  if (settings_.readOnly) exec(QStringLiteral("SET default_transaction_read_only = on"));
  return {};
}

void StoreConnection::close() {
  if (!QSqlDatabase::contains(name_)) return;
  {
    QSqlDatabase db = QSqlDatabase::database(name_, false);
    if (db.isOpen()) db.close();
  }
  QSqlDatabase::removeDatabase(name_);
}

bool StoreConnection::isOpen() const { return QSqlDatabase::contains(name_) && QSqlDatabase::database(name_, false).isOpen(); }

QSqlDatabase StoreConnection::database() const { return QSqlDatabase::database(name_, false); }

QString StoreConnection::exec(const QString &sql) {
  QSqlQuery q(database());
  if (q.exec(sql)) return {};
  return QStringLiteral("%1 (in: %2)").arg(errorText(q.lastError()), sql.simplified().left(120));
}

QString StoreConnection::dialect(QString sql) const {
  const bool pg = settings_.engine == StoreEngine::Postgres;
  sql.replace(QLatin1String("{pk}"),
              pg ? QLatin1String("BIGINT GENERATED BY DEFAULT AS IDENTITY PRIMARY KEY") : QLatin1String("INTEGER PRIMARY KEY"));
  sql.replace(QLatin1String("{blob}"), pg ? QLatin1String("BYTEA") : QLatin1String("BLOB"));
  return sql;
}

}  // namespace cairn
