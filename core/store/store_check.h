#pragma once
// `cairn db check`: is this a Cairn database, which schema version, is it intact, how
// many rows each table holds. On both engines: every schema_version row up to the
// version, every table of the schema, exact row counts. SQLite: PRAGMA integrity_check
// and foreign_key_check. PostgreSQL (whose storage checks itself): every foreign key the
// schema declares present and validated, no orphan rows under any of them, no invalid
// index.

#include "store/store_connection.h"

#include <QList>
#include <QPair>
#include <QString>
#include <QStringList>

namespace cairn {

struct StoreCheckReport {
  QString error;  ///< not openable, foreign or newer: nothing else was checked
  int schemaVersion = 0;
  int latestVersion = 0;
  bool intact = false;                      ///< integrity and foreign keys check out, every table exists
  QStringList problems;                     ///< what the integrity check found, for people
  QList<QPair<QString, qint64>> rowCounts;  ///< schema order
  /// Sessions by the coordinator that wrote them (schema 7 on; '' for sessions before it).
  QList<QPair<QString, qint64>> sessionsByCoordinator;

  bool ok() const { return error.isEmpty() && intact; }
  QString toText() const;
};

class StoreCheck {
 public:
  /// Runs on an open connection; reads only.
  static StoreCheckReport run(StoreConnection &connection);
};

}  // namespace cairn
