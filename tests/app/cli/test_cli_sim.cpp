// `cairn sim --gamebots PORT --world FILE --robots FILE` as a user runs it: bad arguments
// and a broken world file end with a message naming the problem; a good run serves the
// Gamebots protocol — a client spawns a robot with INIT and gets STA and SEN — and stops
// cleanly on SIGTERM.
#include <QtTest>

#include <QProcess>
#include <QTcpSocket>

#include <csignal>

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
    p.start(kCairn, {"sim", "--gamebots", "0", "--world", kOffice, "--robots", kRobots, "--duration", "60"});
    QVERIFY(p.waitForStarted(5000));
    // The port it took: "gamebots: serving on port N (…)".
    QString err;
    int port = 0;
    QElapsedTimer t;
    t.start();
    while (port == 0 && t.elapsed() < 15000) {
      p.waitForReadyRead(200);
      err += QString::fromUtf8(p.readAllStandardError());
      const auto m = QRegularExpression("serving on port (\\d+)").match(err);
      if (m.hasMatch()) port = m.captured(1).toInt();
    }
    QVERIFY2(port > 0, qPrintable(err));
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
};

QTEST_GUILESS_MAIN(TestCliSim)
#include "test_cli_sim.moc"
