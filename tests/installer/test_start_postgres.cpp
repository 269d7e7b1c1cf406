// installer/start-postgres.sh --listen (issue 17): the central database reachable from
// other machines with a password, and only with it. A real cluster listens on 127.0.0.2 —
// a loopback address outside initdb's trusted 127.0.0.1/32, so it is authenticated as a
// LAN address is. Cairn's StoreConnection logs in as the role "cairn" with the pgpass
// file the script wrote and creates its schema; a wrong password and none at all are
// refused with the server's reason; a second start keeps the password. Skipped where no
// server can run (not root, no PostgreSQL binaries).

#include "store/schema.h"
#include "store/store_connection.h"

#include <QFile>
#include <QProcess>
#include <QTcpServer>
#include <QTemporaryDir>
#include <QtTest>

#include <unistd.h>

using namespace cairn;

namespace {

const QString kScript = QStringLiteral(CAIRN_SOURCE_DIR "/installer/start-postgres.sh");
const QString kCluster = QStringLiteral(CAIRN_SOURCE_DIR "/installer/postgres-cluster.sh");

struct Run {
  int exitCode = -1;
  QString out, err;
};

Run runScript(const QStringList &args) {
  QProcess p;
  p.start(QStringLiteral("sh"), QStringList{kScript} + args);
  Run r;
  if (!p.waitForFinished(120000)) {
    p.kill();
    r.err = QStringLiteral("start-postgres.sh did not finish");
    return r;
  }
  r.exitCode = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  r.out = QString::fromUtf8(p.readAllStandardOutput()).trimmed();
  r.err = QString::fromUtf8(p.readAllStandardError()).trimmed();
  return r;
}

quint16 sparePort() {
  QTcpServer s;
  return s.listen(QHostAddress::LocalHost, 0) ? s.serverPort() : 0;
}

}  // namespace

class TestStartPostgres : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString dir_;
  quint16 port_ = 0;

 private slots:
  void initTestCase() {
    if (geteuid() != 0) QSKIP("the cluster runs as the postgres user, which needs root here");
    if (!QFile::exists(QStringLiteral("/usr/lib/postgresql/15/bin/initdb"))) QSKIP("no PostgreSQL 15 binaries");
    QVERIFY(tmp_.isValid());
    // The server runs as postgres, which must reach the folder through its parent.
    QVERIFY(QFile::setPermissions(tmp_.path(), QFile::ReadOwner | QFile::WriteOwner | QFile::ExeOwner | QFile::ReadGroup |
                                                   QFile::ExeGroup | QFile::ReadOther | QFile::ExeOther));
    dir_ = tmp_.filePath(QStringLiteral("central db"));  // a space: the script quotes its folder
    port_ = sparePort();
    QVERIFY(port_ != 0);
  }

  void cleanupTestCase() {
    if (dir_.isEmpty()) return;
    QProcess::execute(QStringLiteral("sh"),
                      {QStringLiteral("-c"), QStringLiteral(". \"$0\"; pg_stop \"$1/data\""), kCluster, dir_});
  }

  void listensWithAPasswordOnly() {
    const Run first = runScript({dir_, QString::number(port_), QStringLiteral("--listen"), QStringLiteral("127.0.0.2")});
    QVERIFY2(first.exitCode == 0, qPrintable(first.err));
    const QString uri = QStringLiteral("postgresql://cairn@127.0.0.2:%1/cairn").arg(port_);
    QCOMPARE(first.out, uri);
    QVERIFY2(first.err.contains(QLatin1String("PGPASSFILE")), qPrintable(first.err));
    const QString pgpass = dir_ + QStringLiteral("/pgpass");
    QFile file(pgpass);
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QString line = QString::fromUtf8(file.readAll()).trimmed();
    QCOMPARE(file.permissions() & (QFile::ReadGroup | QFile::ReadOther | QFile::WriteGroup | QFile::WriteOther),
             QFile::Permissions());
    const QStringList fields = line.split(QLatin1Char(':'));
    QCOMPARE(fields.size(), 5);
    QCOMPARE(fields[4].size(), 24);

    const auto settings = StoreSettings::fromUri(uri);
    QVERIFY(settings);
    // No password anywhere: refused.
    qputenv("PGPASSFILE", QByteArray("/nonexistent/pgpass"));
    {
      StoreConnection none(*settings);
      const QString error = none.open();
      QVERIFY2(error.contains(QLatin1String("password")), qPrintable(error));
    }
    // A wrong one: refused, and the message names no password.
    {
      StoreSettings wrong = *settings;
      wrong.password = QStringLiteral("not-the-password");
      StoreConnection c(wrong);
      const QString error = c.open();
      QVERIFY2(error.contains(QLatin1String("password authentication failed")), qPrintable(error));
      QVERIFY(!error.contains(wrong.password));
    }
    // The pgpass file the script wrote: in, and the schema is made as the role cairn.
    qputenv("PGPASSFILE", QFile::encodeName(pgpass));
    {
      StoreConnection c(*settings);
      QCOMPARE(c.open(), QString());
      QCOMPARE(Schema::openAndMigrate(c), QString());
      SchemaState state;
      QCOMPARE(Schema::inspect(c, &state), QString());
      QVERIFY(state.version > 0);
    }
    // Started again while it runs: the same URI and password.
    const Run again = runScript({dir_, QStringLiteral("--listen"), QStringLiteral("127.0.0.2")});
    QVERIFY2(again.exitCode == 0, qPrintable(again.err));
    QCOMPARE(again.out, uri);
    QVERIFY(file.seek(0));
    QCOMPARE(QString::fromUtf8(file.readAll()).trimmed(), line);
    // … and not silently on other addresses than it listens on.
    const Run other = runScript({dir_, QStringLiteral("--listen"), QStringLiteral("127.0.0.3")});
    QCOMPARE(other.exitCode, 1);
    QVERIFY2(other.err.contains(QLatin1String("runs already")), qPrintable(other.err));
  }
};

QTEST_GUILESS_MAIN(TestStartPostgres)
#include "test_start_postgres.moc"
