// cairn-robot --world: the process boots in resources/maps' office world and answers
// over its pty; a broken world file or a pose inside a wall exits 1 with a clear message.
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <csignal>
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include "cr_frame.h"

namespace {
const QString robotBinary = QStringLiteral(CAIRN_BIN_DIR "/cairn-robot");
const QString office = QStringLiteral(CAIRN_SOURCE_DIR "/resources/maps/office.xml");

void onFrame(void *ctx, const cr_packet *p) { static_cast<std::vector<uint8_t> *>(ctx)->push_back(p->type); }
}  // namespace

class TestFwWorld : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
 private slots:
  void bootsInTheOfficeWorld() {
    QProcess p;
    p.start(robotBinary,
            {"--id", "9", "--pty", "--world", office, "--pose", "10,6,1.5708", "--eeprom", dir_.filePath("r9.eeprom")});
    QVERIFY(p.waitForStarted(5000));
    QVERIFY(p.waitForReadyRead(5000));
    const QString line = QString::fromLocal8Bit(p.readLine()).trimmed();
    QVERIFY2(line.startsWith("PTY /dev/"), qPrintable(line));
    const int fd = ::open(line.mid(4).toLocal8Bit().constData(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    QVERIFY(fd >= 0);
    termios tio;
    tcgetattr(fd, &tio);
    cfmakeraw(&tio);
    tcsetattr(fd, TCSANOW, &tio);
    cr_framer framer;
    cr_framer_init(&framer, CR_HEADER_REPORT, 0);
    framer.accept_all = 1;
    std::vector<uint8_t> types;
    char buffer[4096];
    for (int i = 0; i < 30 && (types.empty() || types.front() != CR_PT_BOOT_UP || types.size() < 5); ++i) {
      pollfd pfd{fd, POLLIN, 0};
      if (::poll(&pfd, 1, 100) > 0) {
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n > 0) cr_framer_feed(&framer, reinterpret_cast<const uint8_t *>(buffer), size_t(n), onFrame, &types);
      }
    }
    QVERIFY(!types.empty());
    QCOMPARE(int(types.front()), int(CR_PT_BOOT_UP));
    QVERIFY(types.size() >= 5);  // periodic reports flow
    ::close(fd);
    ::kill(pid_t(p.processId()), SIGTERM);
    QVERIFY(p.waitForFinished(5000));
    QCOMPARE(p.exitCode(), 0);
  }

  void brokenWorldsExitWithAMessage() {
    QFile junk(dir_.filePath("junk.xml"));
    QVERIFY(junk.open(QIODevice::WriteOnly));
    junk.write("<NOTAMAP/>");
    junk.close();
    const QList<QPair<QStringList, QString>> cases = {
        {{"--world", dir_.filePath("missing.xml")}, "no such world file"},
        {{"--world", junk.fileName()}, "neither a MAPINFO grid nor a LINEMAP"},
        {{"--world", office, "--pose", "0.05,6,0"}, "of a wall"},
    };
    for (const auto &[extra, message] : cases) {
      QProcess p;
      p.start(robotBinary, QStringList{"--id", "4", "--pty", "--eeprom", dir_.filePath("r4.eeprom")} + extra);
      QVERIFY(p.waitForFinished(5000));
      QCOMPARE(p.exitCode(), 1);
      const QString err = QString::fromLocal8Bit(p.readAllStandardError());
      QVERIFY2(err.startsWith("cairn-robot:") && err.contains(message), qPrintable(err));
    }
    QProcess bad;
    bad.start(robotBinary, {"--id", "4", "--pty", "--pose", "1,2"});
    QVERIFY(bad.waitForFinished(5000));
    QCOMPARE(bad.exitCode(), 2);
  }
};

QTEST_GUILESS_MAIN(TestFwWorld)
#include "test_fw_world.moc"
