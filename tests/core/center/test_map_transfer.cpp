// Versioned map transfer: deltas, fragments, acknowledgement and resend, full-map recovery,
// and a map after many random deltas through a lossy, duplicating, reordering, truncating
// channel (seeded) ending identical on the center, nothing applied twice.
#include "center/map_transfer.h"
#include "protocol/packet_framer.h"

#include <QtTest>

#include <deque>
#include <random>

using namespace cairn;
using namespace cairn::center;
using slam::SlamSnapshot;

namespace {

SlamSnapshot::Line randomLine(int id, std::mt19937_64 &rng) {
  std::uniform_real_distribution<double> u(-20, 20), a(-3.1, 3.1), c(1e-6, 1e-3);
  SlamSnapshot::Line l;
  l.id = id;
  l.params = {std::abs(u(rng)), a(rng)};
  l.covariance << c(rng), 0, 0, c(rng);
  l.covariance(0, 1) = l.covariance(1, 0) = 0.1 * std::sqrt(l.covariance(0, 0) * l.covariance(1, 1));
  l.segment.a = {u(rng), u(rng)};
  l.segment.b = {u(rng), u(rng)};
  l.observations = 3;
  return l;
}

SlamSnapshot::Point randomPoint(int id, std::mt19937_64 &rng) {
  std::uniform_real_distribution<double> u(-20, 20), c(1e-6, 1e-3);
  SlamSnapshot::Point p;
  p.id = id;
  p.signature = id % 3 == 0 ? -1 : id;
  p.position = {u(rng), u(rng)};
  p.covariance << c(rng), 0, 0, c(rng);
  return p;
}

SlamSnapshot::Plane randomPlane(int id, std::mt19937_64 &rng) {
  std::uniform_real_distribution<double> u(-20, 20), c(1e-6, 1e-3);
  SlamSnapshot::Plane p;
  p.id = id;
  p.params = {std::abs(u(rng)), std::uniform_real_distribution<double>(-3, 3)(rng), std::uniform_real_distribution<double>(0, 3)(rng)};
  p.covariance = Eigen::Matrix3d::Identity() * c(rng);
  const int corners = std::uniform_int_distribution<int>(0, 16)(rng);  // above 12 gets cut
  for (int k = 0; k < corners; ++k) p.boundary.emplace_back(u(rng), u(rng), u(rng) / 10);
  return p;
}

/// A random edit of the map: some features move, some appear, some go.
void mutate(SlamSnapshot &map, int &nextId, std::mt19937_64 &rng) {
  std::uniform_real_distribution<double> coin(0, 1);
  for (auto &l : map.lines)
    if (coin(rng) < 0.2) {
      l.params.x() += 0.05;
      l.segment.b.x() += coin(rng) < 0.5 ? 0.3 : 0.001;  // sometimes only below the tolerance
    }
  for (auto &p : map.points)
    if (coin(rng) < 0.2) p.position.y() -= 0.02;
  for (auto &p : map.planes)
    if (coin(rng) < 0.2) p.covariance *= 2;
  std::erase_if(map.lines, [&](const auto &) { return coin(rng) < 0.05; });
  std::erase_if(map.points, [&](const auto &) { return coin(rng) < 0.05; });
  std::erase_if(map.planes, [&](const auto &) { return coin(rng) < 0.05; });
  const int add = std::uniform_int_distribution<int>(0, 12)(rng);
  for (int i = 0; i < add; ++i) {
    const double k = coin(rng);
    if (k < 0.6)
      map.lines.push_back(randomLine(nextId++, rng));
    else if (k < 0.85)
      map.points.push_back(randomPoint(nextId++, rng));
    else
      map.planes.push_back(randomPlane(nextId++, rng));
  }
}

/// Exact equality, value by value.
bool identical(const SlamSnapshot &a, const SlamSnapshot &b, QString *why) {
  auto fail = [&](const QString &w) {
    *why = w;
    return false;
  };
  if (a.lines.size() != b.lines.size() || a.points.size() != b.points.size() || a.planes.size() != b.planes.size())
    return fail(QStringLiteral("sizes %1/%2/%3 vs %4/%5/%6")
                    .arg(a.lines.size()).arg(a.points.size()).arg(a.planes.size())
                    .arg(b.lines.size()).arg(b.points.size()).arg(b.planes.size()));
  for (std::size_t i = 0; i < a.lines.size(); ++i) {
    const auto &x = a.lines[i], &y = b.lines[i];
    if (x.id != y.id || x.params != y.params || x.covariance != y.covariance || x.segment.a != y.segment.a || x.segment.b != y.segment.b)
      return fail(QStringLiteral("line %1 differs").arg(x.id));
  }
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const auto &x = a.points[i], &y = b.points[i];
    if (x.id != y.id || x.signature != y.signature || x.position != y.position || x.covariance != y.covariance)
      return fail(QStringLiteral("point %1 differs").arg(x.id));
  }
  for (std::size_t i = 0; i < a.planes.size(); ++i) {
    const auto &x = a.planes[i], &y = b.planes[i];
    if (x.id != y.id || x.params != y.params || x.covariance != y.covariance || x.boundary != y.boundary)
      return fail(QStringLiteral("plane %1 differs").arg(x.id));
  }
  return true;
}

/// A seeded unreliable channel of frames: loses, duplicates, holds back (reorders) and
/// truncates; what comes out goes through the real framer and codec.
class Channel {
 public:
  Channel(uint64_t seed, double loss, double duplicate, double reorder, double truncate)
      : rng_(seed), loss_(loss), dup_(duplicate), reorder_(reorder), truncate_(truncate) {}

  void send(const CenterMessage &m, uint8_t src, uint8_t dst) {
    const EncodeResult e = encodeMessage(m, src, dst);
    if (!e.ok()) qFatal("encode: %s", e.error.c_str());
    if (e.packet.payloadSize > frame::kMaxPayload) qFatal("payload over the limit");
    std::vector<uint8_t> bytes = buildFrame(e.packet);
    ++sent;
    if (coin() < loss_) return;
    if (coin() < truncate_) bytes.resize(std::uniform_int_distribution<std::size_t>(0, bytes.size() - 1)(rng_));
    const int copies = coin() < dup_ ? 2 : 1;
    for (int i = 0; i < copies; ++i) {
      if (coin() < reorder_)
        held_.push_back(bytes);
      else
        queue_.push_back(bytes);
    }
  }

  /// Everything due now, decoded; held datagrams are released behind the others.
  std::vector<CenterMessage> deliver() {
    std::vector<CenterMessage> out;
    for (auto &h : held_)
      if (coin() < 0.5) queue_.push_back(std::move(h)), h.clear();
    std::erase_if(held_, [](const auto &h) { return h.empty(); });
    for (const auto &bytes : queue_) {
      // One datagram = one framer run, as a UDP receiver does.
      PacketFramer framer;
      CallbackSink sink([&](const Packet &p, uint64_t) {
        DecodeResult d = decodeMessage(p);
        if (d.ok())
          out.push_back(std::move(*d.message));
        else
          ++undecodable;
      });
      framer.feed(bytes, sink);
      framer.finish(sink);
      if (framer.stats().packets == 0) ++refused;
    }
    queue_.clear();
    return out;
  }

  uint64_t sent = 0, refused = 0, undecodable = 0;

 private:
  double coin() { return std::uniform_real_distribution<double>(0, 1)(rng_); }
  std::mt19937_64 rng_;
  double loss_, dup_, reorder_, truncate_;
  std::deque<std::vector<uint8_t>> queue_, held_;
};

struct Run {
  LocalMapSender sender;
  LocalMapReceiver receiver;
  Channel up, down;
  double now = 0;
  uint64_t increases = 0;

  Run(MapTransferOptions o, uint64_t seed, double faults)
      : sender(o), receiver(o), up(seed, faults, faults, faults, faults / 2), down(seed + 1, faults, faults, faults, faults / 2) {}

  void step() {
    now += 0.1;
    for (const auto &f : sender.packetsToSend(now)) up.send(f, 7, kCenterId);
    for (auto &m : up.deliver()) {
      const uint32_t before = receiver.version();
      const ReceiverReply r = receiver.accept(std::get<LocalMapFragment>(m), now);
      if (receiver.version() < before) qFatal("the center's version went back");
      if (receiver.version() > before) ++increases;
      down.send(r.ack, kCenterId, 7);
      if (r.fullMap) down.send(*r.fullMap, kCenterId, 7);
    }
    for (auto &m : down.deliver()) {
      if (auto *ack = std::get_if<MapAck>(&m)) sender.onAck(*ack);
      if (std::holds_alternative<RequestFullMap>(m)) sender.onFullMapRequested();
    }
  }
  bool settled() const { return sender.idle() && receiver.version() == sender.ackedVersion(); }
};

void runThroughFaults(MapTransferOptions options, uint64_t seed, double faults, int deltas, bool exact) {
  std::mt19937_64 rng(seed);
  SlamSnapshot map;
  int nextId = 0;
  Run run(options, seed * 7 + 1, faults);
  uint32_t heldAtRestart = 0;
  for (int d = 0; d < deltas; ++d) {
    mutate(map, nextId, rng);
    run.sender.setMap(map);
    for (int k = 0; k < 5; ++k) run.step();  // the next delta comes before this one is through
    if (d == deltas / 2) {  // the center restarts halfway: recovered by a full map
      heldAtRestart = run.receiver.version();
      run.receiver.reset();
    }
  }
  for (int k = 0; k < 3000 && !run.settled(); ++k) run.step();
  QVERIFY2(run.settled(), qPrintable(QStringLiteral("not settled: sender pending %1, acked %2, center %3")
                                         .arg(run.sender.pendingVersion())
                                         .arg(run.sender.ackedVersion())
                                         .arg(run.receiver.version())));
  QString why;
  QVERIFY2(identical(run.receiver.map(), run.sender.ackedMap(), &why), qPrintable(why));
  const SlamSnapshot truth = wireQuantized(map);
  if (exact) QVERIFY2(identical(run.receiver.map(), truth, &why), qPrintable(why));
  // Within the tolerances of the newest map, feature for feature.
  QCOMPARE(run.receiver.map().lines.size(), truth.lines.size());
  for (std::size_t i = 0; i < truth.lines.size(); ++i)
    QVERIFY((run.receiver.map().lines[i].segment.b - truth.lines[i].segment.b).norm() <= options.positionTolerance + 1e-12);
  // Nothing applied twice: every application raised the version.
  QCOMPARE(run.increases, run.receiver.counters().versionsApplied);
  const auto &rc = run.receiver.counters();
  if (faults > 0) {
    QVERIFY(rc.duplicates > 0);
    QVERIFY(rc.stale > 0);
    QVERIFY(run.up.refused + run.up.undecodable > 0);
    QVERIFY(run.sender.counters().fragmentsResent > 0);
  }
  // Recovery from the restart is checked by the map above; a full map was asked for unless the
  // version in flight then was the first full map (aGapAsksForAFullMap tests the request itself).
  QVERIFY(heldAtRestart > 0);
  qInfo("seed %llu faults %.2f: %llu versions, %llu applied, %llu fragments in (%llu duplicate, %llu stale), %llu resent, "
        "%llu full requests, %llu datagrams refused by the framer",
        static_cast<unsigned long long>(seed), faults, static_cast<unsigned long long>(run.sender.counters().versions),
        static_cast<unsigned long long>(rc.versionsApplied), static_cast<unsigned long long>(rc.fragments),
        static_cast<unsigned long long>(rc.duplicates), static_cast<unsigned long long>(rc.stale),
        static_cast<unsigned long long>(run.sender.counters().fragmentsResent), static_cast<unsigned long long>(rc.fullRequests),
        static_cast<unsigned long long>(run.up.refused + run.down.refused));
}

SlamSnapshot sampleMap(int lines) {
  std::mt19937_64 rng(3);
  SlamSnapshot m;
  for (int i = 0; i < lines; ++i) m.lines.push_back(randomLine(i, rng));
  return m;
}

LocalMapFragment only(const std::vector<LocalMapFragment> &v) {
  if (v.size() != 1) qFatal("expected one fragment, got %zu", v.size());
  return v.front();
}

}  // namespace

class TestMapTransfer : public QObject {
  Q_OBJECT
 private slots:
  void throughAFaultyChannel_data() {
    QTest::addColumn<uint64_t>("seed");
    QTest::addColumn<double>("faults");
    QTest::addColumn<bool>("exact");
    QTest::newRow("clean") << uint64_t{1} << 0.0 << false;
    QTest::newRow("20% faults") << uint64_t{2} << 0.2 << false;
    QTest::newRow("20% faults, no tolerance") << uint64_t{3} << 0.2 << true;
    QTest::newRow("35% faults") << uint64_t{4} << 0.35 << false;
    for (uint64_t seed = 10; seed < 30; ++seed)
      QTest::addRow("25%% faults, seed %llu", static_cast<unsigned long long>(seed)) << seed << 0.25 << (seed % 2 == 0);
  }
  void throughAFaultyChannel() {
    QFETCH(uint64_t, seed);
    QFETCH(double, faults);
    QFETCH(bool, exact);
    MapTransferOptions o;
    if (exact) o.positionTolerance = o.angleTolerance = o.covarianceTolerance = 0.0;
    runThroughFaults(o, seed, faults, 60, exact);
  }

  void deltasCarryOnlyWhatChangedBeyondTheTolerance() {
    LocalMapSender sender;
    LocalMapReceiver receiver;
    SlamSnapshot map = sampleMap(20);
    QVERIFY(sender.setMap(map));
    auto fragments = sender.packetsToSend(0);
    QCOMPARE(fragments.size(), std::size_t{4});  // 6 lines of 38 bytes per fragment
    QCOMPARE(fragments.front().baseVersion, 0u);
    ReceiverReply reply;
    for (const auto &f : fragments) reply = receiver.accept(f, 0);
    QCOMPARE(receiver.version(), 1u);
    sender.onAck(reply.ack);
    QCOMPARE(sender.ackedVersion(), 1u);
    QVERIFY(sender.idle());

    map.lines[4].segment.a.x() += 0.001;  // below the 5 mm tolerance
    QVERIFY(!sender.setMap(map));
    map.lines[4].params.y() += 0.01;
    map.lines.erase(map.lines.begin() + 7);
    QVERIFY(sender.setMap(map));
    const LocalMapFragment delta = only(sender.packetsToSend(1));
    QCOMPARE(delta.baseVersion, 1u);
    QCOMPARE(delta.version, 2u);
    QCOMPARE(delta.lines.size(), std::size_t{1});
    QCOMPARE(delta.lines.front().id, 4);
    QCOMPARE(delta.removed, (std::vector<RemovedFeature>{{slam::FeatureKind::Line, 7}}));
    sender.onAck(receiver.accept(delta, 1).ack);
    QCOMPARE(receiver.map().lines.size(), std::size_t{19});
    QString why;
    QVERIFY2(identical(receiver.map(), sender.ackedMap(), &why), qPrintable(why));
  }

  void unacknowledgedFragmentsAreResentWithBackoff() {
    MapTransferOptions o;
    o.resendTimeout = 1.0;
    o.maxResendTimeout = 4.0;
    LocalMapSender sender(o);
    sender.setMap(sampleMap(8));
    QCOMPARE(sender.packetsToSend(0).size(), std::size_t{2});
    QVERIFY(sender.packetsToSend(0.9).empty());
    QCOMPARE(sender.packetsToSend(1.0).size(), std::size_t{2});
    QVERIFY(sender.packetsToSend(2.9).empty());  // doubled: 2 s
    // The center holds fragment 1 of version 1: only fragment 0 is resent.
    sender.onAck(MapAck{0, 1, 0, {false, true}});
    const auto again = sender.packetsToSend(3.0);
    QCOMPARE(again.size(), std::size_t{1});
    QCOMPARE(again.front().fragment, uint16_t{0});
    QVERIFY(sender.packetsToSend(6.9).empty());  // 4 s
    QCOMPARE(sender.packetsToSend(7.0).size(), std::size_t{1});
    QVERIFY(sender.packetsToSend(10.9).empty());  // capped at 4 s
    QCOMPARE(sender.packetsToSend(11.0).size(), std::size_t{1});
    QCOMPARE(sender.counters().fragmentsResent, 5ull);
  }

  void outOfOrderAndDuplicatedFragmentsApplyOnce() {
    LocalMapSender sender;
    LocalMapReceiver receiver;
    sender.setMap(sampleMap(20));
    auto f = sender.packetsToSend(0);
    QCOMPARE(receiver.accept(f[3], 0).ack.held, (std::vector<bool>{false, false, false, true}));
    receiver.accept(f[1], 0);
    receiver.accept(f[3], 0);
    const MapAck partial = receiver.accept(f[0], 0).ack;
    QCOMPARE(partial.firstFragment, uint16_t{2});
    QCOMPARE(partial.held, (std::vector<bool>{false, true}));
    QCOMPARE(receiver.version(), 0u);
    receiver.accept(f[2], 0);
    QCOMPARE(receiver.version(), 1u);
    for (const auto &x : f) receiver.accept(x, 0);
    QCOMPARE(receiver.counters().versionsApplied, 1ull);
    QCOMPARE(receiver.counters().duplicates, 1ull);
    QCOMPARE(receiver.counters().stale, 4ull);
  }

  void aGapAsksForAFullMap() {
    LocalMapSender sender;
    LocalMapReceiver receiver;
    SlamSnapshot map = sampleMap(3);
    sender.setMap(map);
    sender.onAck(receiver.accept(only(sender.packetsToSend(0)), 0).ack);
    receiver.reset();  // the center restarted
    map.lines[0].params.x() += 1;
    sender.setMap(map);
    const ReceiverReply r = receiver.accept(only(sender.packetsToSend(1)), 1);
    QVERIFY(r.fullMap);
    QVERIFY(r.fullMap->reason == FullMapReason::Gap);
    QVERIFY(!receiver.accept(only(sender.packetsToSend(2)), 1.5).fullMap);  // at most one per interval
    sender.onFullMapRequested();
    const LocalMapFragment full = only(sender.packetsToSend(3));
    QCOMPARE(full.baseVersion, 0u);
    QCOMPARE(full.lines.size(), std::size_t{3});
    sender.onAck(receiver.accept(full, 3).ack);
    QCOMPARE(receiver.version(), full.version);
    QVERIFY(sender.idle());
    QString why;
    QVERIFY2(identical(receiver.map(), wireQuantized(map), &why), qPrintable(why));
    QCOMPARE(receiver.counters().fullRequests, 1ull);
  }

  void incompleteVersionsTimeOut() {
    MapTransferOptions o;
    o.reassemblyTimeout = 5;
    LocalMapSender sender(o);
    LocalMapReceiver receiver(o);
    sender.setMap(sampleMap(20));
    const auto f = sender.packetsToSend(0);
    receiver.accept(f[0], 0);
    receiver.expire(5.0);
    QCOMPARE(receiver.counters().reassemblyTimeouts, 0ull);
    receiver.expire(5.1);
    QCOMPARE(receiver.counters().reassemblyTimeouts, 1ull);
    for (std::size_t i = 1; i < f.size(); ++i) receiver.accept(f[i], 6);
    QCOMPARE(receiver.version(), 0u);  // fragment 0 went with the timeout
    receiver.accept(f[0], 7);
    QCOMPARE(receiver.version(), 1u);
  }

  void reassemblyIsBounded() {
    MapTransferOptions o;
    o.maxPendingVersions = 2;
    LocalMapReceiver receiver(o);
    LocalMapFragment f;
    f.fragmentCount = 3;
    for (uint32_t v = 1; v <= 5; ++v) {
      f.version = v;
      receiver.accept(f, 0);
    }
    QCOMPARE(receiver.counters().reassemblyTimeouts, 3ull);  // versions 1-3 made room for 4 and 5
    f.version = 2;  // older than both: not stored
    receiver.accept(f, 0);
    QCOMPARE(receiver.counters().reassemblyTimeouts, 4ull);
    f.version = 5;
    f.fragment = 1;
    receiver.accept(f, 0);
    f.fragment = 2;
    receiver.accept(f, 0);
    QCOMPARE(receiver.version(), 5u);
  }

  void aRestartedSenderNumbersPastWhatTheCenterHolds() {
    LocalMapReceiver receiver;
    {
      LocalMapSender before({}, 57);
      before.setMap(sampleMap(2));
      receiver.accept(only(before.packetsToSend(0)), 0);
    }
    QCOMPARE(receiver.version(), 57u);
    LocalMapSender after;  // starts at 1 again
    const SlamSnapshot map = sampleMap(4);
    after.setMap(map);
    for (int round = 0; round < 4 && !after.idle(); ++round)
      for (const auto &f : after.packetsToSend(round * 10.0)) after.onAck(receiver.accept(f, round * 10.0).ack);
    QVERIFY(after.idle());
    QVERIFY(receiver.version() > 57u);
    QString why;
    QVERIFY2(identical(receiver.map(), wireQuantized(map), &why), qPrintable(why));
  }

  void featuresTheWireCannotCarryAreRefusedAndCounted() {
    SlamSnapshot map = sampleMap(2);
    map.lines[1].id = -3;
    map.lines[0].segment.a.x() = std::nan("");
    LocalMapSender sender;
    sender.setMap(map);
    QCOMPARE(sender.counters().featuresRefused, 2ull);
    QVERIFY2(QString::fromStdString(sender.lastError()).contains("negative"), sender.lastError().c_str());
    std::vector<std::string> problems;
    SlamSnapshot::Plane big;
    big.id = 1;
    for (int k = 0; k < 40; ++k) big.boundary.emplace_back(std::cos(k * 0.157), std::sin(k * 0.157), 0);
    SlamSnapshot withPlane;
    withPlane.planes = {big};
    const SlamSnapshot q = wireQuantized(withPlane, &problems);
    QVERIFY(problems.empty());
    QCOMPARE(q.planes.front().boundary.size(), kMaxPlaneCorners);
  }
};

QTEST_APPLESS_MAIN(TestMapTransfer)
#include "test_map_transfer.moc"
