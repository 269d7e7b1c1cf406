#include "store/postgres_copy.h"

#include <QSqlDriver>
#include <QtEndian>

#include <libpq-fe.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace cairn {

namespace {

template <typename T>
void appendBigEndian(QByteArray &out, T value) {
  char bytes[sizeof(T)];
  qToBigEndian(value, bytes);
  out.append(bytes, sizeof(T));
}

// Qt Sql binds a null QString or QByteArray as NULL; COPY must store the same.
bool isNullValue(const QVariant &v) {
  if (v.isNull()) return true;
  switch (v.typeId()) {
    case QMetaType::QString: return static_cast<const QString *>(v.constData())->isNull();
    case QMetaType::QByteArray: return static_cast<const QByteArray *>(v.constData())->isNull();
    default: return false;
  }
}

PGconn *handleOf(const QSqlDatabase &db) {
  if (!db.isOpen() || !db.driver()) return nullptr;
  const QVariant handle = db.driver()->handle();
  // Qt registers the handle under libpq's struct name (typedef struct pg_conn PGconn).
  if (!handle.isValid() || (qstrcmp(handle.typeName(), "pg_conn*") != 0 && qstrcmp(handle.typeName(), "PGconn*") != 0))
    return nullptr;
  return *static_cast<PGconn *const *>(handle.constData());
}

QString messageOf(PGconn *conn, PGresult *result) {
  const char *text = result ? PQresultErrorMessage(result) : PQerrorMessage(conn);
  const QString message = QString::fromUtf8(text).trimmed();
  return message.isEmpty() ? QStringLiteral("the server gave no reason") : message;
}

// Reads every result of the command; the first error wins (its SQLSTATE into `sqlState`).
QString drainResults(PGconn *conn, QString *sqlState = nullptr) {
  QString error;
  while (PGresult *result = PQgetResult(conn)) {
    const ExecStatusType status = PQresultStatus(result);
    if (error.isEmpty() && status != PGRES_COMMAND_OK && status != PGRES_COPY_IN) {
      error = messageOf(conn, result);
      if (sqlState) *sqlState = QString::fromLatin1(PQresultErrorField(result, PG_DIAG_SQLSTATE));
    }
    PQclear(result);
    // A connection that died keeps answering COPY_IN on some libpq versions: stop on it.
    if (PQstatus(conn) == CONNECTION_BAD) {
      if (error.isEmpty()) error = messageOf(conn, nullptr);
      break;
    }
  }
  return error;
}

}  // namespace

CopyEncoder::CopyEncoder(std::vector<CopyType> types) : types_(std::move(types)) {
  static const char kSignature[] = "PGCOPY\n\377\r\n";  // 11 bytes with its NUL
  data_.append(kSignature, 11);
  appendBigEndian<qint32>(data_, 0);  // flags: no OIDs
  appendBigEndian<qint32>(data_, 0);  // no header extension
}

void CopyEncoder::addRow(const QVariantList &values) {
  appendBigEndian<qint16>(data_, static_cast<qint16>(types_.size()));
  for (std::size_t c = 0; c < types_.size(); ++c)
    add(types_[c], c < static_cast<std::size_t>(values.size()) ? values[static_cast<qsizetype>(c)] : QVariant());
}

void CopyEncoder::add(CopyType type, const QVariant &v) {
  if (isNullValue(v)) {
    appendBigEndian<qint32>(data_, -1);
    return;
  }
  switch (type) {
    case CopyType::Int8:
      appendBigEndian<qint32>(data_, 8);
      appendBigEndian<qint64>(data_, v.toLongLong());
      return;
    case CopyType::Int2:
      appendBigEndian<qint32>(data_, 2);
      appendBigEndian<qint16>(data_, static_cast<qint16>(v.toLongLong()));
      return;
    case CopyType::Float8: {
      const double d = v.toDouble();
      if (std::isnan(d)) {
        appendBigEndian<qint32>(data_, -1);
        return;
      }
      quint64 bits;
      std::memcpy(&bits, &d, sizeof bits);
      appendBigEndian<qint32>(data_, 8);
      appendBigEndian<quint64>(data_, bits);
      return;
    }
    case CopyType::Text: {
      const QByteArray text = v.toString().toUtf8();
      appendBigEndian<qint32>(data_, static_cast<qint32>(text.size()));
      data_.append(text);
      return;
    }
    case CopyType::Bytea: {
      const QByteArray bytes = v.toByteArray();
      appendBigEndian<qint32>(data_, static_cast<qint32>(bytes.size()));
      data_.append(bytes);
      return;
    }
  }
}

QByteArray CopyEncoder::finish() {
  appendBigEndian<qint16>(data_, -1);
  return std::move(data_);
}

bool canCopy(const QSqlDatabase &db) { return handleOf(db) != nullptr; }

bool maySkipTriggers(const QSqlDatabase &db) {
  PGconn *conn = handleOf(db);
  if (!conn) return false;
  const char *superuser = PQparameterStatus(conn, "is_superuser");
  return superuser && qstrcmp(superuser, "on") == 0;
}

QString lockReferenced(const QSqlDatabase &db, const QString &parent, const QString &column, const std::vector<qint64> &ids,
                       std::vector<qint64> *missing) {
  missing->clear();
  if (ids.empty()) return {};
  PGconn *conn = handleOf(db);
  if (!conn) return QStringLiteral("no PostgreSQL connection");
  QStringList list;
  for (qint64 id : ids) list << QString::number(id);
  const QByteArray sql = QStringLiteral("SELECT %2 FROM %1 WHERE %2 = ANY('{%3}'::bigint[]) FOR KEY SHARE")
                             .arg(parent, column, list.join(QLatin1Char(',')))
                             .toUtf8();
  PGresult *result = PQexec(conn, sql.constData());
  if (PQresultStatus(result) != PGRES_TUPLES_OK) {
    const QString why = messageOf(conn, result);
    PQclear(result);
    return why;
  }
  std::vector<qint64> found;
  for (int r = 0; r < PQntuples(result); ++r) found.push_back(QByteArray(PQgetvalue(result, r, 0)).toLongLong());
  PQclear(result);
  for (qint64 id : ids)
    if (std::find(found.begin(), found.end(), id) == found.end()) missing->push_back(id);
  return {};
}

namespace {
QString execCommand(PGconn *conn, const char *sql) {
  PGresult *result = PQexec(conn, sql);
  const QString error = PQresultStatus(result) == PGRES_COMMAND_OK ? QString() : messageOf(conn, result);
  PQclear(result);
  return error;
}

QString copyRows(PGconn *conn, const QString &table, const QString &columns, const QByteArray &data, QString *sqlState) {
  const QByteArray sql = QStringLiteral("COPY %1 (%2) FROM STDIN (FORMAT binary)").arg(table, columns).toUtf8();
  PGresult *start = PQexec(conn, sql.constData());
  if (PQresultStatus(start) != PGRES_COPY_IN) {
    const QString why = messageOf(conn, start);
    PQclear(start);
    drainResults(conn);
    return why;
  }
  PQclear(start);
  // In pieces: PQputCopyData takes an int, and a batch of point clouds may be larger.
  constexpr qsizetype kPiece = qsizetype{1} << 20;
  for (qsizetype at = 0; at < data.size(); at += kPiece) {
    const int n = static_cast<int>(std::min(kPiece, data.size() - at));
    if (PQputCopyData(conn, data.constData() + at, n) != 1) {
      const QString why = messageOf(conn, nullptr);
      PQputCopyEnd(conn, "client failed to send the rows");
      drainResults(conn);
      return why;
    }
  }
  if (PQputCopyEnd(conn, nullptr) != 1) {
    const QString why = messageOf(conn, nullptr);
    drainResults(conn);
    return why;
  }
  if (const QString why = drainResults(conn, sqlState); !why.isEmpty()) return why;
  return {};
}
}  // namespace

QString copyIn(const QSqlDatabase &db, const QString &table, const QString &columns, const QByteArray &data, bool withoutTriggers,
               QString *sqlState) {
  PGconn *conn = handleOf(db);
  if (!conn) return QStringLiteral("%1: no PostgreSQL connection to copy into").arg(table);
  auto failed = [&](const QString &why) { return QStringLiteral("%1: copy failed: %2").arg(table, why); };
  // SET LOCAL: for this transaction only, and set back right after the copy, so nothing
  // else the caller runs in it goes unchecked.
  if (withoutTriggers)
    if (QString why = execCommand(conn, "SET LOCAL session_replication_role = replica"); !why.isEmpty()) return failed(why);
  const QString copied = copyRows(conn, table, columns, data, sqlState);
  if (withoutTriggers && copied.isEmpty())
    if (QString why = execCommand(conn, "SET LOCAL session_replication_role TO DEFAULT"); !why.isEmpty()) return failed(why);
  return copied.isEmpty() ? QString() : failed(copied);
}

}  // namespace cairn
