#pragma once
// One named Qt Sql connection, opened with the settings every Cairn connection uses
// (SQLite: WAL, foreign keys, busy timeout). Thread affinity: a QSqlDatabase may only be
// used on the thread that opened it, so each thread opens its own StoreConnection.

#include "store/store_settings.h"

#include <QSqlDatabase>
#include <QString>

namespace cairn {

class StoreConnection {
 public:
  explicit StoreConnection(StoreSettings settings);
  ~StoreConnection();
  StoreConnection(const StoreConnection &) = delete;
  StoreConnection &operator=(const StoreConnection &) = delete;

  /// Opens and configures the connection; returns an error message, empty on success.
  /// A file that is not an SQLite database fails here, before anything is written.
  QString open();
  /// Closes and removes the Qt connection. Every QSqlQuery on it must be gone by then.
  void close();
  bool isOpen() const;

  QSqlDatabase database() const;
  const StoreSettings &settings() const { return settings_; }
  StoreEngine engine() const { return settings_.engine; }

  /// Runs one statement; returns the error message with the statement, empty on success.
  QString exec(const QString &sql);
  /// Replaces the few type words the engines spell differently: {pk} and {blob}.
  QString dialect(QString sql) const;

 private:
  StoreSettings settings_;
  QString name_;
};

}  // namespace cairn
