#pragma once
// A fresh, empty database for one test on the engine the test run is for:
// CAIRN_TEST_STORE_ENGINE=postgres uses the server of the CTest fixture (its port in
// CAIRN_TEST_PG_DIR/port) and creates a database per test; otherwise an SQLite file in
// a temporary folder.

#include "store/store_connection.h"
#include "store/store_settings.h"

#include <QObject>
#include <QTemporaryDir>

#include <memory>
#include <optional>

namespace cairn::test {

class TestDatabase {
 public:
  /// Null with `*skipReason` set when the engine cannot be used here.
  static std::unique_ptr<TestDatabase> create(QString *skipReason);
  ~TestDatabase();

  const StoreSettings &settings() const { return settings_; }
  bool isPostgres() const { return settings_.engine == StoreEngine::Postgres; }
  /// Runs SQL on the PostgreSQL maintenance database (terminate backends, …).
  QString adminExec(const QString &sql);
  QString folder() const { return dir_ ? dir_->path() : QString(); }

 private:
  StoreSettings settings_;
  StoreSettings admin_;
  std::unique_ptr<QTemporaryDir> dir_;
};

bool postgresRequested();

/// The store tests' fixture: a fresh database in `db_` before every test function (the
/// function is skipped where the engine cannot be used here), dropped after it. A test
/// class derives from it instead of QObject.
class DatabaseTest : public QObject {
  Q_OBJECT
 protected:
  std::unique_ptr<TestDatabase> db_;

 private slots:
  void init();
  void cleanup();
};

/// The number of rows in `table`; -1 when the query fails.
qint64 countRows(StoreConnection &c, const QString &table);

}  // namespace cairn::test
