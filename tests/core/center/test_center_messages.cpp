// The center messages: every one round-trips through the layout, truncated and inconsistent
// payloads are refused with a reason, and the generic decoder (the packet debugger's) names
// every field of cairn-center.json.
#include "center/center_messages.h"
#include "protocol/layout_loader.h"
#include "protocol/packet_framer.h"
#include "protocol/payload_codec.h"

#include <QtTest>

#include <random>

using namespace cairn;
using namespace cairn::center;

namespace {

Packet encoded(const CenterMessage &m) {
  const bool report = messageKind(m) == PacketKind::Report;
  const EncodeResult r = encodeMessage(m, report ? 7 : kCenterId, report ? kCenterId : 7);
  if (!r.ok()) qFatal("encode failed: %s", r.error.c_str());
  return r.packet;
}

template <class T>
T roundTrip(const T &m) {
  const Packet p = encoded(m);
  // Through the real frame too, as it travels.
  const std::vector<uint8_t> bytes = buildFrame(p);
  std::optional<Packet> framed;
  PacketFramer framer;
  CallbackSink sink([&](const Packet &q, uint64_t) { framed = q; });
  framer.feed(bytes, sink);
  if (!framed) qFatal("frame not accepted");
  const DecodeResult d = decodeMessage(*framed);
  if (!d.ok()) qFatal("decode failed: %s", d.error.c_str());
  return std::get<T>(*d.message);
}

slam::SlamSnapshot::Line line(int id, double rho, double alpha) {
  slam::SlamSnapshot::Line l;
  l.id = id;
  l.params = {rho, alpha};
  l.covariance << 1e-4, 2e-6, 2e-6, 3e-5;
  l.segment.a = {1.234, -5.5};
  l.segment.b = {-2.001, 7.25};
  return l;
}

slam::SlamSnapshot::Plane plane(int id, int corners) {
  slam::SlamSnapshot::Plane p;
  p.id = id;
  p.params = {2.5, 0.75, 1.2};
  p.covariance = Eigen::Matrix3d::Identity() * 1e-3;
  p.covariance(0, 2) = p.covariance(2, 0) = 1e-5;
  for (int k = 0; k < corners; ++k) p.boundary.emplace_back(k * 0.5, -k * 0.25, 1.0 + k * 0.001);
  return p;
}

LocalMapFragment sampleFragment() {
  LocalMapFragment f;
  f.version = 9;
  f.baseVersion = 4;
  f.fragment = 2;
  f.fragmentCount = 3;
  f.lines = {line(3, 4.567, -1.5), line(70000, 0.01, 3.1)};
  slam::SlamSnapshot::Point pt;
  pt.id = 12;
  pt.signature = 44;
  pt.position = {-3.333, 8.888};
  pt.covariance << 4e-3, -1e-4, -1e-4, 5e-3;
  f.points = {pt};
  f.planes = {plane(5, 4), plane(6, 0)};
  f.removed = {{slam::FeatureKind::Line, 8}, {slam::FeatureKind::Plane, 2}};
  return f;
}

}  // namespace

class TestCenterMessages : public QObject {
  Q_OBJECT
 private slots:
  void layoutFileLoadsAndMatchesTheBuiltin() {
    auto file = loadLayoutFile(QStringLiteral(CAIRN_SOURCE_DIR "/resources/protocol/cairn-center.json"));
    QVERIFY2(file.ok(), qPrintable(file.error));
    QCOMPARE(layoutToJson(*builtinCenterLayout()), layoutToJson(*file.layout));
    for (const char *name : {"Hello", "RobotPoses", "LocalMapFragment", "CommandAck", "GridTile"})
      QVERIFY(file.layout->findByName(name)->kind == PacketKind::Report);
    for (const char *name : {"HelloAck", "MapAck", "RequestPoses", "RequestFullMap", "Waypoints", "Explore", "Stop", "GridAck"})
      QVERIFY(file.layout->findByName(name)->kind == PacketKind::Command);
  }

  void everyMessageRoundTrips() {
    const Hello hello{12, kProtocolVersion, 1766275200, {{1, RobotClass::Ground}, {9, RobotClass::Aerial}}};
    QCOMPARE(roundTrip(hello), hello);
    const HelloAck ack{1766275200, 0xDEADBEEFCAFEF00Dull};
    QCOMPARE(roundTrip(ack), ack);

    RobotPoses poses;
    poses.mapTime = 123.456;
    for (uint8_t i = 1; i <= kMaxPosesPerPacket; ++i)
      poses.robots.push_back({i, Eigen::Vector3d(i * 1.001, -i * 2.002, 0.1234 * i - 0.5), {1e-3f, 1e-5f, 0, 2e-3f, 0, 3e-4f}});
    const RobotPoses p2 = roundTrip(poses);
    QCOMPARE(p2.mapTime, 123.456);
    QCOMPARE(p2.robots.size(), poses.robots.size());
    for (std::size_t i = 0; i < poses.robots.size(); ++i) {
      QCOMPARE(p2.robots[i].id, poses.robots[i].id);
      QVERIFY((p2.robots[i].pose - poses.robots[i].pose).cwiseAbs().maxCoeff() <= 0.0005 + 1e-12);
      QCOMPARE(p2.robots[i].covariance, poses.robots[i].covariance);  // f32 on the wire: exact
    }

    const LocalMapFragment f = sampleFragment();
    const LocalMapFragment g = roundTrip(f);
    QCOMPARE(g.version, f.version);
    QCOMPARE(g.baseVersion, f.baseVersion);
    QCOMPARE(g.fragment, f.fragment);
    QCOMPARE(g.fragmentCount, f.fragmentCount);
    QCOMPARE(g.lines.size(), f.lines.size());
    for (std::size_t i = 0; i < f.lines.size(); ++i) {
      QCOMPARE(g.lines[i].id, f.lines[i].id);
      QVERIFY(std::abs(g.lines[i].params.x() - f.lines[i].params.x()) <= 0.0005);
      QVERIFY(std::abs(g.lines[i].params.y() - f.lines[i].params.y()) <= 0.00005);
      QVERIFY((g.lines[i].segment.a - f.lines[i].segment.a).norm() <= 0.001);
      QVERIFY((g.lines[i].segment.b - f.lines[i].segment.b).norm() <= 0.001);
      QVERIFY((g.lines[i].covariance - f.lines[i].covariance.cast<float>().cast<double>()).norm() == 0.0);
      QCOMPARE(g.lines[i].covariance(0, 1), g.lines[i].covariance(1, 0));
    }
    QCOMPARE(g.points.front().signature, 44);
    QVERIFY((g.points.front().position - f.points.front().position).norm() <= 0.001);
    QCOMPARE(g.planes.size(), std::size_t{2});
    QCOMPARE(g.planes[0].boundary.size(), std::size_t{4});
    QVERIFY(g.planes[1].boundary.empty());
    QVERIFY((g.planes[0].boundary[3] - f.planes[0].boundary[3]).norm() <= 0.001);
    QCOMPARE(g.planes[0].covariance(2, 0), static_cast<double>(1e-5f));
    QCOMPARE(g.removed, f.removed);

    MapAck mapAck{41, 42, 3, {true, false, true, true, false, false, false, false, true}};
    MapAck back = roundTrip(mapAck);
    mapAck.held.resize(16, false);  // bytes on the wire
    QCOMPARE(back, mapAck);
    QCOMPARE(roundTrip(RequestPoses{}), RequestPoses{});
    QCOMPARE(roundTrip(RequestFullMap{FullMapReason::Gap}), RequestFullMap{FullMapReason::Gap});

    Waypoints w{77, 3, {}};
    for (int i = 0; i < static_cast<int>(kMaxWaypointsPerPacket); ++i) w.waypoints.emplace_back(i * 0.5, -i * 0.25, 0.001 * i);
    const Waypoints w2 = roundTrip(w);
    QCOMPARE(w2.commandId, 77u);
    QCOMPARE(w2.robot, uint8_t{3});
    QCOMPARE(w2.waypoints.size(), kMaxWaypointsPerPacket);
    QVERIFY((w2.waypoints.back() - w.waypoints.back()).norm() <= 0.001);

    const Explore e{78, {1, 2, 5}, {-10.5, -3.25}, {20.125, 14.0}};
    const Explore e2 = roundTrip(e);
    QCOMPARE(e2.robots, e.robots);
    QCOMPARE(e2.min, e.min);
    QCOMPARE(e2.max, e.max);
    QCOMPARE(roundTrip(Stop{79, 0}), (Stop{79, 0}));
    QCOMPARE(roundTrip(CommandAck{79, CommandStatus::UnknownRobot}), (CommandAck{79, CommandStatus::UnknownRobot}));

    GridTile tile;
    tile.revision = 4000000000u;
    tile.origin = {-12.345, 6.789, -3.1};
    tile.resolution = 0.1;
    tile.tileCol = 1023;
    tile.tileRow = 7;
    tile.encoding = GridTileEncoding::Packed;
    for (int i = 0; i < 64; ++i) tile.cells.push_back(uint8_t((i * 37) & 0xAA));
    QCOMPARE(roundTrip(tile), tile);
    GridAck gridAck;
    for (uint16_t i = 0; i < kMaxGridAcksPerPacket; ++i) gridAck.tiles.push_back({i, uint16_t(2 * i), 100000u + i});
    QCOMPARE(roundTrip(gridAck), gridAck);
    QCOMPARE(static_cast<int>(encoded(gridAck).payloadSize), 1 + 8 * int(kMaxGridAcksPerPacket));
  }

  void packetsGoTheDirectionsOfTheLayout() {
    QVERIFY(encoded(Hello{1, 1, 1, {}}).kind == PacketKind::Report);
    QVERIFY(encoded(MapAck{}).kind == PacketKind::Command);
    QCOMPARE(encoded(Hello{1, 1, 1, {}}).type, uint8_t{0xC0});
    QCOMPARE(encoded(HelloAck{}).type, uint8_t{0xC0});
    QCOMPARE(messageName(CenterMessage{Stop{}}), std::string_view("Stop"));
  }

  void fragmentSizesComeFromTheLayout() {
    QCOMPARE(fragmentHeaderBytes(), std::size_t{17});
    QCOMPARE(lineRecordBytes(), std::size_t{38});
    QCOMPARE(pointRecordBytes(), std::size_t{26});
    QCOMPARE(planeRecordBytes(2), std::size_t{37 + 24});
    QCOMPARE(removedRecordBytes(), std::size_t{5});
    const LocalMapFragment f = sampleFragment();
    QCOMPARE(static_cast<std::size_t>(encoded(f).payloadSize), fragmentPayloadBytes(f));
  }

  void everyTruncationIsRefusedWithAReason() {
    for (const CenterMessage &m : std::vector<CenterMessage>{sampleFragment(), Hello{3, 1, 5, {{1, RobotClass::Ground}}},
                                                             Waypoints{1, 2, {{1, 2, 3}}}, Explore{1, {4}, {0, 0}, {1, 1}}}) {
      const Packet full = encoded(m);
      for (uint8_t n = 0; n < full.payloadSize; ++n) {
        Packet cut = full;
        cut.payloadSize = n;
        const DecodeResult d = decodeMessage(cut);
        QVERIFY2(!d.ok(), qPrintable(QStringLiteral("%1 cut to %2 bytes decoded").arg(messageName(m).data()).arg(n)));
        QVERIFY(!d.error.empty());
      }
      Packet longer = full;
      QVERIFY(longer.payloadSize < frame::kMaxPayload);
      ++longer.payloadSize;
      QVERIFY(!decodeMessage(longer).ok());
    }
  }

  void inconsistentPayloadsAreRefused() {
    // Fragment index at or past the count.
    LocalMapFragment f = sampleFragment();
    Packet p = encoded(f);
    p.payloadBytes[8] = 3;  // fragment (u16 at offset 8) = fragment_count
    DecodeResult d = decodeMessage(p);
    QVERIFY(!d.ok());
    QVERIFY2(QString::fromStdString(d.error).contains("out of range"), d.error.c_str());

    // A plane claiming more corners than corner_count holds.
    p = encoded(f);
    const std::size_t planeCorners = fragmentHeaderBytes() + 2 * lineRecordBytes() + pointRecordBytes() + 36;
    p.payloadBytes[planeCorners] = 9;
    d = decodeMessage(p);
    QVERIFY(!d.ok());
    QVERIFY2(QString::fromStdString(d.error).contains("corners"), d.error.c_str());

    // base_version not below map_version.
    p = encoded(sampleFragment());
    p.payloadBytes[4] = 9;  // base_version = map_version
    QVERIFY(!decodeMessage(p).ok());

    // Enum out of range, coordinator id out of range, unknown packet type.
    p = encoded(CommandAck{1, CommandStatus::Done});
    p.payloadBytes[4] = 9;
    QVERIFY(!decodeMessage(p).ok());
    p = encoded(Hello{1, 1, 1, {}});
    p.payloadBytes[0] = kCenterId;
    QVERIFY(!decodeMessage(p).ok());
    p.type = 0x10;
    QVERIFY2(QString::fromStdString(decodeMessage(p).error).contains("no center"), decodeMessage(p).error.c_str());
  }

  void unencodableMessagesSayWhy() {
    LocalMapFragment f = sampleFragment();
    f.lines.front().id = -1;
    QVERIFY(QString::fromStdString(encodeMessage(f, 1, kCenterId).error).contains("negative"));
    f = sampleFragment();
    f.planes.front() = plane(5, static_cast<int>(kMaxPlaneCorners) + 1);
    QVERIFY(QString::fromStdString(encodeMessage(f, 1, kCenterId).error).contains("corners"));
    f = sampleFragment();
    for (int i = 0; i < 10; ++i) f.lines.push_back(line(100 + i, 1, 0));
    QVERIFY(QString::fromStdString(encodeMessage(f, 1, kCenterId).error).contains("253"));
    Waypoints w{1, 1, {{1e7, 0, 0}}};
    QVERIFY(QString::fromStdString(encodeMessage(w, kCenterId, 1).error).contains("waypoint.x"));
  }

  void randomPayloadsDecodeOrSayWhy() {
    // Whatever arrives in a checksummed frame: a message, or an error; never a read past the payload.
    std::mt19937 rng(5);
    int decoded = 0;
    for (const auto &layout : builtinCenterLayout()->packets())
      for (int i = 0; i < 3000; ++i) {
        Packet p;
        p.kind = layout.kind;
        p.type = layout.type;
        p.payloadSize = static_cast<uint8_t>(std::uniform_int_distribution<int>(0, frame::kMaxPayload)(rng));
        for (uint8_t k = 0; k < p.payloadSize; ++k) p.payloadBytes[k] = static_cast<uint8_t>(rng());
        if (i % 2)
          p.payloadBytes[std::uniform_int_distribution<int>(0, 12)(rng)] = static_cast<uint8_t>(rng() % 4);  // small counts
        const DecodeResult d = decodeMessage(p);
        QVERIFY(d.ok() != !d.error.empty());
        decoded += d.ok();
      }
    QVERIFY(decoded > 0);
  }

  void theDebuggersGenericDecoderNamesTheFields() {
    const Packet p = encoded(sampleFragment());
    const PacketLayout *layout = builtinCenterLayout()->find(p.kind, p.type);
    QVERIFY(layout);
    QCOMPARE(layout->name, std::string("LocalMapFragment"));
    const DecodedPayload decoded = decodePayload(*layout, p.payload());
    QVERIFY2(decoded.ok(), decoded.error.c_str());
    QCOMPARE(decoded.value("map_version"), 9.0);
    QCOMPARE(decoded.find("line.id")->values, (std::vector<double>{3, 70000}));
    QCOMPARE(formatValue(*decoded.find("line.rho")->spec, decoded.find("line.rho")->values.front()), std::string("4.567"));
    QCOMPARE(decoded.find("corner.z")->values.size(), std::size_t{4});
    const FieldValue *kind = decoded.find("removed.kind");
    QVERIFY(kind);
    QCOMPARE(kind->spec->enumName(static_cast<int64_t>(kind->values[1])), std::string("plane"));
    const Packet hello = encoded(Hello{5, 1, 99, {{2, RobotClass::Aerial}}});
    const DecodedPayload h = decodePayload(*builtinCenterLayout()->find(hello.kind, hello.type), hello.payload());
    QCOMPARE(h.find("robot.class")->spec->enumName(1), std::string("aerial"));
    QCOMPARE(h.value("boot_epoch"), 99.0);
  }
};

QTEST_APPLESS_MAIN(TestCenterMessages)
#include "test_center_messages.moc"
