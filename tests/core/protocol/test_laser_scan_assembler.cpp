// Laser fragment reassembly: complete scans, lost, duplicated and contradictory fragments.
#include "protocol/laser_scan_assembler.h"
#include "protocol/layout_loader.h"

#include <QtTest>

using namespace cairn;

namespace {

// Splits a scan into fragments of at most 122 ranges, as firmware 1.1 sends them (layout
// version 1: no acquisition time; the reassembly is the same for both versions).
std::vector<DecodedPayload> fragmentsOf(uint16_t scanId, const std::vector<double> &ranges, double angleMinDeg = -90,
                                        double stepDeg = 0.5) {
  const auto *layout = builtinRobotLayoutForFirmware(0x0101)->findByName("LaserData");
  const std::size_t per = 122;
  const std::size_t count = (ranges.size() + per - 1) / per;
  std::vector<DecodedPayload> out;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t first = k * per;
    const std::size_t n = std::min(per, ranges.size() - first);
    FieldInputs in{{"scan_id", {double(scanId)}},
                   {"fragment", {double(k)}},
                   {"fragment_count", {double(count)}},
                   {"first_index", {double(first)}},
                   {"angle_min", {angleMinDeg}},
                   {"angle_step", {stepDeg}},
                   {"range", std::vector<double>(ranges.begin() + long(first), ranges.begin() + long(first + n))}};
    auto enc = encodePayload(*layout, in);
    if (!enc.ok()) qFatal("%s", enc.error.c_str());
    out.push_back(decodePayload(*layout, enc.bytes));
  }
  return out;
}

std::vector<double> sampleRanges(std::size_t n) {
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = 0.5 + 0.001 * double(i);
  return r;
}

}  // namespace

class TestLaserScanAssembler : public QObject {
  Q_OBJECT
 private slots:
  // Layout version 2: every fragment carries the time the scan was taken; the scan keeps
  // it, and a fragment of the same id with another time is of another scan (contradicts).
  void fragmentsCarryTheirAcquisitionTime() {
    const auto *layout = builtinRobotLayout()->findByName("LaserData");
    auto fragment = [&](int index, double time) {
      const FieldInputs in{{"time", {time}},
                           {"scan_id", {3}},
                           {"fragment", {double(index)}},
                           {"fragment_count", {2}},
                           {"first_index", {double(index * 2)}},
                           {"angle_min", {-90}},
                           {"angle_step", {1}},
                           {"range", {1.0, 2.0}}};
      const auto enc = encodePayload(*layout, in);
      if (!enc.ok()) qFatal("%s", enc.error.c_str());
      return decodePayload(*layout, enc.bytes);
    };
    LaserScanAssembler a;
    QVERIFY(a.add(1, fragment(0, 61.22), 70.0, 70.0).empty());
    const auto done = a.add(1, fragment(1, 61.22), 70.1, 70.1);
    QCOMPARE(done.size(), std::size_t{1});
    QCOMPARE(done[0].deviceTime, 61.22);
    QCOMPARE(done[0].receivedAt, 70.0);
    QVERIFY(std::isnan(done[0].takenAt));  // the consumer's to set
    QVERIFY(a.add(1, fragment(0, 62.0), 71.0, 71.0).empty());
    QVERIFY(a.add(1, fragment(1, 62.2), 71.1, 71.1).empty());
    QCOMPARE(a.stats().scansInconsistent, uint64_t{1});
    // Version 1 fragments have no time.
    const auto old = fragmentsOf(8, sampleRanges(10));
    const auto oldDone = a.add(2, old[0], 0, 0);
    QCOMPARE(oldDone.size(), std::size_t{1});
    QVERIFY(std::isnan(oldDone[0].deviceTime));
  }

  void a361BeamScanIsThreeFragments() {
    auto frags = fragmentsOf(7, sampleRanges(361));
    QCOMPARE(frags.size(), std::size_t{3});
    LaserScanAssembler a;
    QVERIFY(a.add(3, frags[0], 0.0, 0.0).empty());
    QVERIFY(a.add(3, frags[2], 0.01, 0.01).empty());  // out of order is fine
    auto done = a.add(3, frags[1], 0.02, 0.02);
    QCOMPARE(done.size(), std::size_t{1});
    const auto &scan = done[0];
    QVERIFY(scan.complete);
    QCOMPARE(scan.robot, uint8_t{3});
    QCOMPARE(scan.scanId, uint16_t{7});
    QCOMPARE(scan.ranges.size(), std::size_t{361});
    QVERIFY(std::abs(scan.ranges[360] - 0.86) < 1e-9);
    QVERIFY(std::abs(scan.angleMin + M_PI / 2) < 1e-9);
    QVERIFY(std::abs(scan.angleStep - M_PI / 360) < 1e-9);
    QCOMPARE(a.stats().scansComplete, uint64_t{1});
  }

  void aLostFragmentGivesAPartialScanWhenTheNextBegins() {
    LaserScanAssembler a;
    auto first = fragmentsOf(1, sampleRanges(361));
    auto second = fragmentsOf(2, sampleRanges(361));
    a.add(1, first[0], 0, 0);
    a.add(1, first[2], 0, 0);  // fragment 1 lost
    auto done = a.add(1, second[0], 0.2, 0.2);
    QCOMPARE(done.size(), std::size_t{1});
    QVERIFY(!done[0].complete);
    QCOMPARE(done[0].scanId, uint16_t{1});
    QCOMPARE(done[0].ranges.size(), std::size_t{361});
    QVERIFY(std::isnan(done[0].ranges[122]));
    QVERIFY(std::isnan(done[0].ranges[243]));
    QVERIFY(!std::isnan(done[0].ranges[244]));
    QCOMPARE(a.stats().scansPartial, uint64_t{1});
  }

  void aLostLastFragmentExpires() {
    LaserScanAssembler a(1.0);
    auto frags = fragmentsOf(5, sampleRanges(361));
    a.add(2, frags[0], 10.0, 10.0);
    a.add(2, frags[1], 10.0, 10.0);
    QVERIFY(a.expire(10.5).empty());
    auto done = a.expire(11.5);
    QCOMPARE(done.size(), std::size_t{1});
    QVERIFY(!done[0].complete);
    QCOMPARE(done[0].ranges.size(), std::size_t{244});  // the length is unknown without the last fragment
  }

  // A replay stamps its reports with the dataset's clock (years before the wall clock the
  // coordinator ticks on): the timeout runs on arrival, never on the difference of the two.
  void theTimeoutRunsOnArrivalNotOnTheReportStamp() {
    LaserScanAssembler a(1.0);
    auto frags = fragmentsOf(6, sampleRanges(361));
    const double datasetS = 1.07e9, wallS = 1.8e9;
    a.add(4, frags[0], datasetS, wallS);
    QVERIFY(a.expire(wallS + 0.5).empty());
    a.add(4, frags[1], datasetS + 0.01, wallS + 0.6);
    auto done = a.add(4, frags[2], datasetS + 0.02, wallS + 0.7);
    QCOMPARE(done.size(), std::size_t{1});
    QVERIFY(done[0].complete);
    QCOMPARE(done[0].receivedAt, datasetS);  // the scan keeps the report's time
  }

  void robotsDoNotMix() {
    LaserScanAssembler a;
    auto frags = fragmentsOf(9, sampleRanges(200));
    a.add(1, frags[0], 0, 0);
    a.add(2, frags[0], 0, 0);
    QCOMPARE(a.add(1, frags[1], 0, 0).size(), std::size_t{1});
    QCOMPARE(a.add(2, frags[1], 0, 0).size(), std::size_t{1});
    QCOMPARE(a.stats().scansPartial, uint64_t{0});
  }

  void duplicatesAndContradictionsAreCounted() {
    LaserScanAssembler a;
    auto frags = fragmentsOf(4, sampleRanges(361));
    a.add(1, frags[0], 0, 0);
    QVERIFY(a.add(1, frags[0], 0, 0).empty());
    QCOMPARE(a.stats().duplicates, uint64_t{1});
    auto other = fragmentsOf(4, sampleRanges(361), -45.0);  // same scan id, other angles
    QVERIFY(a.add(1, other[1], 0, 0).empty());
    QCOMPARE(a.stats().scansInconsistent, uint64_t{1});
    QVERIFY(a.expire(100).empty());  // the contradictory scan was dropped
  }

  void noReturnIsNaN() {
    std::vector<double> r = sampleRanges(10);
    r[3] = 0;
    LaserScanAssembler a;
    auto done = a.add(1, fragmentsOf(1, r)[0], 0, 0);
    QCOMPARE(done.size(), std::size_t{1});
    QVERIFY(std::isnan(done[0].ranges[3]));
    QVERIFY(done[0].complete);
  }
};

QTEST_APPLESS_MAIN(TestLaserScanAssembler)
#include "test_laser_scan_assembler.moc"
