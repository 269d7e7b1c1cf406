// `cairn sim --gamebots PORT --world FILE --robots FILE` as a user runs it: bad arguments
// and a broken world file end with a message naming the problem; a good run serves the
// Gamebots protocol — a client spawns a robot with INIT and gets STA and SEN — and stops
// cleanly on SIGTERM. A client that never reads is held to its output cap by the process
// itself, not only by a Server a test builds.
#include <QtTest>

#include <QProcess>
#include <QTcpSocket>

#include <csignal>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace {
const QString kCairn = QStringLiteral(CAIRN_BIN_DIR "/cairn");
const QString kOffice = QStringLiteral(CAIRN_SOURCE_DIR "/resources/maps/office.xml");
const QString kRobots = QStringLiteral(CAIRN_SOURCE_DIR "/resources/sim/gamebots-robots.json");

struct Run {
  int code = -1;
  QString err;
};
Run run(const QStringList &args) {
  QProcess p;
  p.start(kCairn, QStringList{"sim"} + args);
  p.waitForFinished(20000);
  return {p.exitCode(), QString::fromUtf8(p.readAllStandardError())};
}

/// Starts `cairn sim` with `args` and returns the port it serves ("serving on port N"), 0 on failure.
int startSim(QProcess &p, const QStringList &args, QString &err) {
  p.start(kCairn, QStringList{"sim"} + args);
  if (!p.waitForStarted(5000)) return 0;
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < 15000) {
    p.waitForReadyRead(200);
    err += QString::fromUtf8(p.readAllStandardError());
    const auto m = QRegularExpression("serving on port (\\d+)").match(err);
    if (m.hasMatch()) return m.captured(1).toInt();
  }
  return 0;
}
}  // namespace

class TestCliSim : public QObject {
  Q_OBJECT
 private slots:
  void badArgumentsAndWorldsNameTheProblem() {
    Run r = run({"--world", kOffice});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("--gamebots PORT is required"), qPrintable(r.err));
    r = run({"--gamebots", "70000", "--world", kOffice});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("not a TCP port"), qPrintable(r.err));
    QTemporaryDir dir;
    const QString broken = dir.filePath("broken.xml");
    QFile f(broken);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("<MAPINFO><GRID cols=\"3\"");
    f.close();
    r = run({"--gamebots", "0", "--world", broken});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains("broken.xml"), qPrintable(r.err));
    const QString badRobots = dir.filePath("robots.json");
    QFile g(badRobots);
    QVERIFY(g.open(QIODevice::WriteOnly));
    g.write("{\"robots\": [ {\"class\": \"X\", \"top_speed\": \"fast\"} ]}");
    g.close();
    r = run({"--gamebots", "0", "--world", kOffice, "--robots", badRobots});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains("robots[0].top_speed"), qPrintable(r.err));
  }

  void servesGamebotsUntilTerminated() {
    QProcess p;
    QString err;
    const int port = startSim(p, {"--gamebots", "0", "--world", kOffice, "--robots", kRobots, "--duration", "60"}, err);
    QVERIFY2(port > 0, qPrintable(err));
    QElapsedTimer t;
    QTcpSocket socket;
    socket.connectToHost(QHostAddress::LocalHost, static_cast<quint16>(port));
    QVERIFY(socket.waitForConnected(3000));
    socket.write("INIT {ClassName USARBot.P2DX} {Name Beta} {Location 3.0,6.0,0.0} {Rotation 0,0,0}\r\n");
    socket.write("DRIVE {Left 2} {Right 2}\r\n");
    QByteArray in;
    t.restart();
    while (t.elapsed() < 8000 &&
           !(in.contains("STA {Type GroundVehicle}") && in.contains("{Type Odometry}") && in.contains("{Type Sonar}")))
      if (socket.waitForReadyRead(200)) in += socket.readAll();
    QVERIFY2(in.contains("STA {Type GroundVehicle}"), in.left(400).constData());
    QVERIFY(in.contains("{Type Odometry}"));
    QVERIFY(in.contains("{Type Sonar}"));
    QVERIFY2(!in.contains("{Type RangeScanner}"), "the P2DX class of the robots file has no laser");
    socket.write("BOGUS {x}\r\n");
    t.restart();
    while (t.elapsed() < 3000 && !in.contains("ERR"))
      if (socket.waitForReadyRead(200)) in += socket.readAll();
    QVERIFY(in.contains("ERR {Command BOGUS} {Message unknown command 'BOGUS'"));
    socket.disconnectFromHost();
    ::kill(static_cast<pid_t>(p.processId()), SIGTERM);
    QVERIFY(p.waitForFinished(5000));
    QCOMPARE(p.exitStatus(), QProcess::NormalExit);
    QCOMPARE(p.exitCode(), 0);
    err += QString::fromUtf8(p.readAllStandardError());
    QVERIFY2(err.contains("spawned USARBot.P2DX 'Beta'"), qPrintable(err));
  }

  void aClientThatDoesNotReadIsCappedInTheProcess() {
    // Issue 20, measured on the process: ten clients that INIT and never read grew it by
    // their data rate (54 to 170 MB in 90 s at --speed 4) while test_gamebots' own Server
    // stayed flat: the cairn binary held a ServerOptions of another layout (an object file
    // built against an older server.h), so its cap was a stray number and nothing was ever
    // dropped. Here the binary a user runs must state a sane cap and keep to it.
    QProcess p;
    QString err;
    const int port = startSim(p, {"--gamebots", "0", "--world", kOffice, "--speed", "4", "--duration", "60"}, err);
    QVERIFY2(port > 0, qPrintable(err));
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    QVERIFY(fd >= 0);
    const int small = 4096;  // the kernel holds little: the rest waits in the server
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<quint16>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    QCOMPARE(::connect(fd, reinterpret_cast<const sockaddr *>(&addr), sizeof addr), 0);
    const std::string init = "INIT {ClassName USARBot.P2AT} {Name Mute} {Location 3,6,0}\r\n";
    QCOMPARE(::write(fd, init.data(), init.size()), ssize_t(init.size()));
    // "spawned … 'Mute' at (…), output cap N bytes": the derived cap, five seconds of the
    // P2AT's lines at four times real time (a few hundred KiB), not a stray number.
    QElapsedTimer t;
    t.start();
    const QRegularExpression capLine("spawned USARBot.P2AT 'Mute' .*output cap (\\d+) bytes");
    while (!capLine.match(err).hasMatch() && t.elapsed() < 10000) {
      p.waitForReadyRead(200);
      err += QString::fromUtf8(p.readAllStandardError());
    }
    const auto m = capLine.match(err);
    QVERIFY2(m.hasMatch(), qPrintable(err));
    const qulonglong cap = m.captured(1).toULongLong();
    QVERIFY2(cap >= 64 * 1024 && cap <= 4 * 1024 * 1024, qPrintable(m.captured(0)));
    // Past the cap (about five wall seconds of output) the oldest sensor lines go.
    const QString dropping = "client 'Mute' does not read: dropping its oldest sensor messages";
    while (!err.contains(dropping) && t.elapsed() < 30000) {
      p.waitForReadyRead(200);
      err += QString::fromUtf8(p.readAllStandardError());
    }
    QVERIFY2(err.contains(dropping), qPrintable(err.right(2000)));
    ::close(fd);
    ::kill(static_cast<pid_t>(p.processId()), SIGTERM);
    QVERIFY(p.waitForFinished(5000));
    QCOMPARE(p.exitCode(), 0);
  }
};

QTEST_GUILESS_MAIN(TestCliSim)
#include "test_cli_sim.moc"
