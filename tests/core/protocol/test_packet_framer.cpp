// PacketFramer: SPEC §2 receiving rules, chunking, resynchronisation, counting.
#include "protocol/packet_framer.h"

#include <QtTest>

#include <random>

using namespace cairn;

namespace {

struct Collected {
  std::vector<Packet> packets;
  std::vector<uint64_t> offsets;
  std::vector<Rejection> rejections;
  CallbackSink sink{[this](const Packet &p, uint64_t off) {
                      packets.push_back(p);
                      offsets.push_back(off);
                    },
                    [this](const Rejection &r) { rejections.push_back(r); }};
  std::size_t count(RejectReason r) const {
    return static_cast<std::size_t>(
        std::count_if(rejections.begin(), rejections.end(), [r](const Rejection &x) { return x.reason == r; }));
  }
};

std::vector<uint8_t> frameOf(PacketKind kind, uint8_t dst, uint8_t src, uint8_t type, std::vector<uint8_t> payload) {
  return buildFrame(kind, dst, src, type, payload);
}

// Feeds `stream` to `framer` `chunk` bytes at a time, then finishes it.
void feedInChunks(PacketFramer &framer, const std::vector<uint8_t> &stream, std::size_t chunk, Collected &c) {
  for (std::size_t pos = 0; pos < stream.size(); pos += chunk)
    framer.feed(std::span(stream).subspan(pos, std::min(chunk, stream.size() - pos)), c.sink);
  framer.finish(c.sink);
}

void append(std::vector<uint8_t> &to, const std::vector<uint8_t> &bytes) { to.insert(to.end(), bytes.begin(), bytes.end()); }

// The obviously correct reference: at each position, take a complete valid frame or move one byte on.
std::vector<std::pair<uint64_t, std::vector<uint8_t>>> referenceScan(const std::vector<uint8_t> &s) {
  std::vector<std::pair<uint64_t, std::vector<uint8_t>>> found;
  std::size_t pos = 0;
  while (pos + 1 < s.size()) {
    const uint8_t h = s[pos];
    if ((h == 0x2A || h == 0x23) && s[pos + 1] == h && pos + 4 <= s.size()) {
      const std::size_t size = s[pos + 3];
      const std::size_t len = size + 5;
      if (size >= 2 && pos + len <= s.size()) {
        unsigned sum = 0;
        for (std::size_t i = pos + 2; i < pos + len - 1; ++i) sum += s[i];
        if (static_cast<uint8_t>(sum) == s[pos + len - 1]) {
          found.emplace_back(pos,
                             std::vector<uint8_t>(s.begin() + static_cast<long>(pos), s.begin() + static_cast<long>(pos + len)));
          pos += len;
          continue;
        }
      }
    }
    ++pos;
  }
  return found;
}

}  // namespace

class TestPacketFramer : public QObject {
  Q_OBJECT
 private slots:
  void buildsTheFrameOfTheSpec() {
    const auto f = frameOf(PacketKind::Command, 7, 254, 0x51, {0x06});
    const std::vector<uint8_t> expected{0x23, 0x23, 7, 3, 254, 0x51, 0x06, static_cast<uint8_t>(7 + 3 + 254 + 0x51 + 6)};
    QCOMPARE(f, expected);
    QVERIFY(buildFrame(PacketKind::Report, 1, 2, 3, std::vector<uint8_t>(254, 0)).empty());
  }

  void acceptsPacketsInAnyChunking() {
    std::vector<uint8_t> stream;
    for (int i = 0; i < 20; ++i)
      append(stream, frameOf(PacketKind::Report, 0, static_cast<uint8_t>(i + 1), 0x36,
                             std::vector<uint8_t>(static_cast<std::size_t>(i * 12), static_cast<uint8_t>(i))));
    for (std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{7}, std::size_t{64}, stream.size()}) {
      PacketFramer framer;
      Collected c;
      feedInChunks(framer, stream, chunk, c);
      QCOMPARE(c.packets.size(), std::size_t{20});
      for (int i = 0; i < 20; ++i) {
        QCOMPARE(c.packets[static_cast<std::size_t>(i)].src, uint8_t(i + 1));
        QCOMPARE(c.packets[static_cast<std::size_t>(i)].payloadSize, uint8_t(i * 12));
      }
      QCOMPARE(c.rejections.size(), std::size_t{0});
      QCOMPARE(framer.stats().packets, uint64_t{20});
      QCOMPARE(framer.stats().bytes, uint64_t(stream.size()));
    }
  }

  void skipsGarbageAndCountsIt() {
    std::vector<uint8_t> stream{0x00, 0x11, 0x2A, 0x05, 0x23};
    const auto good = frameOf(PacketKind::Report, 0, 3, 0x01, {1, 2, 3});
    append(stream, good);
    PacketFramer framer;
    Collected c;
    framer.feed(stream, c.sink);
    framer.finish(c.sink);
    QCOMPARE(c.packets.size(), std::size_t{1});
    QCOMPARE(c.offsets[0], uint64_t{5});
    QCOMPARE(c.count(RejectReason::Garbage), std::size_t{1});
    QCOMPARE(framer.stats().garbageBytes, uint64_t{5});
  }

  void findsAGoodPacketStartingInsideABadOne() {
    // A frame whose size claims 40 bytes, with a real frame starting two bytes after its header.
    auto inner = frameOf(PacketKind::Report, 0, 9, 0x32, {10, 20, 30});
    std::vector<uint8_t> stream{0x2A, 0x2A, 0x00, 40};
    append(stream, inner);
    stream.resize(stream.size() + 40, 0x55);  // the bogus frame's "rest", checksum wrong
    append(stream, frameOf(PacketKind::Report, 0, 9, 0x33, {}));
    for (std::size_t chunk : {std::size_t{1}, std::size_t{5}, stream.size()}) {
      PacketFramer framer;
      Collected c;
      feedInChunks(framer, stream, chunk, c);
      QCOMPARE(c.packets.size(), std::size_t{2});
      QCOMPARE(c.packets[0].type, uint8_t{0x32});
      QCOMPARE(c.offsets[0], uint64_t{4});
      QCOMPARE(c.packets[1].type, uint8_t{0x33});
      QCOMPARE(c.count(RejectReason::BadChecksum), std::size_t{1});
      QCOMPARE(framer.stats().rejectedCount(RejectReason::BadChecksum), uint64_t{1});
    }
  }

  void rejectsImpossibleSizes() {
    std::vector<uint8_t> stream{0x23, 0x23, 0x01, 0x00, 0x23, 0x23, 0x01, 0x01, 0x05};
    append(stream, frameOf(PacketKind::Command, 1, 254, 0x53, {0, 0, 0, 0}));
    PacketFramer framer;
    Collected c;
    framer.feed(stream, c.sink);
    QCOMPARE(c.count(RejectReason::BadSize), std::size_t{2});
    QCOMPARE(c.packets.size(), std::size_t{1});
    QVERIFY(c.packets[0].kind == PacketKind::Command);
  }

  void filtersByDestination() {
    FramerOptions o;
    o.filterDestination = true;
    o.ownId = 5;
    PacketFramer framer(o);
    Collected c;
    std::vector<uint8_t> stream;
    append(stream, frameOf(PacketKind::Command, 5, 254, 0x51, {1}));
    append(stream, frameOf(PacketKind::Command, 6, 254, 0x51, {1}));
    append(stream, frameOf(PacketKind::Command, 0, 254, 0x51, {1}));
    framer.feed(stream, c.sink);
    QCOMPARE(c.packets.size(), std::size_t{2});
    QCOMPARE(c.packets[0].dst, uint8_t{5});
    QCOMPARE(c.packets[1].dst, uint8_t{0});
    QCOMPARE(c.count(RejectReason::WrongDestination), std::size_t{1});
    QCOMPARE(c.rejections.size(), std::size_t{1});  // the skipped frame is not garbage
  }

  void filtersByDirection() {
    FramerOptions o;
    o.acceptCommands = false;
    PacketFramer framer(o);
    Collected c;
    std::vector<uint8_t> stream;
    append(stream, frameOf(PacketKind::Command, 5, 254, 0x51, {1}));
    append(stream, frameOf(PacketKind::Report, 254, 5, 0x16, {1}));
    framer.feed(stream, c.sink);
    QCOMPARE(c.packets.size(), std::size_t{1});
    QVERIFY(c.packets[0].kind == PacketKind::Report);
    QCOMPARE(c.count(RejectReason::UnexpectedKind), std::size_t{1});
  }

  void truncatedTailIsRescannedAtTheEnd() {
    // A header claiming 200 bytes at the end of the stream hides a complete frame.
    std::vector<uint8_t> stream{0x2A, 0x2A, 0x00, 200};
    append(stream, frameOf(PacketKind::Report, 0, 2, 0x31, {4, 4}));
    PacketFramer framer;
    Collected c;
    framer.feed(stream, c.sink);
    QCOMPARE(c.packets.size(), std::size_t{0});  // still waiting for 200 bytes
    QVERIFY(framer.bufferedBytes() > 0);
    framer.finish(c.sink);
    QCOMPARE(c.packets.size(), std::size_t{1});
    QCOMPARE(c.count(RejectReason::Truncated), std::size_t{1});
  }

  // Issue 20: a frame cut off by the end of the stream was counted twice, as truncated and
  // (its bytes, rescanned after the header) as garbage; a bad-checksum frame likewise. A
  // byte is counted once: in its rejected frame, or in a garbage run outside any.
  void aRejectedFrameIsNotGarbageToo() {
    for (std::size_t chunk : {std::size_t{1}, std::size_t{3}, std::size_t{64}}) {
      auto cut = frameOf(PacketKind::Report, 254, 9, 0x01, {1, 1, 0, 0, 0xFF, 0xFF, 0, 0, 20, 0});
      cut.resize(8);  // header, dst, size, src, type and two payload bytes: the rest never came
      PacketFramer framer;
      Collected c;
      feedInChunks(framer, cut, chunk, c);
      QCOMPARE(c.rejections.size(), std::size_t{1});
      QCOMPARE(c.count(RejectReason::Truncated), std::size_t{1});
      QCOMPARE(c.rejections[0].length, uint32_t{8});
      QCOMPARE(framer.stats().rejectedCount(RejectReason::Garbage), uint64_t{0});
      QCOMPARE(framer.stats().garbageBytes, uint64_t{0});

      // A bad checksum, then noise: the noise alone is garbage.
      auto bad = frameOf(PacketKind::Report, 254, 9, 0x36, {1, 2, 3});
      bad.back() = static_cast<uint8_t>(bad.back() + 1);
      std::vector<uint8_t> stream = bad;
      append(stream, {0x00, 0x11, 0x12});
      append(stream, frameOf(PacketKind::Report, 254, 9, 0x36, {4, 5, 6}));
      PacketFramer framer2;
      Collected c2;
      feedInChunks(framer2, stream, chunk, c2);
      QCOMPARE(c2.packets.size(), std::size_t{1});
      QCOMPARE(c2.count(RejectReason::BadChecksum), std::size_t{1});
      QCOMPARE(c2.count(RejectReason::Garbage), std::size_t{1});
      QCOMPARE(framer2.stats().garbageBytes, uint64_t{3});
    }
  }

  void aMillionBytesOfNoiseWithPacketsEmbedded() {
    std::mt19937 rng(20261214);
    std::uniform_int_distribution<int> byte(0, 255);
    std::vector<uint8_t> stream;
    std::vector<std::vector<uint8_t>> embedded;
    std::size_t corrupted = 0;
    while (stream.size() < 1'000'000) {
      const int noise = std::uniform_int_distribution<int>(0, 400)(rng);
      for (int i = 0; i < noise; ++i) stream.push_back(static_cast<uint8_t>(byte(rng)));
      std::vector<uint8_t> payload(static_cast<std::size_t>(std::uniform_int_distribution<int>(0, 253)(rng)));
      for (auto &b : payload) b = static_cast<uint8_t>(byte(rng));
      auto f = frameOf(byte(rng) < 128 ? PacketKind::Report : PacketKind::Command, static_cast<uint8_t>(byte(rng)),
                       static_cast<uint8_t>(byte(rng)), static_cast<uint8_t>(byte(rng)), payload);
      if (byte(rng) < 26) {  // ~10 % corrupted: one byte after the header changed
        const std::size_t at =
            2 + static_cast<std::size_t>(std::uniform_int_distribution<int>(0, static_cast<int>(f.size()) - 3)(rng));
        f[at] = static_cast<uint8_t>(f[at] + 1 + byte(rng) % 255);
        ++corrupted;
      } else {
        embedded.push_back(f);
      }
      append(stream, f);
    }
    const auto expected = referenceScan(stream);

    PacketFramer framer;
    std::vector<std::pair<uint64_t, std::vector<uint8_t>>> got;
    CallbackSink sink([&](const Packet &p, uint64_t off) { got.emplace_back(off, buildFrame(p)); });
    std::size_t pos = 0;
    while (pos < stream.size()) {
      const std::size_t n =
          std::min<std::size_t>(static_cast<std::size_t>(std::uniform_int_distribution<int>(1, 4096)(rng)), stream.size() - pos);
      framer.feed(std::span(stream).subspan(pos, n), sink);
      pos += n;
    }
    framer.finish(sink);

    QCOMPARE(got.size(), expected.size());
    QVERIFY(got == expected);  // every valid frame, no invalid one, at the right offsets
    std::size_t recovered = 0;
    for (const auto &e : embedded)
      recovered += std::any_of(got.begin(), got.end(), [&](const auto &g) { return g.second == e; }) ? 1 : 0;
    QCOMPARE(recovered, embedded.size());
    QVERIFY(corrupted > 100);
    QVERIFY(framer.stats().rejectedCount(RejectReason::BadChecksum) >= corrupted / 2);
  }
};

QTEST_APPLESS_MAIN(TestPacketFramer)
#include "test_packet_framer.moc"
