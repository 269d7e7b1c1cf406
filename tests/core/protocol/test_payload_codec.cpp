// Payload codec: values by layout both ways, arrays and groups, clear errors.
#include "protocol/layout_loader.h"
#include "protocol/payload_codec.h"

#include <QtTest>

using namespace cairn;

class TestPayloadCodec : public QObject {
  Q_OBJECT
  ProtocolLayoutPtr layout_ = builtinRobotLayout();

 private slots:
  void decodesScaledLittleEndianValues() {
    const auto *p = layout_->findByName("DeadReckoningData");
    QVERIFY(p);
    // time 1.5 s, x 1.2345 m, y -0.5 m, theta -1 rad, v 0.25, w -0.1, ticks 1000 / -7
    const std::vector<uint8_t> bytes{0xDC, 0x05, 0,    0,    0x39, 0x30, 0,    0, 0x78, 0xEC, 0xFF, 0xFF, 0xF0,
                                     0xD8, 0xFA, 0x00, 0x9C, 0xFF, 0xE8, 0x03, 0, 0,    0xF9, 0xFF, 0xFF, 0xFF};
    const auto d = decodePayload(*p, bytes);
    QVERIFY2(d.ok(), d.error.c_str());
    QCOMPARE(d.value("time"), 1.5);
    QVERIFY(qFuzzyCompare(d.value("x"), 1.2345));
    QVERIFY(qFuzzyCompare(d.value("y"), -0.5));
    QVERIFY(qFuzzyCompare(d.value("theta"), -1.0));
    QVERIFY(qFuzzyCompare(d.value("v"), 0.25));
    QVERIFY(qFuzzyCompare(d.value("w"), -0.1));
    QCOMPARE(d.value("left_ticks"), 1000.0);
    QCOMPARE(d.value("right_ticks"), -7.0);
    QCOMPARE(d.find("x")->spec->unit, std::string("m"));
  }

  void everyPacketRoundTrips() {
    for (const auto &p : layout_->packets()) {
      FieldInputs in;
      for (const auto &f : p.fields) {
        if (f.isGroup()) {
          for (const auto &c : f.children) in[f.name + "." + c.name] = {1 * c.scale, 2 * c.scale};
        } else if (f.count == FieldCount::ByField) {
          in[f.name] = {3 * f.scale, 4 * f.scale, 5 * f.scale};
        } else if (f.count == FieldCount::Rest) {
          in[f.name] = {7 * f.scale, 8 * f.scale};
        } else if (f.type != FieldType::F32) {
          in[f.name] = {(f.min ? std::max(*f.min, 1.0 * f.scale) : 1.0 * f.scale)};
          in[f.name] = {std::round(in[f.name][0] / f.scale) * f.scale};
        } else {
          in[f.name] = {0.5};
        }
      }
      // count fields are derived from the arrays they count
      for (const auto &f : p.fields)
        if (f.count == FieldCount::ByField) in.erase(f.countField);
      const auto enc = encodePayload(p, in);
      QVERIFY2(enc.ok(), (p.name + ": " + enc.error).c_str());
      const auto dec = decodePayload(p, enc.bytes);
      QVERIFY2(dec.ok(), (p.name + ": " + dec.error).c_str());
      for (const auto &[name, values] : in) {
        const auto *v = dec.find(name);
        QVERIFY2(v, (p.name + "." + name).c_str());
        QCOMPARE(v->values.size(), values.size());
        for (std::size_t i = 0; i < values.size(); ++i)
          QVERIFY2(std::abs(v->values[i] - values[i]) <= std::abs(values[i]) * 1e-6 + 1e-12, (p.name + "." + name).c_str());
      }
      QCOMPARE(encodePayload(p, toInputs(dec)).bytes, enc.bytes);
    }
  }

  void groupsDecodeAsColumns() {
    const auto *p = layout_->findByName("Waypoints");
    FieldInputs in{{"append", {0}}, {"waypoint.x", {1.0, -2.5}}, {"waypoint.y", {0.25, 3.0}}, {"waypoint.theta", {0, 1.571}}};
    const auto enc = encodePayload(*p, in);
    QVERIFY2(enc.ok(), enc.error.c_str());
    QCOMPARE(enc.bytes.size(), std::size_t{2 + 2 * 10});
    QCOMPARE(enc.bytes[1], uint8_t{2});  // count derived
    const auto dec = decodePayload(*p, enc.bytes);
    QVERIFY(dec.ok());
    QCOMPARE(dec.find("waypoint.x")->values, (std::vector<double>{1.0, -2.5}));
  }

  // The packet debugger highlights a field's bytes from these runs: every payload byte in
  // exactly one run, plain fields contiguous, a group's children one run per element.
  void fieldBytesCoverThePayloadOnce() {
    for (const auto &p : layout_->packets()) {
      FieldInputs in;
      for (const auto &f : p.fields) {
        if (f.isGroup())
          for (const auto &c : f.children) in[f.name + "." + c.name] = std::vector<double>(2 * std::size_t(c.fixedCount), 0.0);
        else if (f.count == FieldCount::ByField || f.count == FieldCount::Rest)
          in[f.name] = {0, 0, 0};
        else if (f.count == FieldCount::Fixed)
          in[f.name] = std::vector<double>(std::size_t(f.fixedCount), 0.0);
        else if (!p.fields.empty())
          in[f.name] = {0};
      }
      const auto enc = encodePayload(p, in);
      if (!enc.ok()) continue;  // a layout whose counts these inputs do not satisfy
      std::vector<FieldBytes> where;
      const auto dec = decodePayload(p, enc.bytes, &where);
      QVERIFY2(dec.ok(), dec.error.c_str());
      std::vector<int> owners(enc.bytes.size(), 0);
      for (const FieldBytes &b : where) {
        QVERIFY2(b.field < dec.fields.size() && b.begin < b.end && b.end <= enc.bytes.size(), p.name.c_str());
        for (std::size_t i = b.begin; i < b.end; ++i) ++owners[i];
      }
      for (std::size_t i = 0; i < owners.size(); ++i) QVERIFY2(owners[i] == 1, (p.name + " byte " + std::to_string(i)).c_str());
    }
    const auto *w = layout_->findByName("Waypoints");
    FieldInputs in{{"append", {0}}, {"waypoint.x", {1.0, -2.5}}, {"waypoint.y", {0.25, 3.0}}, {"waypoint.theta", {0, 1.571}}};
    std::vector<FieldBytes> where;
    const auto enc = encodePayload(*w, in);
    const auto dec = decodePayload(*w, enc.bytes, &where);
    QVERIFY(dec.ok());
    std::vector<std::pair<std::size_t, std::size_t>> xRuns;
    const std::size_t x = std::size_t(dec.find("waypoint.x") - dec.fields.data());
    for (const FieldBytes &b : where)
      if (b.field == x) xRuns.emplace_back(b.begin, b.end);
    QCOMPARE(xRuns.size(), std::size_t{2});                      // one run per waypoint …
    QCOMPARE(xRuns[1].first - xRuns[0].first, std::size_t{10});  // … a whole waypoint apart
  }

  void shortAndLongPayloadsAreErrors() {
    const auto *p = layout_->findByName("Velocity");
    QVERIFY(!decodePayload(*p, std::vector<uint8_t>{1, 2, 3}).ok());
    QVERIFY(QString::fromStdString(decodePayload(*p, std::vector<uint8_t>{1, 2, 3}).error).contains("ends inside field 'w'"));
    QVERIFY(QString::fromStdString(decodePayload(*p, std::vector<uint8_t>{1, 2, 3, 4, 5}).error).contains("1 bytes more"));
    const auto *laser = layout_->findByName("LaserData");
    QVERIFY(QString::fromStdString(decodePayload(*laser, std::vector<uint8_t>(13 + 3, 0)).error).contains("whole number"));
    const auto *us = layout_->findByName("UltrasonicData");
    QVERIFY(!decodePayload(*us, std::vector<uint8_t>{5, 1, 0}).ok());  // count 5, one echo
  }

  void encodeErrorsNameTheField() {
    const auto *p = layout_->findByName("Velocity");
    QVERIFY(QString::fromStdString(encodePayload(*p, {{"v", {0.1}}}).error).contains("'w' is missing"));
    QVERIFY(QString::fromStdString(encodePayload(*p, {{"v", {40.0}}, {"w", {0}}}).error).contains("does not fit i16"));
    QVERIFY(QString::fromStdString(encodePayload(*p, {{"v", {std::nan("")}}, {"w", {0}}}).error).contains("not a finite"));
    const auto *us = layout_->findByName("UltrasonicData");
    QVERIFY(QString::fromStdString(encodePayload(*us, {{"count", {3}}, {"echo", {1, 2}}}).error).contains("says 3"));
  }

  void rangeViolationsUseTheLayoutLimits() {
    const auto *p = layout_->findByName("UpdateCompassSettings");
    FieldInputs in{{"enable", {1}},           {"scan_interval", {0}},     {"auto_report", {1}},
                   {"report_interval", {50}}, {"field_threshold", {120}}, {"declination", {2.5}}};
    const auto problems = rangeViolations(*p, in);
    QCOMPARE(problems.size(), std::size_t{2});
    QVERIFY(QString::fromStdString(problems[0]).startsWith("scan_interval = 0"));
    QVERIFY(QString::fromStdString(problems[1]).contains("%"));
  }
};

QTEST_APPLESS_MAIN(TestPayloadCodec)
#include "test_payload_codec.moc"
