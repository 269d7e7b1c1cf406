#pragma once
// `cairn db check`: is this a Cairn database, which schema version, is it intact, how
// many rows each table holds.

#include "store_connection.h"

#include <QList>
#include <QPair>
#include <QString>
#include <QStringList>

namespace cairn {

struct StoreCheckReport {
  QString error;                 ///< not openable, foreign or newer: nothing else was checked
  int schemaVersion = 0;
  int latestVersion = 0;
  bool intact = false;           ///< integrity and foreign keys check out, every table exists
  QStringList problems;          ///< what the integrity check found, for people
  QList<QPair<QString, qint64>> rowCounts;  ///< schema order

  bool ok() const { return error.isEmpty() && intact; }
  QString toText() const;
};

class StoreCheck {
 public:
  /// Runs on an open connection; reads only.
  static StoreCheckReport run(StoreConnection &connection);
};

}  // namespace cairn
