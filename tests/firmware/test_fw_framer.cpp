// The firmware's streaming receiver: chunking, resynchronisation, destination filter
// and rejection counts (SPEC §2, docs/protocol.md).
#include <QtTest>

#include "fake_robot.h"

namespace {
struct Collected {
  std::vector<cr_packet> packets;
  std::vector<std::vector<uint8_t>> payloads;
};

void collect(void *ctx, const cr_packet *p) {
  auto *c = static_cast<Collected *>(ctx);
  c->packets.push_back(*p);
  c->payloads.emplace_back(p->payload, p->payload + p->payload_length);
}

// A command receiver for robot 5 (the firmware's framer) and what it handed on.
struct Receiver : Collected {
  cr_framer f;
  Receiver() { cr_framer_init(&f, CR_HEADER_COMMAND, 5); }
  void feed(const uint8_t *bytes, size_t n) { cr_framer_feed(&f, bytes, n, collect, static_cast<Collected *>(this)); }
  void feed(const std::vector<uint8_t> &bytes) { feed(bytes.data(), bytes.size()); }
  // A live link: bytes stamped with their arrival time.
  void feedAt(uint32_t ms, const std::vector<uint8_t> &bytes) {
    cr_framer_feed_at(&f, ms, bytes.data(), bytes.size(), collect, static_cast<Collected *>(this));
  }
  void idle(uint32_t ms) { cr_framer_idle(&f, ms, collect, static_cast<Collected *>(this)); }
  void resync() { cr_framer_resync(&f, collect, static_cast<Collected *>(this)); }
};

// A header whose size byte claims the largest frame: without a gap timeout it swallows
// the next 259 bytes.
const std::vector<uint8_t> strayHeader = {0x23, 0x23, 5, 0xFF};

std::vector<uint8_t> concat(std::initializer_list<std::vector<uint8_t>> parts) {
  std::vector<uint8_t> out;
  for (const auto &p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}
}  // namespace

class TestFwFramer : public QObject {
  Q_OBJECT
 private slots:
  void buildsTheDocumentedFrame() {
    uint8_t out[CR_MAX_FRAME];
    const uint8_t payload[] = {6};
    uint16_t n = cr_frame_build(out, CR_HEADER_COMMAND, 5, 254, 0x51, payload, 1);
    QCOMPARE(n, uint16_t(8));
    const uint8_t expected[] = {0x23, 0x23, 5, 3, 254, 0x51, 6, uint8_t(5 + 3 + 254 + 0x51 + 6)};
    QVERIFY(std::memcmp(out, expected, 8) == 0);
    QCOMPARE(cr_frame_build(out, CR_HEADER_REPORT, 0, 5, 1, nullptr, 254), uint16_t(0));  // too long
  }

  void acceptsAnyChunking() {
    const auto frame = commandFrame(5, 0x53, {0x2C, 0x01, 0xF4, 0xFF});
    const auto stream = concat({frame, frame, frame});
    for (size_t chunk = 1; chunk <= stream.size(); ++chunk) {
      Receiver c;
      for (size_t i = 0; i < stream.size(); i += chunk) c.feed(stream.data() + i, std::min(chunk, stream.size() - i));
      QCOMPARE(c.packets.size(), size_t(3));
      QCOMPARE(c.payloads[2], (std::vector<uint8_t>{0x2C, 0x01, 0xF4, 0xFF}));
      QCOMPARE(int(c.packets[0].type), 0x53);
      QCOMPARE(int(c.packets[0].src), 254);
      QCOMPARE(c.f.stats.accepted, uint32_t(3));
      QCOMPARE(c.f.stats.garbage, uint32_t(0));
    }
  }

  void skipsGarbageAndCountsIt() {
    const auto frame = commandFrame(5, 0x51, {3});
    const auto stream = concat({{0x00, 0x11, 0x23, 0x42, 0x2A, 0x2A}, frame});
    Receiver c;
    c.feed(stream);
    QCOMPARE(c.packets.size(), size_t(1));
    QCOMPARE(c.f.stats.garbage, uint32_t(6));
  }

  void findsAGoodFrameInsideABadChecksumFrame() {
    // A frame whose size claims 20 bytes and swallows a complete good frame; its
    // checksum fails, and the scan must resume inside it and find the good one.
    const auto good = commandFrame(5, 0x54, {1});
    std::vector<uint8_t> stream = {0x23, 0x23, 5, 20, 254, 0x53};
    stream.insert(stream.end(), good.begin(), good.end());
    while (stream.size() < 25) stream.push_back(0x00);
    stream.push_back(0xEE);  // wrong checksum
    Receiver c;
    for (uint8_t b : stream) c.feed(&b, 1);
    QCOMPARE(c.packets.size(), size_t(1));
    QCOMPARE(int(c.packets[0].type), 0x54);
    QCOMPARE(c.payloads[0], std::vector<uint8_t>{1});
    QCOMPARE(c.f.stats.bad_checksum, uint32_t(1));
  }

  void rejectsImpossibleSizesAndResumes() {
    const auto good = commandFrame(5, 0x51, {2});
    for (uint8_t size : {uint8_t(0), uint8_t(1)}) {
      const auto stream = concat({{0x23, 0x23, 5, size}, good});
      Receiver c;
      c.feed(stream);
      QCOMPARE(c.packets.size(), size_t(1));
      QCOMPARE(c.f.stats.bad_size, uint32_t(1));
    }
  }

  void filtersByDestination() {
    const auto stream =
        concat({commandFrame(9, 0x51, {1}), commandFrame(5, 0x51, {2}), commandFrame(0, 0x51, {3}), commandFrame(6, 0x51, {4})});
    Receiver c;
    c.feed(stream);
    QCOMPARE(c.packets.size(), size_t(2));
    QCOMPARE(c.payloads[0], std::vector<uint8_t>{2});
    QCOMPARE(c.payloads[1], std::vector<uint8_t>{3});  // broadcast
    QCOMPARE(c.f.stats.wrong_destination, uint32_t(2));
    QCOMPARE(c.f.stats.garbage, uint32_t(0));  // a foreign frame is skipped whole
  }

  void ignoresReportsOnTheCommandChannel() {
    std::vector<uint8_t> report(CR_MAX_FRAME);
    const uint8_t p[] = {1, 2, 3};
    report.resize(cr_frame_build(report.data(), CR_HEADER_REPORT, 5, 7, 0x02, p, 3));
    Receiver c;
    c.feed(report);
    QCOMPARE(c.packets.size(), size_t(0));
    QCOMPARE(c.f.stats.garbage, uint32_t(report.size()));
  }

  void largestFrameFits() {
    std::vector<uint8_t> payload(CR_MAX_PAYLOAD);
    for (size_t i = 0; i < payload.size(); ++i) payload[i] = uint8_t(i);
    const auto frame = commandFrame(5, 0x55, payload);
    QCOMPARE(frame.size(), size_t(260));
    Receiver c;
    c.feed(frame);
    QCOMPARE(c.packets.size(), size_t(1));
    QCOMPARE(c.payloads[0], payload);
  }

  void strayHeaderIsAbandonedAfterTheGap() {
    const auto stop = commandFrame(5, CR_PT_VELOCITY, {0, 0, 0, 0});
    Receiver c;
    c.feedAt(1000, strayHeader);
    c.feedAt(1005, stop);  // within the gap: still taken as the stray frame's body
    QCOMPARE(c.packets.size(), size_t(0));
    c.idle(1005 + CR_FRAMER_GAP_MS - 1);
    QCOMPARE(c.packets.size(), size_t(0));  // a frame may still be on its way
    c.idle(1005 + CR_FRAMER_GAP_MS);
    QCOMPARE(c.packets.size(), size_t(1));
    QCOMPARE(int(c.packets[0].type), int(CR_PT_VELOCITY));
    QCOMPARE(c.f.stats.truncated, uint32_t(1));
    QCOMPARE(c.f.length, uint16_t(0));
    // The link works normally afterwards.
    c.feedAt(2000, stop);
    QCOMPARE(c.packets.size(), size_t(2));
  }

  void completeFramesInsideAStalePartialAreKept() {
    // Two good frames after the stray header, the last cut short: both whole ones survive.
    const auto a = commandFrame(5, 0x51, {1});
    const auto b = commandFrame(0, 0x51, {2});
    const auto cut = commandFrame(5, 0x51, {3});
    const auto stream = concat({strayHeader, a, {0x00, 0x23}, b, std::vector<uint8_t>(cut.begin(), cut.end() - 2)});
    Receiver c;
    c.feedAt(0, stream);
    QCOMPARE(c.packets.size(), size_t(0));
    c.idle(CR_FRAMER_GAP_MS);
    QCOMPARE(c.packets.size(), size_t(2));
    QCOMPARE(c.payloads[0], std::vector<uint8_t>{1});
    QCOMPARE(c.payloads[1], std::vector<uint8_t>{2});
    QCOMPARE(c.f.stats.truncated, uint32_t(2));  // the stray header and the cut frame
    QCOMPARE(c.f.length, uint16_t(0));
  }

  void bytesAfterTheGapStartAfresh() {
    // No idle call in between: the next bytes after a gap abandon the stale partial first.
    const auto good = commandFrame(5, 0x51, {4});
    Receiver c;
    c.feedAt(0, strayHeader);
    c.feedAt(CR_FRAMER_GAP_MS + 5, good);
    QCOMPARE(c.packets.size(), size_t(1));
    QCOMPARE(c.payloads[0], std::vector<uint8_t>{4});
    QCOMPARE(c.f.stats.truncated, uint32_t(1));
    // The clock wraps: a gap across the wrap is still a gap.
    Receiver w;
    w.feedAt(0xFFFFFFF0u, strayHeader);
    w.idle(0xFFFFFFF0u + CR_FRAMER_GAP_MS);
    QCOMPARE(w.f.stats.truncated, uint32_t(1));
  }

  void chunkedFramesWithShortGapsStillArrive() {
    // Byte by byte with gaps just under the limit, and the largest frame at 1 ms a byte
    // (260 ms in all, far longer than the gap): nothing is cut.
    const auto frame = commandFrame(5, 0x53, {0x2C, 0x01, 0xF4, 0xFF});
    Receiver c;
    uint32_t t = 100;
    for (int round = 0; round < 2; ++round)
      for (uint8_t b : frame) {
        c.feedAt(t, {b});
        t += CR_FRAMER_GAP_MS - 1;
        c.idle(t);
      }
    std::vector<uint8_t> payload(CR_MAX_PAYLOAD, 0x23);  // header bytes inside the payload
    for (uint8_t b : commandFrame(5, 0x55, payload)) {
      c.feedAt(t++, {b});
      c.idle(t);
    }
    QCOMPARE(c.packets.size(), size_t(3));
    QCOMPARE(c.payloads[2], payload);
    QCOMPARE(c.f.stats.truncated, uint32_t(0));
  }

  void aDatagramEndAbandonsItsIncompleteFrame() {
    const auto good = commandFrame(5, 0x51, {5});
    Receiver c;
    c.feedAt(0, concat({good, strayHeader}));
    c.resync();  // the datagram ends
    QCOMPARE(c.packets.size(), size_t(1));
    QCOMPARE(c.f.stats.truncated, uint32_t(1));
    c.feedAt(1, good);  // the next datagram, at once: not swallowed by the stray header
    QCOMPARE(c.packets.size(), size_t(2));
  }

  void robotTakesAStopAfterAStrayHeaderWithinTwoTicks() {
    FakeRobot r;
    r.hw.sent.clear();
    cr_robot_receive(r.robot, strayHeader.data(), strayHeader.size());
    const auto stop = commandFrame(5, CR_PT_VELOCITY, {0, 0, 0, 0});
    cr_robot_receive(r.robot, stop.data(), stop.size());
    // 20 ms ticks, a 40 ms gap: the Stop is handled in the second tick (40 ms).
    r.tick(2);
    QCOMPARE(ackStatus(r.reports(), CR_PT_VELOCITY), int(CR_ACK_OK));
    QCOMPARE(r.robot->framer.stats.truncated, uint32_t(1));
    auto reports = r.command(CR_PT_GET_MODULE_DATA, {CR_MOD_COMMUNICATION});
    const Report *data = findReport(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_COMMUNICATION);
    QVERIFY(data);
    QCOMPARE(data->payload[2] | data->payload[3] << 8, 1);  // rx_rejected counts the cut frame
  }

  void robotCountsRejectionsInItsData() {
    FakeRobot r;
    auto bad = commandFrame(5, 0x51, {1});
    bad.back() ^= 0xFF;
    cr_robot_receive(r.robot, bad.data(), bad.size());
    const uint8_t size0[] = {0x23, 0x23, 5, 0};
    cr_robot_receive(r.robot, size0, sizeof size0);
    auto reports = r.command(CR_PT_GET_MODULE_DATA, {CR_MOD_COMMUNICATION});
    const Report *data = findReport(reports, CR_PT_MODULE_DATA_BASE + CR_MOD_COMMUNICATION);
    QVERIFY(data);
    QCOMPARE(data->payload.size(), size_t(12));
    const int rxPackets = data->payload[0] | data->payload[1] << 8;
    const int rxRejected = data->payload[2] | data->payload[3] << 8;
    QCOMPARE(rxPackets, 1);
    QCOMPARE(rxRejected, 2);
    QCOMPARE(r.robot->framer.stats.bad_checksum, uint32_t(1));
    QCOMPARE(r.robot->framer.stats.bad_size, uint32_t(1));
  }
};

QTEST_APPLESS_MAIN(TestFwFramer)
#include "test_fw_framer.moc"
