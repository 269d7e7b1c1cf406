// The real cairn-robot process: bytes over its pty (boot-up report, a command answered,
// a console that closes and reopens the link, restart with the EEPROM kept), its TCP
// transport, its command line, and a clean exit on SIGTERM.
#include <QElapsedTimer>
#include <QProcess>
#include <QNetworkDatagram>
#include <QTcpSocket>
#include <QUdpSocket>
#include <QTemporaryDir>
#include <QtTest>

#include <chrono>
#include <functional>
#include <csignal>
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include "cr_frame.h"

namespace {
const QString robotBinary = QStringLiteral(CAIRN_BIN_DIR "/cairn-robot");

struct Frame {
  uint8_t dst, src, type;
  QByteArray payload;
};

// Collects report frames from a stream of bytes with the firmware's own framer.
struct Reader {
  cr_framer framer;
  std::vector<Frame> frames;
  Reader() {
    cr_framer_init(&framer, CR_HEADER_REPORT, 0);
    framer.accept_all = 1;
  }
  void feed(const char *bytes, size_t n) {
    cr_framer_feed(
        &framer, reinterpret_cast<const uint8_t *>(bytes), n,
        [](void *ctx, const cr_packet *p) {
          static_cast<Reader *>(ctx)->frames.push_back(
              Frame{p->dst, p->src, p->type, QByteArray(reinterpret_cast<const char *>(p->payload), p->payload_length)});
        },
        this);
  }
  const Frame *find(uint8_t type) const {
    for (const auto &f : frames)
      if (f.type == type) return &f;
    return nullptr;
  }
};

QByteArray command(uint8_t dst, uint8_t type, std::initializer_list<uint8_t> payload) {
  std::vector<uint8_t> p(payload);
  uint8_t out[CR_MAX_FRAME];
  const uint16_t n = cr_frame_build(out, CR_HEADER_COMMAND, dst, 254, type, p.data(), uint16_t(p.size()));
  return QByteArray(reinterpret_cast<const char *>(out), n);
}

int openSlave(const QString &path) {
  const int fd = ::open(path.toLocal8Bit().constData(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd >= 0) {
    termios tio;
    tcgetattr(fd, &tio);
    cfmakeraw(&tio);
    tcsetattr(fd, TCSANOW, &tio);  // TCSANOW: TCSAFLUSH would discard the waiting boot-up report
  }
  return fd;
}

// Reads from fd until pred holds or the time runs out.
template <typename Pred>
bool readUntil(int fd, Reader &reader, Pred pred, int timeoutMs = 3000) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
  char buffer[4096];
  while (!pred()) {
    const int left = int(std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()).count());
    if (left <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, left) > 0) {
      const ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n > 0) reader.feed(buffer, size_t(n));
    }
  }
  return true;
}

struct Robot {
  QProcess process;
  QString pty;
  bool start(const QStringList &args) {
    process.setProgram(robotBinary);
    process.setArguments(args);
    process.start();
    if (!process.waitForStarted(5000)) return false;
    if (!args.contains("--pty")) return true;
    if (!process.waitForReadyRead(5000)) return false;
    const QString line = QString::fromLocal8Bit(process.readLine()).trimmed();
    if (!line.startsWith("PTY /dev/")) return false;
    pty = line.mid(4);
    return true;
  }
  bool stop() {
    ::kill(pid_t(process.processId()), SIGTERM);
    return process.waitForFinished(5000) && process.exitStatus() == QProcess::NormalExit && process.exitCode() == 0;
  }
  ~Robot() {
    if (process.state() != QProcess::NotRunning) {
      process.kill();
      process.waitForFinished(2000);
    }
  }
};

int bootCount(const Frame *boot) { return uint8_t(boot->payload[8]) | uint8_t(boot->payload[9]) << 8; }
}  // namespace

class TestFwProcess : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private slots:
  void initTestCase() { QVERIFY(QFile::exists(robotBinary)); }

  void badArgumentsExitWithTwo() {
    for (const QStringList &args : {QStringList{}, QStringList{"--id", "3"}, QStringList{"--id", "0", "--pty"},
                                    QStringList{"--id", "3", "--pty", "--tcp-listen", "4000"}, QStringList{"--bogus"},
                                    QStringList{"--id", "3", "--udp", "nohostport"}, QStringList{"--id"},
                                    QStringList{"--id", "3", "--pty", "--baud", "9600"}}) {
      QProcess p;
      p.start(robotBinary, args);
      QVERIFY(p.waitForFinished(5000));
      QVERIFY2(p.exitCode() == 2, qPrintable(args.join(' ')));
      QVERIFY(p.readAllStandardError().contains("cairn-robot:"));
    }
    QProcess help;
    help.start(robotBinary, {"--help"});
    QVERIFY(help.waitForFinished(5000));
    QCOMPARE(help.exitCode(), 0);
    QVERIFY(help.readAllStandardOutput().contains("--tcp-listen"));
  }

  // --link-delay (issue 16): reports are held by the delay before they go out. The boot-up
  // report is written before the first tick and held 400 ms of ticks (19 sleeps after the
  // pty is printed); the bound below leaves room for reading the pty line late, and a
  // loaded machine only delays it more.
  void aDelayedLinkHoldsItsReports() {
    for (const QStringList &bad : {QStringList{"10,20"}, QStringList{"-5"}, QStringList{"3000"}, QStringList{"50,x"}}) {
      QProcess p;
      p.start(robotBinary, QStringList{"--id", "3", "--pty", "--link-delay"} + bad);
      QVERIFY(p.waitForFinished(5000));
      QVERIFY2(p.exitCode() == 2, qPrintable(bad.join(' ')));
      QVERIFY(p.readAllStandardError().contains("--link-delay"));
    }
    Robot robot;
    QVERIFY(robot.start({"--id", "8", "--pty", "--eeprom", dir_.filePath("robot-8.eeprom"), "--link-delay", "400,0"}));
    QElapsedTimer since;
    since.start();
    const int fd = openSlave(robot.pty);
    QVERIFY(fd >= 0);
    Reader reader;
    QVERIFY(readUntil(fd, reader, [&] { return !reader.frames.empty(); }));
    const qint64 waited = since.elapsed();
    qInfo("the boot-up report arrived %lld ms after the pty was printed (delay 400 ms)", waited);
    QCOMPARE(int(reader.frames.front().type), int(CR_PT_BOOT_UP));
    QVERIFY2(waited >= 300, qPrintable(QString::number(waited)));  // without the delay: within a tick
    ::close(fd);
    QVERIFY(robot.stop());
  }

  void talksOverThePty() {
    const QString eeprom = dir_.filePath("robot-7.eeprom");
    const QString link = dir_.filePath("robot-7.link");
    Robot robot;
    QVERIFY(robot.start({"--id", "7", "--pty", "--pty-link", link, "--eeprom", eeprom}));
    QCOMPARE(QFile::symLinkTarget(link), robot.pty);

    // The boot-up report is waiting for whoever opens the pty first.
    int fd = openSlave(link);
    QVERIFY(fd >= 0);
    Reader reader;
    QVERIFY(readUntil(fd, reader, [&] { return !reader.frames.empty(); }));
    const Frame &boot = reader.frames.front();
    QCOMPARE(int(boot.type), int(CR_PT_BOOT_UP));
    QCOMPARE(int(boot.src), 7);
    QCOMPARE(boot.payload.size(), 10);
    QCOMPARE(bootCount(&boot), 1);
    QCOMPARE(int(uint8_t(boot.payload[7])), 20);  // tick_ms

    // A GetModuleSettings for the compass is answered with its settings and an Ack.
    const QByteArray get = command(7, CR_PT_GET_MODULE_SETTINGS, {6});
    QCOMPARE(::write(fd, get.constData(), size_t(get.size())), ssize_t(get.size()));
    QVERIFY(readUntil(fd, reader, [&] { return reader.find(CR_PT_MODULE_SETTINGS_BASE + 6) && reader.find(CR_PT_ACK); }));
    const Frame *settings = reader.find(CR_PT_MODULE_SETTINGS_BASE + 6);
    QCOMPARE(settings->payload, QByteArray::fromHex("01050132140000"));
    QCOMPARE(reader.find(CR_PT_ACK)->payload, QByteArray::fromHex("510600"));
    // Periodic reports flow: odometry at 10 Hz.
    reader.frames.clear();
    QVERIFY(readUntil(
        fd, reader, [&] { return reader.find(CR_PT_MODULE_DATA_BASE + 2); }, 1000));

    // The console goes away; the robot keeps running; a new console finds it again.
    ::close(fd);
    QTest::qWait(400);
    QCOMPARE(robot.process.state(), QProcess::Running);
    fd = openSlave(link);
    QVERIFY(fd >= 0);
    Reader again;
    const QByteArray getImu = command(7, CR_PT_GET_MODULE_SETTINGS, {9});
    QCOMPARE(::write(fd, getImu.constData(), size_t(getImu.size())), ssize_t(getImu.size()));
    QVERIFY(readUntil(fd, again, [&] { return again.find(CR_PT_MODULE_SETTINGS_BASE + 9); }));
    // An update survives the restart below.
    const QByteArray update = command(7, CR_PT_UPDATE_SETTINGS_BASE + 9, {1, 1, 1, 9, 0xF4, 0x01, 4});
    ::write(fd, update.constData(), size_t(update.size()));
    QVERIFY(readUntil(fd, again, [&] {
      for (const auto &f : again.frames)
        if (f.type == CR_PT_ACK && f.payload == QByteArray::fromHex("790900")) return true;
      return false;
    }));
    ::close(fd);

    QVERIFY(robot.stop());
    QVERIFY(!QFileInfo::exists(link) && !QFileInfo(link).isSymLink());  // removed on exit

    // Restarted on the same EEPROM: boot_count 2, the update kept, the link back.
    Robot second;
    QVERIFY(second.start({"--id", "7", "--pty", "--pty-link", link, "--eeprom", eeprom}));
    fd = openSlave(link);
    Reader third;
    QVERIFY(readUntil(fd, third, [&] { return third.find(CR_PT_BOOT_UP); }));
    QCOMPARE(bootCount(third.find(CR_PT_BOOT_UP)), 2);
    const QByteArray getImuAgain = command(7, CR_PT_GET_MODULE_SETTINGS, {9});
    ::write(fd, getImuAgain.constData(), size_t(getImuAgain.size()));
    QVERIFY(readUntil(fd, third, [&] { return third.find(CR_PT_MODULE_SETTINGS_BASE + 9); }));
    QCOMPARE(third.find(CR_PT_MODULE_SETTINGS_BASE + 9)->payload, QByteArray::fromHex("01010109f40104"));
    ::close(fd);
    QVERIFY(second.stop());
  }

  // Issue 20: a stray header with a large size byte used to make the robot deaf until
  // 259 more bytes arrived; the framer's gap timeout frees the command behind it.
  void answersACommandSoonAfterAStrayHeader() {
    Robot robot;
    QVERIFY(robot.start({"--id", "7", "--pty", "--eeprom", dir_.filePath("robot-7-stray.eeprom")}));
    const int fd = openSlave(robot.pty);
    QVERIFY(fd >= 0);
    Reader reader;
    QVERIFY(readUntil(fd, reader, [&] { return reader.find(CR_PT_BOOT_UP); }));
    const QByteArray stray = QByteArray::fromHex("232307ff");
    struct Case {
      const char *name;
      QByteArray frame;
      std::function<bool(const Reader &)> answered;
    };
    const auto ackOf = [](uint8_t type) {
      return [type](const Reader &r) {
        for (const auto &f : r.frames)
          if (f.type == CR_PT_ACK && f.payload.size() == 3 && uint8_t(f.payload[0]) == type) return true;
        return false;
      };
    };
    const Case cases[] = {
        {"GetModuleSettings", QByteArray::fromHex("23230703fe51015a"),
         [](const Reader &r) { return r.find(CR_PT_MODULE_SETTINGS_BASE + 1) != nullptr; }},
        {"Stop (Velocity 0, 0)", command(7, CR_PT_VELOCITY, {0, 0, 0, 0}), ackOf(CR_PT_VELOCITY)},
    };
    for (const Case &c : cases) {
      QTest::qWait(100);  // a quiet link: nothing else would complete the stray frame
      QCOMPARE(::write(fd, stray.constData(), size_t(stray.size())), ssize_t(stray.size()));
      QTest::qWait(5);
      reader.frames.clear();
      const auto sent = std::chrono::steady_clock::now();
      QCOMPARE(::write(fd, c.frame.constData(), size_t(c.frame.size())), ssize_t(c.frame.size()));
      const bool answered = readUntil(
          fd, reader, [&] { return c.answered(reader); }, 2000);
      const auto ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - sent).count();
      QVERIFY2(answered, c.name);
      // Printed, not asserted: timing on a shared machine; the gap is 40 ms plus a tick.
      qInfo("%s after a stray header answered in %.1f ms", c.name, ms);
    }
    ::close(fd);
    QVERIFY(robot.stop());
  }

  // Issue 20: --eeprom pointed at a 4.4 MB database replaced it with a 1 KB image and
  // created missing directories on the way.
  void refusesAnEepromFileThatIsNoImage() {
    const QString database = dir_.filePath("cairn.db");
    QByteArray content("SQLite format 3", 16);
    content.resize(4400 * 1024);
    for (qsizetype i = 16; i < content.size(); ++i) content[i] = char((i * 131) >> 3);
    {
      QFile f(database);
      QVERIFY(f.open(QIODevice::WriteOnly));
      QCOMPARE(f.write(content), content.size());
    }
    const QString missing = dir_.filePath("nowhere/robot-3.eeprom");
    for (const QString &path : {database, missing}) {
      QProcess p;
      p.start(robotBinary, {"--id", "3", "--pty", "--eeprom", path});
      QVERIFY(p.waitForFinished(5000));
      QCOMPARE(p.exitStatus(), QProcess::NormalExit);
      QVERIFY(p.exitCode() != 0);
      const QByteArray message = p.readAllStandardError();
      QVERIFY2(message.contains(path == database ? database.toLocal8Bit() : dir_.filePath("nowhere").toLocal8Bit()),
               message.constData());
      QVERIFY2(message.contains(path == database ? "not a Cairn EEPROM image" : "does not exist"), message.constData());
      QVERIFY(!p.readAllStandardOutput().contains("PTY"));  // refused before the link opened
    }
    QFile f(database);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(f.readAll() == content);  // byte-identical
    QVERIFY(!QFileInfo::exists(dir_.filePath("nowhere")));
    QVERIFY(!QFile::exists(database + ".tmp"));
  }

  void keepsACopyOfACorruptEeprom() {
    const QString eeprom = dir_.filePath("robot-4.eeprom");
    {
      Robot robot;
      QVERIFY(robot.start({"--id", "4", "--pty", "--eeprom", eeprom}));
      QVERIFY(robot.stop());
    }
    QFile f(eeprom);
    QVERIFY(f.open(QIODevice::ReadWrite));
    QByteArray image = f.readAll();
    QCOMPARE(image.size(), 1024);
    image[30] = char(image[30] ^ 0x5A);
    f.seek(0);
    f.write(image);
    f.close();
    Robot robot;
    QVERIFY(robot.start({"--id", "4", "--pty", "--eeprom", eeprom}));
    QVERIFY(robot.stop());
    const QByteArray message = robot.process.readAllStandardError();
    QVERIFY2(message.contains("was corrupt") && message.contains((eeprom + ".corrupt").toLocal8Bit()), message.constData());
    QFile copy(eeprom + ".corrupt");
    QVERIFY(copy.open(QIODevice::ReadOnly));
    QVERIFY(copy.readAll() == image);
  }

  // Frames never span UDP datagrams: a frame split over two is dropped at the first's
  // end (it would otherwise be joined, and a stray header would hold back the next one).
  void framesNeverSpanUdpDatagrams() {
    QUdpSocket console;
    QVERIFY(console.bind(QHostAddress::LocalHost, 0));
    const int robotPort = 20000 + int((QCoreApplication::applicationPid() + 7919) % 20000);
    Robot robot;
    QVERIFY(robot.start({"--id", "6", "--udp", "127.0.0.1:" + QString::number(console.localPort()), "--listen",
                         QString::number(robotPort), "--eeprom", dir_.filePath("robot-6.eeprom")}));
    Reader reader;
    const auto readFor = [&](int ms, const std::function<bool()> &done) {
      const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
      while (!done() && std::chrono::steady_clock::now() < end)
        if (console.waitForReadyRead(50))
          while (console.hasPendingDatagrams()) {
            const QByteArray d = console.receiveDatagram().data();
            reader.feed(d.constData(), size_t(d.size()));
          }
      return done();
    };
    QVERIFY(readFor(3000, [&] { return reader.find(CR_PT_BOOT_UP) != nullptr; }));
    const auto answered = [&] { return reader.find(CR_PT_MODULE_SETTINGS_BASE + 1) != nullptr; };
    const QByteArray get = command(6, CR_PT_GET_MODULE_SETTINGS, {1});
    console.writeDatagram(get.left(get.size() - 1), QHostAddress::LocalHost, quint16(robotPort));
    console.writeDatagram(get.right(1), QHostAddress::LocalHost, quint16(robotPort));
    QVERIFY(!readFor(500, answered));
    // A stray header alone in a datagram does not delay the next datagram's frame.
    console.writeDatagram(QByteArray::fromHex("232306ff"), QHostAddress::LocalHost, quint16(robotPort));
    console.writeDatagram(get, QHostAddress::LocalHost, quint16(robotPort));
    QVERIFY(readFor(2000, answered));
    QVERIFY(robot.stop());
  }

  void acceptsConsolesOverTcpOneAfterAnother() {
    const int port = 20000 + int(QCoreApplication::applicationPid() % 20000);
    Robot robot;
    QVERIFY(robot.start({"--id", "8", "--tcp-listen", QString::number(port), "--eeprom", dir_.filePath("robot-8.eeprom")}));
    for (int round = 0; round < 2; ++round) {
      QTcpSocket socket;
      for (int attempt = 0; attempt < 50 && socket.state() != QAbstractSocket::ConnectedState; ++attempt) {
        socket.connectToHost(QStringLiteral("127.0.0.1"), quint16(port));
        if (!socket.waitForConnected(200)) QTest::qWait(100);
      }
      QCOMPARE(socket.state(), QAbstractSocket::ConnectedState);
      socket.write(command(8, CR_PT_GET_MODULE_SETTINGS, {1}));
      Reader reader;
      const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
      while (!reader.find(CR_PT_MODULE_SETTINGS_BASE + 1) && std::chrono::steady_clock::now() < end)
        if (socket.waitForReadyRead(100)) {
          const QByteArray bytes = socket.readAll();
          reader.feed(bytes.constData(), size_t(bytes.size()));
        }
      QVERIFY(reader.find(CR_PT_MODULE_SETTINGS_BASE + 1));
      QCOMPARE(int(uint8_t(reader.find(CR_PT_MODULE_SETTINGS_BASE + 1)->payload[4])), 8);  // robot_id
      socket.disconnectFromHost();
      QTest::qWait(200);
      QCOMPARE(robot.process.state(), QProcess::Running);
    }
    QVERIFY(robot.stop());
  }
};

QTEST_GUILESS_MAIN(TestFwProcess)
#include "test_fw_process.moc"
