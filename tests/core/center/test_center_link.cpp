// The whole link on real loopback sockets: a coordinator says hello and streams its changing
// local map to a center through the fault relay (20 % loss, duplication, reordering, 2 %
// corruption); meanwhile a forger and a replayer send at the center, and the center restarts
// halfway. The center ends with the coordinator's map, refuses and counts every forged and
// replayed datagram, and takes none of them.
#include "center/center_channel.h"
#include "center/fault_relay.h"
#include "center/map_transfer.h"

#include <QElapsedTimer>
#include <QUdpSocket>
#include <QtTest>

#include <random>

using namespace cairn;
using namespace cairn::center;
using slam::SlamSnapshot;

namespace {

constexpr uint8_t kCoordinator = 7;
constexpr uint32_t kEpoch = 1234;

DeploymentKey deploymentKey() {
  DeploymentKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = static_cast<uint8_t>(0xA0 ^ i);
  return k;
}

SlamSnapshot::Line wall(int id, double offset) {
  SlamSnapshot::Line l;
  l.id = id;
  l.params = {1.0 + 0.5 * id + offset, -3.0 + 0.1 * id};
  l.covariance << 1e-4, 0, 0, 1e-5;
  l.segment.a = {0.5 * id, -1.0};
  l.segment.b = {0.5 * id + offset, 2.0};
  return l;
}

/// The center's side: a channel, one receiver, answering on the socket a datagram came from.
struct Center {
  Center(QUdpSocket &s, double &n, uint32_t epoch)
      : socket(s), now(n), channel({deploymentKey(), kCenterId, epoch, {kCoordinator}, nonce, true}) {}
  QUdpSocket &socket;
  double &now;
  uint64_t nonce = newSessionNonce();
  CenterChannel channel;  ///< its boot epoch grows with every start (nextBootEpoch), or coordinators refuse it as old
  LocalMapReceiver receiver;
  std::optional<uint32_t> coordinatorEpoch;
  double lastStaleAnswer = -1;
  uint64_t acceptedFromAttackers = 0, helloReplaysTaken = 0;
  quint16 attackerPort = 0;
  std::vector<std::vector<uint8_t>> accepted;  ///< what a wiretapper at the center could capture

  void send(const CenterMessage &m, uint64_t peerSession, const QHostAddress &to, quint16 port) {
    for (const auto &d : channel.pack(std::span(&m, 1), kCoordinator, peerSession))
      socket.writeDatagram(reinterpret_cast<const char *>(d.data()), static_cast<qint64>(d.size()), to, port);
  }

  void onDatagram(const std::vector<uint8_t> &bytes, const QHostAddress &from, quint16 port) {
    const ReceivedDatagram r = channel.unpack(bytes);
    if (r.opened.verdict == DatagramVerdict::StaleSession && now - lastStaleAnswer > 0.2) {
      // An authentic coordinator with an old nonce (the center restarted): tell it the new one.
      lastStaleAnswer = now;
      send(HelloAck{r.opened.trailer.epoch, nonce}, r.opened.trailer.epoch, from, port);
    }
    if (!r.opened.accepted()) return;
    // A replayed hello of this coordinator life is indistinguishable from a re-hello once the
    // center has restarted (README: limits); it only earns the replayer a HelloAck.
    if (port == attackerPort) {
      for (const CenterMessage &m : r.messages) (std::holds_alternative<Hello>(m) ? helloReplaysTaken : acceptedFromAttackers)++;
      return;
    }
    accepted.push_back(bytes);
    for (const CenterMessage &m : r.messages) {
      if (const auto *hello = std::get_if<Hello>(&m)) {
        if (coordinatorEpoch && *coordinatorEpoch != hello->bootEpoch) receiver.reset();  // the coordinator restarted
        coordinatorEpoch = hello->bootEpoch;
        send(HelloAck{hello->bootEpoch, nonce}, hello->bootEpoch, from, port);
      } else if (const auto *f = std::get_if<LocalMapFragment>(&m)) {
        const ReceiverReply reply = receiver.accept(*f, now);
        send(reply.ack, r.opened.trailer.epoch, from, port);
        if (reply.fullMap) send(*reply.fullMap, r.opened.trailer.epoch, from, port);
      }
    }
  }
};

/// The coordinator's side: hello until admitted, then the map; re-hello when the center
/// is silent.
struct Coordinator {
  Coordinator(QUdpSocket &s, double &n, quint16 port) : socket(s), now(n), relayPort(port) {}
  QUdpSocket &socket;
  double &now;
  quint16 relayPort;
  CenterChannel channel{{deploymentKey(), kCoordinator, kEpoch, {kCenterId}, kEpoch, false}};
  LocalMapSender sender;
  uint64_t nonce = 0;
  double lastHello = -1, lastHeard = 0;

  void send(const std::vector<CenterMessage> &messages, uint64_t session) {
    std::string error;
    const auto datagrams = channel.pack(messages, kCenterId, session, &error);
    if (!error.empty()) qFatal("pack: %s", error.c_str());
    for (const auto &d : datagrams)
      socket.writeDatagram(reinterpret_cast<const char *>(d.data()), static_cast<qint64>(d.size()), QHostAddress::LocalHost,
                           relayPort);
  }

  void tick() {
    if (nonce != 0 && now - lastHeard > 1.5) nonce = 0;  // the center went quiet: join again
    if (nonce == 0) {
      if (now - lastHello > 0.2) {
        lastHello = now;
        send({Hello{kCoordinator, kProtocolVersion, kEpoch, {{1, RobotClass::Ground}, {2, RobotClass::Aerial}}}}, 0);
      }
      return;
    }
    const auto fragments = sender.packetsToSend(now);
    if (!fragments.empty()) send(std::vector<CenterMessage>(fragments.begin(), fragments.end()), nonce);
  }

  void onDatagram(const std::vector<uint8_t> &bytes) {
    const ReceivedDatagram r = channel.unpack(bytes);
    if (!r.opened.accepted()) return;
    lastHeard = now;
    for (const CenterMessage &m : r.messages) {
      if (const auto *ack = std::get_if<HelloAck>(&m)) {
        if (ack->coordinatorEpoch == kEpoch) nonce = ack->sessionNonce;
      } else if (const auto *mapAck = std::get_if<MapAck>(&m)) {
        sender.onAck(*mapAck);
      } else if (std::holds_alternative<RequestFullMap>(m)) {
        sender.onFullMapRequested();
      }
    }
  }
};

std::vector<uint8_t> readOne(QUdpSocket &s, QHostAddress *from = nullptr, quint16 *port = nullptr) {
  std::vector<uint8_t> bytes(static_cast<std::size_t>(std::max<qint64>(s.pendingDatagramSize(), 0)));
  const qint64 n = s.readDatagram(reinterpret_cast<char *>(bytes.data()), static_cast<qint64>(bytes.size()), from, port);
  bytes.resize(static_cast<std::size_t>(std::max<qint64>(n, 0)));
  return bytes;
}

}  // namespace

class TestCenterLink : public QObject {
  Q_OBJECT
 private slots:
  void mapArrivesThroughFaultsForgeriesReplaysAndACenterRestart() {
    QUdpSocket centerSocket, coordinatorSocket, attacker;
    QVERIFY(centerSocket.bind(QHostAddress::LocalHost, 0));
    QVERIFY(coordinatorSocket.bind(QHostAddress::LocalHost, 0));
    QVERIFY(attacker.bind(QHostAddress::LocalHost, 0));
    FaultRelayOptions ro;
    ro.targetPort = centerSocket.localPort();
    ro.rates = {0.2, 0.2, 0.2, 0.02};
    ro.seed = 17;
    FaultRelay relay(ro);
    QVERIFY(relay.start());

    QElapsedTimer clock;
    clock.start();
    double now = 0;
    uint32_t centerEpoch = 100;
    auto center = std::make_unique<Center>(centerSocket, now, ++centerEpoch);
    center->attackerPort = attacker.localPort();
    Coordinator coordinator(coordinatorSocket, now, relay.port());
    connect(&centerSocket, &QUdpSocket::readyRead, this, [&] {
      while (centerSocket.hasPendingDatagrams()) {
        QHostAddress from;
        quint16 port = 0;
        const auto bytes = readOne(centerSocket, &from, &port);
        center->onDatagram(bytes, from, port);
      }
    });
    connect(&coordinatorSocket, &QUdpSocket::readyRead, this, [&] {
      while (coordinatorSocket.hasPendingDatagrams()) coordinator.onDatagram(readOne(coordinatorSocket));
    });
    connect(&attacker, &QUdpSocket::readyRead, this, [&] {
      while (attacker.hasPendingDatagrams()) readOne(attacker);  // HelloAcks answering its replays: useless to it
    });

    std::mt19937_64 rng(9);
    DeploymentKey wrong = deploymentKey();
    wrong.bytes[0] ^= 1;
    DatagramSealer forger(wrong, kCoordinator, kEpoch + 1);
    uint64_t forged = 0, replays = 0;
    SlamSnapshot map;
    int nextId = 0;
    double nextEdit = 0, nextAttack = 0.05;
    bool restarted = false;
    uint64_t refusedBeforeRestart = 0;
    while (now < 20.0) {
      QTest::qWait(5);
      now = static_cast<double>(clock.elapsed()) / 1000.0;
      if (now >= nextEdit && now < 6.0) {  // the local map grows and moves for 6 s
        nextEdit = now + 0.4;
        for (int i = 0; i < 4; ++i) map.lines.push_back(wall(nextId++, 0));
        for (auto &l : map.lines)
          if (rng() % 4 == 0) l.segment.b.x() += 0.05;
        if (map.lines.size() > 10 && rng() % 2) map.lines.erase(map.lines.begin() + static_cast<long>(rng() % map.lines.size()));
        coordinator.sender.setMap(map);
      }
      if (now >= nextAttack && now < 8.0) {
        nextAttack = now + 0.05;
        // A forger: the right trailer shape and a Hello, but not the key.
        const auto hello = buildFrame(encodeMessage(Hello{kCoordinator, 1, kEpoch + 1, {}}, kCoordinator, kCenterId).packet);
        const auto fake = forger.seal(hello, kCenterId, 0);
        attacker.writeDatagram(reinterpret_cast<const char *>(fake.data()), static_cast<qint64>(fake.size()), QHostAddress::LocalHost,
                               centerSocket.localPort());
        ++forged;
        // A replayer: a datagram the center took earlier, sent again.
        if (!center->accepted.empty()) {
          const auto &old = center->accepted[rng() % center->accepted.size()];
          attacker.writeDatagram(reinterpret_cast<const char *>(old.data()), static_cast<qint64>(old.size()), QHostAddress::LocalHost,
                                 centerSocket.localPort());
          ++replays;
        }
      }
      if (!restarted && now >= 4.0) {  // the center is killed and started again: no memory, a new nonce
        restarted = true;
        const auto &c = center->channel.datagramCounters();
        refusedBeforeRestart = c.badTag + c.replayed + c.staleSession;
        QCOMPARE(center->acceptedFromAttackers, uint64_t{0});
        QCOMPARE(center->helloReplaysTaken, uint64_t{0});  // the window refuses them while the center lives
        auto captured = std::move(center->accepted);
        center = std::make_unique<Center>(centerSocket, now, ++centerEpoch);
        center->attackerPort = attacker.localPort();
        center->accepted = std::move(captured);  // the replayer keeps what it captured
      }
      coordinator.tick();
      if (now > 8.0 && coordinator.sender.idle() && center->receiver.version() == coordinator.sender.ackedVersion() &&
          center->receiver.version() > 0)
        break;
    }
    QVERIFY2(coordinator.sender.idle(),
             qPrintable(QStringLiteral("pending %1, acked %2, center %3, nonce %4 / %5, center refused %6 (stale %7), coordinator refused %8, "
                                       "full requests %9")
                            .arg(coordinator.sender.pendingVersion()).arg(coordinator.sender.ackedVersion())
                            .arg(center->receiver.version()).arg(coordinator.nonce).arg(center->nonce)
                            .arg(center->channel.datagramCounters().refused()).arg(center->channel.datagramCounters().staleSession)
                            .arg(coordinator.channel.datagramCounters().refused()).arg(center->receiver.counters().fullRequests)));
    QCOMPARE(center->receiver.version(), coordinator.sender.ackedVersion());
    // The center holds the coordinator's newest map, as the wire rounds it, within the tolerances.
    const SlamSnapshot truth = wireQuantized(map);
    QCOMPARE(center->receiver.map().lines.size(), truth.lines.size());
    for (std::size_t i = 0; i < truth.lines.size(); ++i) {
      QCOMPARE(center->receiver.map().lines[i].id, truth.lines[i].id);
      QVERIFY((center->receiver.map().lines[i].segment.b - truth.lines[i].segment.b).norm() <= 0.005 + 1e-12);
    }
    // None of the forged or replayed datagrams was taken, and each was counted.
    QCOMPARE(center->acceptedFromAttackers, uint64_t{0});
    const DatagramCounters &c = center->channel.datagramCounters();
    QVERIFY(forged > 50);
    QVERIFY(replays > 50);
    QVERIFY2(refusedBeforeRestart + c.badTag + c.replayed + c.staleSession + center->helloReplaysTaken >= forged + replays,
             qPrintable(QStringLiteral("%1 forged, %2 replayed sent; refused: %3 before the restart, then %4 bad tags, %5 replays, "
                                       "%6 stale sessions")
                            .arg(forged).arg(replays).arg(refusedBeforeRestart).arg(c.badTag).arg(c.replayed).arg(c.staleSession)));
    QVERIFY(c.staleSession > 0);  // the coordinator's old nonce after the restart, and the replays of the first center's life
    QVERIFY(center->receiver.counters().fullRequests + coordinator.sender.counters().fullVersions >= 2);
    QVERIFY(relay.toTarget().corrupted + relay.toClients().corrupted > 0);
    qInfo("%.1f s; relay lost %llu, corrupted %llu; center: %llu bad tags, %llu replays, %llu stale; %llu frames rejected",
          now, static_cast<unsigned long long>(relay.toTarget().lost + relay.toClients().lost),
          static_cast<unsigned long long>(relay.toTarget().corrupted + relay.toClients().corrupted),
          static_cast<unsigned long long>(c.badTag), static_cast<unsigned long long>(c.replayed),
          static_cast<unsigned long long>(c.staleSession), static_cast<unsigned long long>(center->channel.counters().framesRejected));
  }

  void packSplitsIntoDatagramsAndUnpackChecksAddresses() {
    CenterChannel coordinator({deploymentKey(), kCoordinator, kEpoch, {kCenterId}, kEpoch, false});
    CenterChannel center({deploymentKey(), kCenterId, 5, {kCoordinator}, 99, true});
    std::vector<CenterMessage> many;
    LocalMapFragment f;
    f.version = 1;
    for (int i = 0; i < 6; ++i) f.lines.push_back(wall(i, 0));
    for (int i = 0; i < 12; ++i) many.push_back(f);
    const auto datagrams = coordinator.pack(many, kCenterId, 99);
    QCOMPARE(datagrams.size(), std::size_t{3});  // 5 frames of 252 bytes fit 1400 with the trailer
    std::size_t messages = 0;
    for (const auto &d : datagrams) {
      QVERIFY(d.size() <= kMaxDatagramBytes);
      messages += center.unpack(d).messages.size();
    }
    QCOMPARE(messages, many.size());

    // Without a session only a Hello is taken.
    const std::vector<CenterMessage> early{Hello{kCoordinator, 1, kEpoch, {}}, RobotPoses{}};
    const ReceivedDatagram r = center.unpack(coordinator.pack(early, kCenterId, 0).front());
    QCOMPARE(r.messages.size(), std::size_t{1});
    QCOMPARE(center.counters().presessionRefused, uint64_t{1});

    // A frame claiming another source inside an authentic datagram is dropped.
    DatagramSealer sealer(deploymentKey(), kCoordinator, kEpoch + 1);  // the coordinator restarted: fresh counters
    const auto spoofed = buildFrame(encodeMessage(RobotPoses{}, 8, kCenterId).packet);
    QVERIFY(center.unpack(sealer.seal(spoofed, kCenterId, 99)).messages.empty());
    QCOMPARE(center.counters().wrongAddress, uint64_t{1});
    // A command sent to the center (the wrong direction) is not taken either.
    const auto command = buildFrame(encodeMessage(Stop{1, 0}, kCoordinator, kCenterId).packet);
    QVERIFY(center.unpack(sealer.seal(command, kCenterId, 99)).messages.empty());
    QCOMPARE(center.counters().wrongAddress, uint64_t{2});
    // A broken frame inside an authentic datagram.
    auto broken = buildFrame(encodeMessage(RobotPoses{}, kCoordinator, kCenterId).packet);
    broken.back() ^= 0xFF;
    QVERIFY(center.unpack(sealer.seal(broken, kCenterId, 99)).messages.empty());
    QVERIFY(center.counters().framesRejected >= 1);
    std::string error;
    const std::vector<CenterMessage> tooLong{Waypoints{1, 1, std::vector<Eigen::Vector3d>(30, Eigen::Vector3d::Zero())}};
    QVERIFY(coordinator.pack(tooLong, kCenterId, 99, &error).empty());
    QVERIFY2(QString::fromStdString(error).contains("253"), error.c_str());
  }
};

QTEST_GUILESS_MAIN(TestCenterLink)
#include "test_center_link.moc"
