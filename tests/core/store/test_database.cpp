#include "core/store/test_database.h"

#include "store/store_connection.h"

#include <QAtomicInteger>
#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QSqlQuery>
#include <QTest>

namespace cairn::test {

namespace {
QAtomicInteger<int> databaseCounter;
}

void DatabaseTest::init() {
  QString skip;
  db_ = TestDatabase::create(&skip);
  if (!db_) QSKIP(qPrintable(skip));
}

void DatabaseTest::cleanup() { db_.reset(); }

qint64 countRows(StoreConnection &c, const QString &table) {
  QSqlQuery q(c.database());
  if (!q.exec(QStringLiteral("SELECT COUNT(*) FROM %1").arg(table)) || !q.next()) return -1;
  return q.value(0).toLongLong();
}

bool postgresRequested() { return qEnvironmentVariable("CAIRN_TEST_STORE_ENGINE") == QLatin1String("postgres"); }

std::unique_ptr<TestDatabase> TestDatabase::create(QString *skipReason) {
  auto db = std::unique_ptr<TestDatabase>(new TestDatabase);
  if (!postgresRequested()) {
    db->dir_ = std::make_unique<QTemporaryDir>();
    db->settings_ = StoreSettings::sqliteFile(db->dir_->filePath(QStringLiteral("cairn.db")));
    return db;
  }
  const QString dir = qEnvironmentVariable("CAIRN_TEST_PG_DIR");
  if (dir.isEmpty()) {
    *skipReason = QStringLiteral("CAIRN_TEST_PG_DIR is not set: run through ctest, which starts the server");
    return nullptr;
  }
  QFile reason(QDir(dir).filePath(QStringLiteral("skip_reason")));
  if (reason.open(QIODevice::ReadOnly)) {
    *skipReason = QStringLiteral("PostgreSQL not available: %1").arg(QString::fromUtf8(reason.readAll()).trimmed());
    return nullptr;
  }
  QFile portFile(QDir(dir).filePath(QStringLiteral("port")));
  if (!portFile.open(QIODevice::ReadOnly)) {
    *skipReason = QStringLiteral("no PostgreSQL server: %1 is missing (did the store_postgres_start fixture run?)")
                      .arg(portFile.fileName());
    return nullptr;
  }
  db->admin_.engine = StoreEngine::Postgres;
  db->admin_.port = QString::fromUtf8(portFile.readAll()).trimmed().toInt();
  db->admin_.database = QStringLiteral("postgres");
  db->settings_ = db->admin_;
  db->settings_.database = QStringLiteral("cairn_test_%1_%2").arg(QCoreApplication::applicationPid()).arg(++databaseCounter);
  if (QString error = db->adminExec(QStringLiteral("CREATE DATABASE %1").arg(db->settings_.database)); !error.isEmpty()) {
    *skipReason = QStringLiteral("cannot create a test database: %1").arg(error);
    return nullptr;
  }
  return db;
}

QString TestDatabase::adminExec(const QString &sql) {
  StoreConnection admin(admin_);
  if (QString error = admin.open(); !error.isEmpty()) return error;
  return admin.exec(sql);
}

TestDatabase::~TestDatabase() {
  if (isPostgres()) adminExec(QStringLiteral("DROP DATABASE IF EXISTS %1 WITH (FORCE)").arg(settings_.database));
}

}  // namespace cairn::test
