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
};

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
