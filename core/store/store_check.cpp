#include "store/store_check.h"

#include "store/schema.h"

#include <QSet>
#include <QSqlError>
#include <QSqlQuery>
#include <QTextStream>
#include <QVariant>

namespace cairn {

namespace {

// PostgreSQL keeps its files consistent itself; what can still be wrong is what a person
// or a failed command left: a foreign key dropped or never validated (then orphans), an
// index left invalid by a failed CREATE INDEX CONCURRENTLY.
void checkPostgres(StoreConnection &connection, int version, const QStringList &tables, QStringList *problems) {
  QSqlDatabase db = connection.database();
  QSet<QString> constrained;  // "table.column>parent" with a validated constraint
  {
    QSqlQuery q(db);
    if (!q.exec(QStringLiteral("SELECT c.conrelid::regclass::text, a.attname, c.confrelid::regclass::text, c.convalidated "
                               "FROM pg_constraint c JOIN pg_attribute a ON a.attrelid = c.conrelid AND a.attnum = c.conkey[1] "
                               "WHERE c.contype = 'f' AND c.connamespace = current_schema()::regnamespace"))) {
      problems->append(QStringLiteral("cannot read the foreign keys: %1").arg(q.lastError().text()));
    } else {
      while (q.next()) {
        const QString key = QStringLiteral("%1.%2>%3").arg(q.value(0).toString(), q.value(1).toString(), q.value(2).toString());
        if (q.value(3).toBool())
          constrained.insert(key);
        else
          problems->append(QStringLiteral("foreign key %1 is not validated").arg(key));
      }
    }
  }
  for (const ForeignKey &fk : Schema::foreignKeys(version)) {
    if (!tables.contains(fk.table) || !tables.contains(fk.parent)) continue;  // reported as a missing table
    if (!constrained.contains(QStringLiteral("%1.%2>%3").arg(fk.table, fk.column, fk.parent)))
      problems->append(QStringLiteral("table %1: the foreign key %2 → %3(%4) is missing")
                           .arg(fk.table, fk.column, fk.parent, fk.parentColumn));
    QSqlQuery q(db);
    if (!q.exec(QStringLiteral(
                    "SELECT COUNT(*) FROM %1 c WHERE c.%2 IS NOT NULL AND NOT EXISTS (SELECT 1 FROM %3 p WHERE p.%4 = c.%2)")
                    .arg(fk.table, fk.column, fk.parent, fk.parentColumn)) ||
        !q.next()) {
      problems->append(
          QStringLiteral("table %1: cannot check %2 against %3: %4").arg(fk.table, fk.column, fk.parent, q.lastError().text()));
      continue;
    }
    if (const qint64 orphans = q.value(0).toLongLong(); orphans > 0)
      problems->append(QStringLiteral("table %1: %2 rows refer by %3 to missing rows of %4")
                           .arg(fk.table)
                           .arg(orphans)
                           .arg(fk.column, fk.parent));
  }
  QSqlQuery q(db);
  if (!q.exec(QStringLiteral("SELECT i.indexrelid::regclass::text, i.indrelid::regclass::text FROM pg_index i "
                             "JOIN pg_class c ON c.oid = i.indexrelid "
                             "WHERE c.relnamespace = current_schema()::regnamespace AND NOT (i.indisvalid AND i.indisready)"))) {
    problems->append(QStringLiteral("cannot read the indexes: %1").arg(q.lastError().text()));
    return;
  }
  while (q.next())
    problems->append(QStringLiteral("index %1 of table %2 is invalid (a failed build): rebuild it with REINDEX")
                         .arg(q.value(0).toString(), q.value(1).toString()));
}

}  // namespace

StoreCheckReport StoreCheck::run(StoreConnection &connection) {
  StoreCheckReport report;
  report.latestVersion = Schema::latestVersion();
  SchemaState state;
  report.error = Schema::inspect(connection, &state);
  if (!report.error.isEmpty()) return report;
  report.schemaVersion = state.version;
  if (state.version == 0) {
    report.error = QStringLiteral("%1 is empty: no Cairn schema in it").arg(connection.settings().describe());
    return report;
  }
  // Every migration up to the version leaves its row: a gap means schema_version was edited.
  {
    QSqlQuery q(connection.database());
    QSet<int> versions;
    if (q.exec(QStringLiteral("SELECT version FROM schema_version")))
      while (q.next()) versions.insert(q.value(0).toInt());
    for (int v = 1; v <= state.version; ++v)
      if (!versions.contains(v))
        report.problems << QStringLiteral("schema_version has no row for version %1 of %2").arg(v).arg(state.version);
  }
  if (connection.engine() == StoreEngine::Postgres) checkPostgres(connection, state.version, state.tables, &report.problems);
  if (connection.engine() == StoreEngine::Sqlite) {
    QSqlQuery q(connection.database());
    if (!q.exec(QStringLiteral("PRAGMA integrity_check"))) {
      report.problems << QStringLiteral("integrity check failed to run: %1").arg(q.lastError().text());
    } else {
      while (q.next())
        if (const QString line = q.value(0).toString(); line != QLatin1String("ok")) report.problems << line;
    }
    QSqlQuery fk(connection.database());
    if (fk.exec(QStringLiteral("PRAGMA foreign_key_check")))
      while (fk.next())
        report.problems << QStringLiteral("table %1 row %2 refers to a missing row of %3")
                               .arg(fk.value(0).toString(), fk.value(1).toString(), fk.value(2).toString());
  }
  // A table of this version's schema that is missing means someone edited the database by
  // hand, or it is not Cairn's: a schema_version table alone is not "integrity ok".
  const QStringList expected = Schema::tablesOf(state.version);
  for (const QString &table : Schema::tables()) {
    if (!state.tables.contains(table)) {
      if (expected.contains(table)) report.problems << QStringLiteral("table %1 is missing").arg(table);
      continue;
    }
    QSqlQuery q(connection.database());
    if (!q.exec(QStringLiteral("SELECT COUNT(*) FROM %1").arg(table)) || !q.next()) {
      report.problems << QStringLiteral("table %1 cannot be read: %2").arg(table, q.lastError().text());
      continue;
    }
    report.rowCounts.append({table, q.value(0).toLongLong()});
  }
  if (state.version >= 7) {
    QSqlQuery q(connection.database());
    if (!q.exec(QStringLiteral("SELECT coordinator, COUNT(*) FROM sessions GROUP BY coordinator ORDER BY coordinator")))
      report.problems << QStringLiteral("sessions cannot be read by coordinator: %1").arg(q.lastError().text());
    while (q.next()) report.sessionsByCoordinator.append({q.value(0).toString(), q.value(1).toLongLong()});
  }
  report.intact = report.problems.isEmpty();
  return report;
}

QString StoreCheckReport::toText() const {
  QString text;
  QTextStream out(&text);
  if (!error.isEmpty()) {
    out << "error: " << error << "\n";
    return text;
  }
  out << "schema version: " << schemaVersion << " (this Cairn: " << latestVersion << ")\n";
  out << "integrity: " << (intact ? "ok" : "PROBLEMS") << "\n";
  for (const QString &p : problems) out << "  " << p << "\n";
  out << "rows:\n";
  for (const auto &[table, rows] : rowCounts) out << "  " << table.leftJustified(24) << " " << rows << "\n";
  if (!sessionsByCoordinator.isEmpty()) out << "sessions by coordinator:\n";
  for (const auto &[who, sessions] : sessionsByCoordinator)
    out << "  " << (who.isEmpty() ? QStringLiteral("(none)") : who).leftJustified(24) << " " << sessions << "\n";
  return text;
}

}  // namespace cairn
