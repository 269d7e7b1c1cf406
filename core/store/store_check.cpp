#include "store_check.h"

#include "schema.h"

#include <QSqlError>
#include <QSqlQuery>
#include <QTextStream>
#include <QVariant>

namespace cairn {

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
  // A table of this version's schema that is missing means someone edited the database by hand.
  const QStringList expected = state.version == report.latestVersion ? Schema::tables() : QStringList{};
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
  return text;
}

}  // namespace cairn
