// Links over real transports: a pseudo-terminal, UDP sockets and a TCP server.
#include "support/fake_robot_pty.h"
#include "links/link.h"

#include <QElapsedTimer>
#include <QNetworkDatagram>
#include <QSignalSpy>
#include <QTcpServer>
#include <QTcpSocket>
#include <QThread>
#include <QTimer>
#include <QUdpSocket>
#include <QtTest>

using namespace cairn;

namespace {
QByteArray bytesOf(const std::vector<uint8_t> &v) {
  return QByteArray(reinterpret_cast<const char *>(v.data()), qsizetype(v.size()));
}
std::vector<uint8_t> reportFrom(uint8_t src, uint8_t type = 0x36) {
  return buildFrame(PacketKind::Report, 254, src, type, std::vector<uint8_t>{1, 2, 3});
}
Packet command(uint8_t dst) {
  Packet p;
  p.kind = PacketKind::Command;
  p.dst = dst;
  p.src = 254;
  p.type = 0x51;
  p.setPayload(std::vector<uint8_t>{6});
  return p;
}
quint16 freeUdpPort() {
  QUdpSocket s;
  s.bind(QHostAddress::LocalHost, 0);
  return s.localPort();
}
}  // namespace

class TestLink : public QObject {
  Q_OBJECT
 private slots:
  void urisParseAndPrint() {
    QCOMPARE(LinkSettings::fromUri("serial:/dev/ttyUSB0@115200")->baudRate, 115200);
    QCOMPARE(LinkSettings::fromUri("udp:5600>10.0.0.7:5601")->port, quint16{5601});
    QCOMPARE(LinkSettings::fromUri("tcp:localhost:3000")->uri(), QString("tcp:localhost:3000"));
    QString error;
    QVERIFY(!LinkSettings::fromUri("udp:99999", &error));
    QVERIFY(error.contains("not a port"));
    QVERIFY(!LinkSettings::fromUri("radio:1", &error));
    QVERIFY(error.contains("unknown link kind"));
    QVERIFY(!LinkSettings::fromUri("serial:@9600", &error));
    const auto limited = LinkSettings::fromUri("udp:5600?robots=1,5-7&from=10.0.0.7");
    QVERIFY(limited);
    QCOMPARE(limited->acceptedRobots, (QList<uint8_t>{1, 5, 6, 7}));
    QCOMPARE(limited->acceptedAddresses, QStringList{"10.0.0.7"});
    QCOMPARE(limited->uri(), QString("udp:5600?robots=1,5,6,7&from=10.0.0.7"));
    QCOMPARE(LinkSettings::fromUri("serial:/dev/ttyS0?robots=3")->serialPort, QString("/dev/ttyS0"));
    QVERIFY(!LinkSettings::fromUri("udp:5600?robots=0", &error));
    QVERIFY(!LinkSettings::fromUri("udp:5600?robots=254", &error));
    QVERIFY(!LinkSettings::fromUri("udp:5600?from=nowhere", &error));
    QVERIFY(error.contains("not an IP address"));
    QVERIFY(!LinkSettings::fromUri("serial:/dev/ttyS0?from=10.0.0.7", &error));  // addresses are UDP's
  }

  // Issue 20, item 11: a link restricted to the robots (and addresses) it expects drops
  // and counts the rest before anything is decoded.
  void aLinkTakesOnlyTheRobotsAndAddressesItExpects() {
    const quint16 port = freeUdpPort();
    Link link(*LinkSettings::fromUri(QStringLiteral("udp:%1?robots=3&from=127.0.0.1").arg(port)));
    QSignalSpy packets(&link, &Link::packetsReceived);
    link.start();
    QTRY_VERIFY(link.state() == LinkState::Up);
    QUdpSocket robot;
    QVERIFY(robot.bind(QHostAddress::LocalHost, 0));
    robot.writeDatagram(bytesOf(reportFrom(4)), QHostAddress::LocalHost, port);  // not an expected robot
    robot.writeDatagram(bytesOf(reportFrom(3)), QHostAddress::LocalHost, port);
    QTRY_COMPARE(packets.count(), 1);
    QCOMPARE(packets.at(0).at(0).value<QList<ReceivedPacket>>().size(), 1);
    QCOMPARE(packets.at(0).at(0).value<QList<ReceivedPacket>>().at(0).packet.src, uint8_t{3});
    QSignalSpy stats(&link, &Link::statisticsUpdated);
    QVERIFY(stats.wait(2000));
    QCOMPARE(link.statistics().refusedPackets, quint64{1});

    const quint16 port2 = freeUdpPort();
    Link elsewhere(*LinkSettings::fromUri(QStringLiteral("udp:%1?from=10.9.8.7").arg(port2)));
    QSignalSpy nothing(&elsewhere, &Link::packetsReceived);
    elsewhere.start();
    QTRY_VERIFY(elsewhere.state() == LinkState::Up);
    robot.writeDatagram(bytesOf(reportFrom(3)), QHostAddress::LocalHost, port2);
    QSignalSpy stats2(&elsewhere, &Link::statisticsUpdated);
    QTRY_VERIFY(elsewhere.statistics().refusedPackets == 1);
    QCOMPARE(nothing.count(), 0);
  }

  void serialOverAPseudoTerminal() {
    cairn::testing::FakeRobotPty pty;
    QVERIFY(pty.isOpen());
    Link link(*LinkSettings::fromUri("serial:" + pty.slavePath()));
    QSignalSpy packets(&link, &Link::packetsReceived);
    QSignalSpy rejected(&link, &Link::frameRejected);
    link.start();
    QTRY_VERIFY(link.state() == LinkState::Up);
    auto bad = reportFrom(2);
    bad.back() ^= 0xFF;
    pty.write(bad);
    pty.write(reportFrom(2));
    QTRY_COMPARE(packets.count(), 1);
    QCOMPARE(packets.at(0).at(0).value<QList<ReceivedPacket>>().at(0).packet.src, uint8_t{2});
    QCOMPARE(rejected.count(), 1);
    QVERIFY(rejected.at(0).at(0).value<Rejection>().reason == RejectReason::BadChecksum);
    QVERIFY(link.send(command(2)));
    QTRY_COMPARE(pty.pollCommands(), std::size_t{1});
    QCOMPARE(pty.commands()[0].dst, uint8_t{2});
    QSignalSpy stats(&link, &Link::statisticsUpdated);
    QVERIFY(stats.wait(2000));
    QCOMPARE(link.statistics().framer.packets, uint64_t{1});
    QCOMPARE(link.statistics().packetsOut, quint64{1});
  }

  // Issue 20, item 1: a stray header claiming 255 bytes swallowed every frame after it
  // until 260 bytes had come (seconds on a quiet link). The gap timeout gives it up and
  // the report behind it arrives; the latency is printed, not asserted.
  void aStrayHeaderOnAQuietStreamIsGivenUp() {
    cairn::testing::FakeRobotPty pty;
    QVERIFY(pty.isOpen());
    Link link(*LinkSettings::fromUri("serial:" + pty.slavePath()));
    QSignalSpy packets(&link, &Link::packetsReceived);
    QSignalSpy rejected(&link, &Link::frameRejected);
    link.start();
    QTRY_VERIFY(link.state() == LinkState::Up);
    QElapsedTimer clock;
    clock.start();
    pty.write({0x2a, 0x2a, 0xfe, 0xff});
    pty.write(reportFrom(3));
    QTRY_COMPARE_WITH_TIMEOUT(packets.count(), 1, 2000);
    qInfo("report behind a stray header delivered after %lld ms (gap timeout %d ms)", clock.elapsed(),
          link.settings().frameGapMs);
    QCOMPARE(packets.at(0).at(0).value<QList<ReceivedPacket>>().at(0).packet.src, uint8_t{3});
    QCOMPARE(rejected.count(), 1);
    QVERIFY(rejected.at(0).at(0).value<Rejection>().reason == RejectReason::Truncated);
    pty.write(reportFrom(3));  // framing goes on as before
    QTRY_COMPARE(packets.count(), 2);
  }

  // A datagram ends every frame in it: a stray header in one datagram does not swallow
  // the frames of the next ones.
  void aStrayHeaderEndsWithItsDatagram() {
    const quint16 port = freeUdpPort();
    Link link(*LinkSettings::fromUri(QStringLiteral("udp:%1").arg(port)));
    QSignalSpy packets(&link, &Link::packetsReceived);
    link.start();
    QTRY_VERIFY(link.state() == LinkState::Up);
    QUdpSocket robot;
    QVERIFY(robot.bind(QHostAddress::LocalHost, 0));
    robot.writeDatagram(QByteArray::fromHex("2a2afeff"), QHostAddress::LocalHost, port);
    robot.writeDatagram(bytesOf(reportFrom(9)), QHostAddress::LocalHost, port);
    QTRY_COMPARE_WITH_TIMEOUT(packets.count(), 1, 2000);
    QCOMPARE(packets.at(0).at(0).value<QList<ReceivedPacket>>().at(0).packet.src, uint8_t{9});
    // A frame that starts in one datagram and ends in the next is not joined.
    const QByteArray frame = bytesOf(reportFrom(9));
    robot.writeDatagram(frame.left(5), QHostAddress::LocalHost, port);
    robot.writeDatagram(frame.mid(5), QHostAddress::LocalHost, port);
    robot.writeDatagram(frame, QHostAddress::LocalHost, port);
    QTRY_COMPARE(packets.count(), 2);
    QTest::qWait(100);
    QCOMPARE(packets.count(), 2);
  }

  // Issue 20: a link whose robot stopped talking still showed 100 % quality, the share of
  // the last frames it had. Quality is the share accepted over the last window, and a
  // window in which nothing was heard has none: it falls to 0, and comes back with frames.
  void qualityFallsWhenNothingIsHeard() {
    cairn::testing::FakeRobotPty pty;
    QVERIFY(pty.isOpen());
    Link link(*LinkSettings::fromUri("serial:" + pty.slavePath()));
    link.start();
    QTRY_VERIFY(link.state() == LinkState::Up);
    QTRY_VERIFY_WITH_TIMEOUT(link.statistics().quality < 0, 2000);  // up, nothing heard yet: unknown
    QTimer talk;
    auto bad = reportFrom(4);
    bad.back() ^= 0xFF;
    int sent = 0;
    connect(&talk, &QTimer::timeout, [&] { pty.write(++sent % 4 ? reportFrom(4) : bad); });  // one frame in four damaged
    talk.start(50);
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(link.statistics().quality - 0.75) < 0.1, 5000);
    talk.stop();
    QElapsedTimer quiet;
    quiet.start();
    QTRY_COMPARE_WITH_TIMEOUT(link.statistics().quality, 0.0, 5000);
    qInfo("quality 0 after %lld ms of silence", quiet.elapsed());
    QVERIFY(link.state() == LinkState::Up);  // the port is still open: only the quality tells
    talk.start(50);
    QTRY_VERIFY_WITH_TIMEOUT(link.statistics().quality > 0.5, 5000);
    talk.stop();
    link.stop();
    QTRY_COMPARE_WITH_TIMEOUT(link.statistics().quality, 0.0, 2000);
  }

  // A robot that floods the link while the owner's thread is busy: the batches waiting for
  // the owner are bounded, and what did not fit is counted, not queued without end.
  void aFloodWhileTheOwnerIsBusyIsBoundedAndCounted() {
    cairn::testing::FakeRobotPty pty;
    QVERIFY(pty.isOpen());
    LinkSettings settings = *LinkSettings::fromUri("serial:" + pty.slavePath());
    settings.maxBatchesInFlight = 8;  // a pty read takes at most its buffer (4 KiB): 240 KB are dozens of reads
    Link link(settings);
    quint64 delivered = 0;
    connect(&link, &Link::packetsReceived, [&](const QList<ReceivedPacket> &p) { delivered += quint64(p.size()); });
    link.start();
    QTRY_VERIFY(link.state() == LinkState::Up);
    // The owner does not run its event loop while the robot sends 30,000 frames (one batch
    // a read on the link's thread).
    const int frames = 30000;
    for (int i = 0; i < frames; ++i) {
      pty.write(reportFrom(5));
      if (i % 4 == 3) QThread::usleep(100);
    }
    QThread::msleep(500);
    QTRY_VERIFY_WITH_TIMEOUT(link.statistics().framer.packets == quint64(frames), 10000);
    const LinkStatistics s = link.statistics();
    qInfo("%llu packets delivered, %llu dropped while the owner was busy", delivered, s.droppedPackets);
    QVERIFY(s.droppedPackets > 0);
    QCOMPARE(delivered + s.droppedPackets, quint64(frames));
    // The owner caught up: the link delivers again.
    const quint64 before = delivered;
    pty.write(reportFrom(5));
    QTRY_COMPARE(delivered, before + 1);
  }

  void aVanishedDeviceIsLostAndRetried() {
    Link link(*LinkSettings::fromUri("serial:/dev/cairn-no-such-device"));
    QSignalSpy states(&link, &Link::stateChanged);
    link.start();
    QTRY_VERIFY(link.state() == LinkState::Lost);
    QVERIFY(link.stateReason().contains("cannot open"));
    QTRY_VERIFY_WITH_TIMEOUT(states.count() >= 4, 3000);  // connecting, lost, connecting, lost…
  }

  void udpRoutesCommandsToTheRobotThatSentFromThere() {
    const quint16 port = freeUdpPort();
    Link link(*LinkSettings::fromUri(QStringLiteral("udp:%1").arg(port)));
    QSignalSpy packets(&link, &Link::packetsReceived);
    link.start();
    QTRY_VERIFY(link.state() == LinkState::Up);
    QUdpSocket robotA, robotB;
    QVERIFY(robotA.bind(QHostAddress::LocalHost, 0));
    QVERIFY(robotB.bind(QHostAddress::LocalHost, 0));
    robotA.writeDatagram(bytesOf(reportFrom(1)), QHostAddress::LocalHost, port);
    robotB.writeDatagram(bytesOf(reportFrom(2)), QHostAddress::LocalHost, port);
    QTRY_COMPARE(packets.count(), 2);
    link.send(command(2));
    QTRY_VERIFY(robotB.hasPendingDatagrams());
    QVERIFY(!robotA.hasPendingDatagrams());
    const QByteArray got = robotB.receiveDatagram().data();
    QCOMPARE(uint8_t(got[2]), uint8_t{2});
    link.send(command(0));  // broadcast reaches both
    QTRY_VERIFY(robotA.hasPendingDatagrams());
    QTRY_VERIFY(robotB.hasPendingDatagrams());
  }

  void tcpReconnectsAfterThePeerDrops() {
    QTcpServer server;
    QVERIFY(server.listen(QHostAddress::LocalHost));
    auto settings = *LinkSettings::fromUri(QStringLiteral("tcp:127.0.0.1:%1").arg(server.serverPort()));
    settings.reconnectMinMs = 50;
    Link link(settings);
    QSignalSpy packets(&link, &Link::packetsReceived);
    link.start();
    QVERIFY(server.waitForNewConnection(5000));
    QTcpSocket *peer = server.nextPendingConnection();
    QTRY_VERIFY(link.state() == LinkState::Up);
    peer->write(bytesOf(reportFrom(4)));
    QTRY_COMPARE(packets.count(), 1);
    peer->close();
    QTRY_VERIFY(link.state() == LinkState::Lost || link.state() == LinkState::Connecting);
    QTRY_VERIFY_WITH_TIMEOUT(server.hasPendingConnections() || server.waitForNewConnection(100), 5000);
    QTcpSocket *again = server.nextPendingConnection();
    QVERIFY(again);
    QTRY_VERIFY(link.state() == LinkState::Up);
    again->write(bytesOf(reportFrom(4)));
    QTRY_COMPARE(packets.count(), 2);
  }
};

QTEST_GUILESS_MAIN(TestLink)
#include "test_link.moc"
