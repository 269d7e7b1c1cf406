// Layout files: the shipped layout, module expansion, and clear errors for broken files.
#include "protocol/layout_loader.h"
#include "fuzz/corpus_replay.h"
#include "fuzz/layout_loader_fuzz.h"

#include <QtTest>

using namespace cairn;

class TestProtocolLayout : public QObject {
  Q_OBJECT
 private slots:
  void shippedLayoutLoadsAndExpandsModules() {
    auto result = loadLayoutFile(QStringLiteral(CAIRN_SOURCE_DIR "/resources/protocol/cairn-robot.json"));
    QVERIFY2(result.ok(), qPrintable(result.error));
    const auto &layout = *result.layout;
    QCOMPARE(layout.modules().size(), std::size_t{17});  // 15: depth_camera, 16: range_bearing, 17: vision_heading
    QCOMPARE(layout.findByName("RangeBearingData")->type, uint8_t{0x40});
    QCOMPARE(layout.findByName("UpdateRangeBearingSettings")->type, uint8_t{0x80});
    QCOMPARE(layout.findByName("VisionHeadingData")->type, uint8_t{0x41});
    QCOMPARE(layout.findByName("UpdateVisionHeadingSettings")->type, uint8_t{0x81});
    const auto *compass = layout.moduleByName("compass");
    QVERIFY(compass);
    const auto *settings = layout.find(PacketKind::Report, static_cast<uint8_t>(packet_type::kModuleSettingsBase + compass->id));
    QVERIFY(settings);
    QCOMPARE(settings->name, std::string("CompassSettings"));
    QCOMPARE(settings->fields.front().name, std::string("enable"));
    QCOMPARE(settings->fields[3].name, std::string("report_interval"));
    QCOMPARE(settings->fields[4].name, std::string("field_threshold"));
    const auto *update = layout.findByName("UpdateCompassSettings");
    QVERIFY(update);
    QVERIFY(update->kind == PacketKind::Command);
    QCOMPARE(update->type, uint8_t{0x76});
    QCOMPARE(update->fields.size(), settings->fields.size());
    QVERIFY(layout.findByName("LaserData"));
    QCOMPARE(layout.findByName("LaserData")->type, uint8_t{0x3E});
    const auto *depth = layout.findByName("DepthCameraData");
    QVERIFY(depth);
    QCOMPARE(depth->type, uint8_t{0x3F});
    QVERIFY(depth->fields.back().isGroup());
    QCOMPARE(depth->fields.back().elementSize(), std::size_t{6});  // x, y, z i16
    QVERIFY(layout.findByName("UpdateDepthCameraSettings"));
    QCOMPARE(layout.findByName("UpdateDepthCameraSettings")->type, uint8_t{0x7F});
    QVERIFY(layout.find(PacketKind::Command, 0x55));
    QCOMPARE(layout.find(PacketKind::Command, 0x55)->name, std::string("Waypoints"));
    QVERIFY(!layout.find(PacketKind::Report, 0x55));
  }

  void centerLayoutLoadsAndRoundTrips() {
    // The coordinator <-> center packets (core/center) are a layout like any robot's.
    auto file = loadLayoutFile(QStringLiteral(CAIRN_SOURCE_DIR "/resources/protocol/cairn-center.json"));
    QVERIFY2(file.ok(), qPrintable(file.error));
    QCOMPARE(file.layout->findByName("LocalMapFragment")->type, uint8_t{0xC2});
    QVERIFY(file.layout->find(PacketKind::Command, 0xC1));
    QCOMPARE(file.layout->find(PacketKind::Command, 0xC1)->name, std::string("MapAck"));
    QVERIFY(file.layout->findByName("RequestPoses")->fields.empty());
    auto again = parseLayout(layoutToJson(*file.layout), "center roundtrip");
    QVERIFY2(again.ok(), qPrintable(again.error));
    QCOMPARE(layoutToJson(*again.layout), layoutToJson(*file.layout));
  }

  void builtinLayoutMatchesTheResourceFile() {
    auto file = loadLayoutFile(QStringLiteral(CAIRN_SOURCE_DIR "/resources/protocol/cairn-robot.json"));
    QVERIFY(file.ok());
    QCOMPARE(layoutToJson(*builtinRobotLayout()), layoutToJson(*file.layout));
  }

  void writesWhatItReads() {
    const auto original = builtinRobotLayout();
    const QByteArray json = layoutToJson(*original);
    auto again = parseLayout(json, "roundtrip");
    QVERIFY2(again.ok(), qPrintable(again.error));
    QCOMPARE(layoutToJson(*again.layout), json);
    QCOMPARE(again.layout->packets().size(), original->packets().size());
  }

  void brokenFilesSayWhatAndWhere_data() {
    QTest::addColumn<QByteArray>("json");
    QTest::addColumn<QString>("expected");
    QTest::newRow("syntax") << QByteArray("{\n  \"layout\": \"x\",\n  \"packets\": [ }\n") << "line 3";
    QTest::newRow("not object") << QByteArray("[1,2]") << "top level must be a JSON object";
    QTest::newRow("no name") << QByteArray(R"({"packets":[]})") << "layout: needs a non-empty string";
    QTest::newRow("unknown type")
        << QByteArray(
               R"({"layout":"x","packets":[{"type":1,"name":"A","direction":"report","fields":[{"name":"v","type":"u64"}]}]})")
        << "packets[0].fields[0].type: unknown type 'u64'";
    QTest::newRow("bad direction") << QByteArray(R"({"layout":"x","packets":[{"type":1,"name":"A","direction":"up"}]})")
                                   << "packets[0].direction";
    QTest::newRow("type range") << QByteArray(R"({"layout":"x","packets":[{"type":300,"name":"A","direction":"report"}]})")
                                << "packets[0].type: needs a whole number in 0…255";
    QTest::newRow("duplicate type")
        << QByteArray(
               R"({"layout":"x","packets":[{"type":1,"name":"A","direction":"report"},{"type":1,"name":"B","direction":"report"}]})")
        << "report type 1 is used twice";
    QTest::newRow("rest not last")
        << QByteArray(
               R"({"layout":"x","packets":[{"type":1,"name":"A","direction":"report","fields":[{"name":"r","type":"u16","count":"rest"},{"name":"z","type":"u8"}]}]})")
        << "\"rest\" is allowed on the last field only";
    QTest::newRow("count ref")
        << QByteArray(
               R"({"layout":"x","packets":[{"type":1,"name":"A","direction":"report","fields":[{"name":"r","type":"u16","count":"n"}]}]})")
        << "'n' must name an earlier single integer field";
    QTest::newRow("too big")
        << QByteArray(
               R"({"layout":"x","packets":[{"type":1,"name":"A","direction":"report","fields":[{"name":"r","type":"u32","count":64}]}]})")
        << "more than the 253";
    QTest::newRow("module id") << QByteArray(R"({"layout":"x","modules":[{"id":32,"name":"m"}]})") << "modules[0].id";
    QTest::newRow("general twice")
        << QByteArray(R"({"layout":"x","modules":[{"id":1,"name":"m","settings":[{"name":"enable","type":"u8"}]}]})")
        << "'enable' is a general setting";
    QTest::newRow("zero scale")
        << QByteArray(
               R"({"layout":"x","packets":[{"type":1,"name":"A","direction":"report","fields":[{"name":"v","type":"u8","scale":0}]}]})")
        << "scale must not be zero";
  }
  void brokenFilesSayWhatAndWhere() {
    QFETCH(QByteArray, json);
    QFETCH(QString, expected);
    auto result = parseLayout(json, "broken.json");
    QVERIFY(!result.ok());
    QVERIFY2(result.error.startsWith("broken.json: "), qPrintable(result.error));
    QVERIFY2(result.error.contains(expected), qPrintable(result.error));
  }

  void missingFileIsAnError() {
    auto result = loadLayoutFile("/nonexistent/layout.json");
    QVERIFY(!result.ok());
    QVERIFY(result.error.contains("cannot open"));
  }

  void fuzzEntryTakesTheSeedCorpus() {
    // fuzz_layout_loader's properties (tests/fuzz) on its seeds, in every build: a broken one aborts.
    QVERIFY(cairn::test::replayFuzzCorpus("layout_loader", cairnFuzzLayoutLoader, 2048) >= 4);
  }
};

QTEST_APPLESS_MAIN(TestProtocolLayout)
#include "test_protocol_layout.moc"
