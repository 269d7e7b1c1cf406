// A PostgreSQL server that goes away in the middle of a recording and comes back (issue 20's
// fault injection). The test runs a server of its own with the store tests' fixture script
// (postgres_fixture.sh start/halt/resume/stop): halting the shared fixture's server would
// break the tests running beside it. A live session records compass reports at 100 Hz
// through the real SessionRecorder and ReportWriter while the server is halted and resumed:
// every row the writer acknowledged is in the database afterwards, the rows queued during
// the outage are written after it, a robot first heard during the outage is counted as not
// recorded, and rows that never found the server again are counted as lost at the stop.
// A proxy between the writer and the server loses a COMMIT's reply (the server committed)
// or the COMMIT itself (it did not): either way every row is in the database exactly once.
#include "support/report_builder.h"
#include "protocol/layout_loader.h"
#include "recording/session_recorder.h"
#include "store/report_writer.h"
#include "store/schema.h"
#include "store/store_connection.h"

#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QProcess>
#include <QSignalSpy>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <string_view>
#include <thread>
#include <vector>

using namespace cairn;

namespace {
/// A TCP proxy on loopback to a PostgreSQL server that, once armed, loses the next COMMIT
/// of a client: its reply (forwarded, the server commits, the reply is discarded) or the
/// request itself (never forwarded, the server rolls back); then it closes that client's
/// connection, as a network that fails at that moment would.
class CommitLosingProxy {
 public:
  enum class Lose { Nothing, Reply, Request };
  explicit CommitLosingProxy(int serverPort) : serverPort_(serverPort) {
    listen_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a = loopback(0);
    socklen_t len = sizeof a;
    if (::bind(listen_, reinterpret_cast<sockaddr *>(&a), sizeof a) == 0 && ::listen(listen_, 8) == 0 &&
        ::getsockname(listen_, reinterpret_cast<sockaddr *>(&a), &len) == 0)
      port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { run(); });
  }
  ~CommitLosingProxy() {
    stop_ = true;
    thread_.join();
    for (const Pair &p : pairs_) closePair(p);
    ::close(listen_);
  }
  int port() const { return port_; }
  void loseNextCommit(Lose what) { lose_ = what; }
  int commitsLost() const { return lost_; }

 private:
  struct Pair {
    int client, server;
  };
  static sockaddr_in loopback(int port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return a;
  }
  static bool writeAll(int fd, const char *data, std::size_t size) {
    while (size > 0) {
      const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
      if (n <= 0) return false;
      data += n;
      size -= static_cast<std::size_t>(n);
    }
    return true;
  }
  static void closePair(const Pair &p) {
    ::close(p.client);
    ::close(p.server);
  }
  // The simple-query message libpq sends for QSqlDatabase::commit(): 'Q', length 11, "COMMIT".
  static constexpr std::string_view kCommit{
      "Q\0\0\0\x0b"
      "COMMIT\0",
      12};

  /// Client bytes for the server; false when the pair is to be closed.
  bool fromClient(const Pair &p, std::string_view bytes) {
    const std::size_t at = bytes.find(kCommit);
    const Lose lose = lose_;
    if (lose == Lose::Nothing || at == std::string_view::npos) return writeAll(p.server, bytes.data(), bytes.size());
    if (lose == Lose::Request) {
      writeAll(p.server, bytes.data(), at);  // what came before the COMMIT
    } else {
      writeAll(p.server, bytes.data(), bytes.size());
      pollfd reply{p.server, POLLIN, 0};  // the server's answer is the sign that it committed
      char sink[4096];
      if (::poll(&reply, 1, 5000) > 0) (void)::recv(p.server, sink, sizeof sink, 0);
    }
    lose_ = Lose::Nothing;
    ++lost_;
    return false;
  }

  void run() {
    char buffer[65536];
    while (!stop_) {
      std::vector<pollfd> fds{{listen_, POLLIN, 0}};
      for (const Pair &p : pairs_) {
        fds.push_back({p.client, POLLIN, 0});
        fds.push_back({p.server, POLLIN, 0});
      }
      if (::poll(fds.data(), fds.size(), 50) <= 0) continue;
      std::vector<Pair> kept;
      if (fds[0].revents & POLLIN) {
        const int client = ::accept(listen_, nullptr, nullptr);
        const int server = ::socket(AF_INET, SOCK_STREAM, 0);
        const sockaddr_in a = loopback(serverPort_);
        if (client >= 0 && ::connect(server, reinterpret_cast<const sockaddr *>(&a), sizeof a) == 0) {
          kept.push_back({client, server});
        } else {
          if (client >= 0) ::close(client);
          ::close(server);
        }
      }
      for (std::size_t i = 0; i + 1 < fds.size(); i += 2) {
        const Pair p = pairs_[i / 2];
        bool open = true;
        if (fds[i + 1].revents & (POLLIN | POLLHUP | POLLERR)) {
          const ssize_t n = ::recv(p.client, buffer, sizeof buffer, 0);
          open = n > 0 && fromClient(p, std::string_view(buffer, static_cast<std::size_t>(n)));
        }
        if (open && (fds[i + 2].revents & (POLLIN | POLLHUP | POLLERR))) {
          const ssize_t n = ::recv(p.server, buffer, sizeof buffer, 0);
          open = n > 0 && writeAll(p.client, buffer, static_cast<std::size_t>(n));
        }
        if (open)
          kept.push_back(p);
        else
          closePair(p);
      }
      pairs_ = std::move(kept);
    }
  }

  const int serverPort_;
  int listen_ = -1;
  int port_ = 0;
  std::vector<Pair> pairs_;  // the proxy thread's only
  std::atomic<Lose> lose_{Lose::Nothing};
  std::atomic<int> lost_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

const QString kFixture = QStringLiteral(CAIRN_SOURCE_DIR "/tests/core/store/postgres_fixture.sh");

qint64 scalar(StoreConnection &c, const QString &sql) {
  QSqlQuery q(c.database());
  if (!q.exec(sql) || !q.next()) return -1;
  return q.value(0).toLongLong();
}
}  // namespace

class TestStoreServerOutage : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  StoreSettings admin_, settings_;
  ProtocolLayoutPtr layout_ = builtinRobotLayout();
  int databases_ = 0;
  bool halted_ = false;

  QString fixture(const QString &command) {
    if (command == QLatin1String("halt")) halted_ = true;
    if (command == QLatin1String("resume")) halted_ = false;
    QProcess p;
    p.start(QStringLiteral("sh"), {kFixture, command, dir_.path()});
    if (!p.waitForFinished(60000)) return QStringLiteral("%1 did not finish").arg(command);
    if (p.exitCode() != 0)
      return QStringLiteral("%1 failed: %2%3")
          .arg(command, QString::fromUtf8(p.readAllStandardOutput()), QString::fromUtf8(p.readAllStandardError()));
    return {};
  }
  /// A fresh, migrated database on the test's server.
  QString freshDatabase() {
    settings_ = admin_;
    settings_.database = QStringLiteral("cairn_outage_%1").arg(++databases_);
    StoreConnection admin(admin_);
    if (QString error = admin.open(); !error.isEmpty()) return error;
    if (QString error = admin.exec(QStringLiteral("CREATE DATABASE %1").arg(settings_.database)); !error.isEmpty()) return error;
    StoreConnection c(settings_);
    return Schema::openAndMigrate(c);
  }
  /// A live session on the test's database: a writer retrying fast, the recorder, and a
  /// robot reporting its compass at 100 Hz, each report's time unique (t0 + n ms).
  struct Recording {
    static ReportWriterOptions writerOptions() {
      ReportWriterOptions o;
      o.flushIntervalMs = 50;
      o.retryMinMs = 50;
      o.retryMaxMs = 300;
      return o;
    }
    Recording(const StoreSettings &settings, const ProtocolLayoutPtr &layout)
        : writer(settings, writerOptions()), recorder(settings, &writer) {
      QObject::connect(&feed, &QTimer::timeout, [this, layout] {
        recorder.recordReport(testing::makeReport(layout, robot, "CompassData", testing::compassData(sent % 360), t0 + sent));
        ++sent;
      });
    }
    /// Starts writer, session and reports; empty, or what failed.
    QString start() {
      if (QString error = writer.start(); !error.isEmpty()) return error;
      if (QString error = recorder.begin(QStringLiteral("outage")); !error.isEmpty()) return error;
      feed.start(10);
      return {};
    }
    ReportWriter writer;
    SessionRecorder recorder;
    QTimer feed;
    const qint64 t0 = QDateTime::currentMSecsSinceEpoch();
    int sent = 0;
    uint8_t robot = 3;
  };

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    QCOMPARE(fixture(QStringLiteral("start")), QString());
    if (QFile reason(QDir(dir_.path()).filePath(QStringLiteral("skip_reason"))); reason.open(QIODevice::ReadOnly))
      QSKIP(qPrintable(QStringLiteral("PostgreSQL not available: %1").arg(QString::fromUtf8(reason.readAll()).trimmed())));
    QFile port(QDir(dir_.path()).filePath(QStringLiteral("port")));
    QVERIFY(port.open(QIODevice::ReadOnly));
    admin_.engine = StoreEngine::Postgres;
    admin_.port = QString::fromUtf8(port.readAll()).trimmed().toInt();
    admin_.database = QStringLiteral("postgres");
  }
  void cleanup() {  // a test that failed while the server was away leaves it running for the next
    if (halted_) QCOMPARE(fixture(QStringLiteral("resume")), QString());
  }
  void cleanupTestCase() { fixture(QStringLiteral("stop")); }

  void aServerThatComesBackGetsEveryRowAcknowledgedAndQueued() {
    QCOMPARE(freshDatabase(), QString());
    Recording live(settings_, layout_);
    ReportWriter &writer = live.writer;
    SessionRecorder &recorder = live.recorder;
    QSignalSpy failed(&writer, &ReportWriter::writeFailed);
    QSignalSpy recovered(&writer, &ReportWriter::recovered);
    QSignalSpy recordingErrors(&recorder, &SessionRecorder::recordingError);
    QCOMPARE(live.start(), QString());
    const int &sent = live.sent;
    const qint64 t0 = live.t0;
    QTRY_VERIFY_WITH_TIMEOUT(writer.statistics().writtenRows >= 50, 5000);

    QCOMPARE(fixture(QStringLiteral("halt")), QString());
    const quint64 acknowledgedBefore = writer.statistics().writtenRows;
    const int sentBefore = sent;
    QTRY_VERIFY_WITH_TIMEOUT(failed.count() >= 1, 10000);
    QVERIFY2(failed.first().at(0).toString().contains(QLatin1String("kept in memory")),
             qPrintable(failed.first().at(0).toString()));
    QTest::qWait(1000);  // a second of reports queues up while the server is away
    // A robot first heard now cannot be put into the catalog: counted, not written robot-less.
    live.robot = 4;
    QTest::qWait(100);
    live.robot = 3;
    const quint64 unrecorded = recorder.statistics().unrecordedRows;
    QVERIFY(unrecorded >= 1);
    QVERIFY(recordingErrors.count() >= 1);
    const WriterStatistics during = writer.statistics();
    QVERIFY(during.queuedRows + during.inFlightRows > 0);
    QCOMPARE(during.writtenRows, acknowledgedBefore);

    QCOMPARE(fixture(QStringLiteral("resume")), QString());
    QTRY_VERIFY_WITH_TIMEOUT(recovered.count() >= 1, 15000);
    // A robot first heard after the server came back is recorded: the catalog reconnects.
    QTest::qWait(1100);
    live.robot = 5;
    QTest::qWait(200);
    live.feed.stop();
    QVERIFY(writer.flush(10000));
    QCOMPARE(recorder.end(), QString());
    const WriterStatistics s = writer.stop();
    qInfo("%d reports (%d before the halt), %llu rows written, %llu not recorded (robot 4), %llu failed attempts", sent,
          sentBefore, s.writtenRows, unrecorded, s.failedAttempts);

    QCOMPARE(s.lostRows, quint64(0));
    QCOMPARE(s.rejectedRows, quint64(0));
    QCOMPARE(s.writtenRows, s.acceptedRows);
    QCOMPARE(s.acceptedRows + recorder.statistics().unrecordedRows, quint64(sent));
    StoreConnection check(settings_);
    QCOMPARE(check.open(), QString());
    // Every row written is there, once: the acknowledged ones from before the outage, the
    // ones queued during it, and robot 5's from after it.
    QCOMPARE(scalar(check, QStringLiteral("SELECT COUNT(*) FROM compass")), qint64(s.writtenRows));
    QCOMPARE(scalar(check, QStringLiteral("SELECT COUNT(DISTINCT time_s) FROM compass")), qint64(s.writtenRows));
    QCOMPARE(scalar(check,
                    QStringLiteral("SELECT COUNT(*) FROM compass WHERE time_s < %1").arg((t0 + sentBefore) / 1000.0, 0, 'f', 3)),
             qint64(sentBefore));
    QVERIFY(scalar(check, QStringLiteral(
                              "SELECT COUNT(*) FROM compass c JOIN robots r ON r.id = c.robot_id WHERE r.network_id = 5")) > 0);
    QCOMPARE(scalar(check, QStringLiteral("SELECT COUNT(*) FROM robots WHERE network_id = 4")), qint64(0));
    QCOMPARE(scalar(check, QStringLiteral("SELECT COUNT(*) FROM sessions WHERE ended_at_s IS NOT NULL")), qint64(1));
  }

  // A COMMIT's reply lost after the server committed, then a COMMIT lost before it did: the
  // writer reads its commit ledger after reconnecting, so the first batch is not written
  // again and the second is.
  void aLostCommitOrItsLostReplyWritesEveryRowOnce() {
    QCOMPARE(freshDatabase(), QString());
    StoreConnection direct(settings_);
    QCOMPARE(direct.open(), QString());
    QSqlQuery q(direct.database());
    QVERIFY(q.exec(QStringLiteral("INSERT INTO sessions (name, source, started_at_s) VALUES ('lost reply', 'test', 0) "
                                  "RETURNING id")) &&
            q.next());
    const qint64 session = q.value(0).toLongLong();
    CommitLosingProxy proxy(settings_.port);
    QVERIFY(proxy.port() > 0);
    StoreSettings viaProxy = settings_;
    viaProxy.port = proxy.port();
    ReportWriter writer(viaProxy, Recording::writerOptions());
    QSignalSpy failed(&writer, &ReportWriter::writeFailed);
    QSignalSpy recovered(&writer, &ReportWriter::recovered);
    QCOMPARE(writer.start(), QString());
    int next = 0;
    auto submit = [&](int rows) {
      ReportBatch b;
      for (int i = 0; i < rows; ++i, ++next)
        b.rawPackets.push_back({session, QStringLiteral("proxy"), next * 0.01, false, 3, 9, QByteArray(8, '\x23')});
      return writer.submit(std::move(b));
    };
    QVERIFY(submit(100));
    QVERIFY(writer.flush(5000));

    proxy.loseNextCommit(CommitLosingProxy::Lose::Reply);
    QVERIFY(submit(100));
    QTRY_COMPARE_WITH_TIMEOUT(proxy.commitsLost(), 1, 5000);
    QTRY_COMPARE_WITH_TIMEOUT(writer.statistics().writtenRows, quint64(200), 10000);
    QVERIFY(writer.flush(5000));
    QCOMPARE(scalar(direct, QStringLiteral("SELECT COUNT(*) FROM raw_packets")), qint64(200));
    QCOMPARE(writer.statistics().commitsConfirmedByLedger, quint64(1));
    QTRY_COMPARE_WITH_TIMEOUT(recovered.count(), 1, 5000);  // with nothing else to write, too
    QVERIFY(failed.count() >= 1);
    QVERIFY2(failed.last().at(0).toString().contains(QLatin1String("commit ledger")), qPrintable(failed.last().at(0).toString()));

    proxy.loseNextCommit(CommitLosingProxy::Lose::Request);
    QVERIFY(submit(100));
    QTRY_COMPARE_WITH_TIMEOUT(proxy.commitsLost(), 2, 5000);
    QTRY_COMPARE_WITH_TIMEOUT(writer.statistics().writtenRows, quint64(300), 10000);
    QVERIFY(writer.flush(5000));
    const WriterStatistics s = writer.stop();
    QCOMPARE(s.commitsConfirmedByLedger, quint64(1));  // the second was rolled back and written again
    QCOMPARE(s.lostRows, quint64(0));
    QVERIFY(s.failedAttempts >= 2);
    QCOMPARE(scalar(direct, QStringLiteral("SELECT COUNT(*) FROM raw_packets")), qint64(300));
    QCOMPARE(scalar(direct, QStringLiteral("SELECT COUNT(DISTINCT time_s) FROM raw_packets")), qint64(300));
    QCOMPARE(scalar(direct, QStringLiteral("SELECT COUNT(*) FROM writer_commits")), qint64(1));
  }

  // The server does not come back before the recording stops: what the writer still held
  // is counted as lost; what it had acknowledged is in the database when the server is back.
  void rowsThatNeverFoundTheServerAgainAreCountedAsLost() {
    QCOMPARE(freshDatabase(), QString());
    Recording live(settings_, layout_);
    ReportWriter &writer = live.writer;
    QSignalSpy failed(&writer, &ReportWriter::writeFailed);
    QSignalSpy recordingErrors(&live.recorder, &SessionRecorder::recordingError);
    QCOMPARE(live.start(), QString());
    QTRY_VERIFY_WITH_TIMEOUT(writer.statistics().writtenRows >= 50, 5000);
    QCOMPARE(fixture(QStringLiteral("halt")), QString());
    QTRY_VERIFY_WITH_TIMEOUT(failed.count() >= 1, 10000);
    QTest::qWait(500);
    live.feed.stop();
    QVERIFY(!writer.flush(300));
    QVERIFY(!live.recorder.end().isEmpty());  // the session's end could not be recorded, and says so
    QVERIFY(recordingErrors.count() >= 1);
    const WriterStatistics s = writer.stop();
    QVERIFY(s.lostRows > 0);
    QCOMPARE(s.writtenRows + s.lostRows, s.acceptedRows);
    QCOMPARE(s.acceptedRows, quint64(live.sent));
    QCOMPARE(s.queuedRows + s.inFlightRows, std::size_t{0});

    QCOMPARE(fixture(QStringLiteral("resume")), QString());
    StoreConnection check(settings_);
    QTRY_COMPARE_WITH_TIMEOUT(check.open(), QString(), 10000);
    QCOMPARE(scalar(check, QStringLiteral("SELECT COUNT(*) FROM compass")), qint64(s.writtenRows));
  }
};

QTEST_GUILESS_MAIN(TestStoreServerOutage)
#include "test_store_server_outage.moc"
