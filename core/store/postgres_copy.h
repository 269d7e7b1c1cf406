#pragma once
// PostgreSQL's fast ingest: rows streamed by COPY … FROM STDIN in the binary format, on
// the libpq connection under a Qt QPSQL connection (QSqlDriver::handle()), so the copy
// runs inside the transaction the caller opened through Qt. Qt's driver sends every
// prepared statement as EXECUTE with the values spelt as SQL literals, which the server
// parses one by one; a binary COPY hands it the values as they are stored and needs one
// round trip per table a batch, whatever the row count (no 65535 bind-parameter limit).

#include <QByteArray>
#include <QSqlDatabase>
#include <QString>
#include <QVariant>

#include <vector>

namespace cairn {

/// The column types binary COPY needs, each exactly as wide as the server's type.
enum class CopyType { Int8, Int2, Float8, Text, Bytea };

/// The rows of one table in COPY's binary format.
class CopyEncoder {
 public:
  explicit CopyEncoder(std::vector<CopyType> types);
  /// Appends one row, one value per column in order; a null QVariant (or a null string or
  /// byte array, as Qt Sql binds them) is NULL, and so is a NaN double, as on SQLite.
  void addRow(const QVariantList &values);
  /// The header, the rows and the trailer.
  QByteArray finish();
  std::size_t columnCount() const { return types_.size(); }

 private:
  void add(CopyType type, const QVariant &value);
  std::vector<CopyType> types_;
  QByteArray data_;
};

/// True when `db` is a QPSQL connection whose libpq handle is reachable.
bool canCopy(const QSqlDatabase &db);
/// True when the connection's role may turn off the per-row foreign-key triggers for its
/// own transaction (session_replication_role needs a superuser).
bool maySkipTriggers(const QSqlDatabase &db);
/// What the foreign-key trigger does for each inserted row, once for a whole batch: locks
/// the rows of `parent` whose `column` is one of `ids` (FOR KEY SHARE, until the
/// transaction ends, so they cannot be deleted before the commit) and puts the ids that
/// have no row into `missing`. Returns an error message when the query fails.
QString lockReferenced(const QSqlDatabase &db, const QString &parent, const QString &column, const std::vector<qint64> &ids,
                       std::vector<qint64> *missing);
/// Runs `COPY table (columns) FROM STDIN (FORMAT binary)` with `data` (CopyEncoder) on
/// `db`'s connection. `withoutTriggers`: the foreign-key triggers are off for this copy
/// only (the caller has run lockReferenced for every key); back on afterwards. Returns the
/// server's message on an error (a constraint violated, the connection lost): then the
/// transaction is aborted and nothing of it is kept; `sqlState`, when given, gets the
/// error's SQLSTATE (empty when the server sent none, e.g. the connection was lost).
QString copyIn(const QSqlDatabase &db, const QString &table, const QString &columns, const QByteArray &data, bool withoutTriggers,
               QString *sqlState = nullptr);

}  // namespace cairn
