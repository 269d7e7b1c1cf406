// The vision heading end to end in the firmware: the real firmware on a core/sim robot
// (firmware/host/world_robot.cpp) with the `vision` sensor, turning on the spot in the office
// world. Every VisionHeadingData report says when its frame was taken on the robot's clock —
// the configured latency before the tick that sends it — and its heading is the simulator's
// true heading at that instant within the sensor's error bound. Frames the camera dropped
// send nothing; a robot without the sensor has no such module.
#include <QtTest>

#include <cmath>
#include <map>

#include "common/angle.h"
#include "fake_robot.h"
#include "sensor_set.h"
#include "sim/robot.h"
#include "sim/world.h"
#include "world_robot.h"

using cairn::sim::World;

namespace {

uint32_t u32(const std::vector<uint8_t> &p, std::size_t at) {
  return uint32_t(p[at]) | uint32_t(p[at + 1]) << 8 | uint32_t(p[at + 2]) << 16 | uint32_t(p[at + 3]) << 24;
}
uint16_t u16(const std::vector<uint8_t> &p, std::size_t at) { return uint16_t(p[at] | p[at + 1] << 8); }

struct VisionReport {
  uint32_t sentMs, timeMs;
  double headingDeg;
  uint16_t latencyMs;
};

struct Run {
  uint32_t mask = 0;
  std::vector<VisionReport> reports;
  std::map<uint32_t, double> truth;  ///< firmware clock [ms] of each tick → true heading [rad]
  int ticks = 0;
};

// `seconds` of firmware time at (10, 6), turning at 0.8 rad/s: 200 ms of latency is then
// 9° of heading, far beyond the sensor's bound, so a wrong time stamp cannot pass.
Run run(const World &world, unsigned sensors, double latency, double dropout, double driftPpm, double seconds) {
  Run r;
  sim_config config;
  sim_config_defaults(&config);
  config.sensors = sensors;
  config.vision_latency_s = latency;
  config.vision_dropout = dropout;
  config.clock_drift_ppm = driftPpm;
  const double pose[3] = {10.0, 6.0, 0.0};
  char error[256] = "";
  std::vector<uint8_t> sent;
  cr_world_robot *robot = cr_world_robot_create_in(world, pose, &config, 3, nullptr, appendSent, &sent, error, sizeof error);
  if (!robot) qFatal("%s", error);
  cr_robot *firmware = cr_world_robot_firmware(robot);
  r.mask = firmware->module_mask;
  r.ticks = int(seconds * 1000 / cr_world_robot_tick_ms(robot));
  const auto velocity = commandFrame(3, CR_PT_VELOCITY, {0, 0, 0x20, 0x03});  // v 0, w 0.8 rad/s
  for (int i = 0; i < r.ticks; ++i) {
    if (i % 25 == 0) cr_world_robot_receive(robot, velocity.data(), velocity.size());  // within its 1 s timeout
    sent.clear();
    cr_world_robot_step(robot);
    const uint32_t now = firmware->hal.now_ms(firmware->hal.user);
    double x, y, theta;
    cr_world_robot_pose(robot, &x, &y, &theta);
    r.truth[now] = theta;
    for (const Report &rep : parseReports(sent))
      if (rep.type == CR_PT_MODULE_DATA_BASE + CR_MOD_VISION_HEADING)
        r.reports.push_back({now, u32(rep.payload, 0), u16(rep.payload, 4) * 0.01, u16(rep.payload, 6)});
  }
  cr_world_robot_destroy(robot);
  return r;
}

}  // namespace

class TestFwVisionHeading : public QObject {
  Q_OBJECT
  World world_;

 private slots:
  void initTestCase() {
    auto loaded = World::load(CAIRN_SOURCE_DIR "/resources/maps/office.xml");
    QVERIFY2(loaded, loaded ? "" : loaded.error().c_str());
    world_ = std::move(loaded).value();
  }

  void theSensorIsNamedAndNotInTheDefaultSet() {
    unsigned mask = 0;
    char error[256];
    QCOMPARE(sim_sensor_set_parse("imu,vision", &mask, error, sizeof error), 0);
    QCOMPARE(mask, unsigned(SIM_SENSOR_IMU | SIM_SENSOR_VISION));
    QVERIFY(!(SIM_SENSORS_DEFAULT & SIM_SENSOR_VISION));
    QVERIFY(QByteArray(sim_sensor_names()).endsWith(", vision"));
    const Run without = run(world_, SIM_SENSORS_DEFAULT, 0.2, 0.05, 0.0, 2.0);
    QVERIFY(!(without.mask & (1u << CR_MOD_VISION_HEADING)));
    QVERIFY(without.reports.empty());
  }

  void reportsAreStampedWhenTheFrameWasTaken_data() {
    QTest::addColumn<double>("latency");
    QTest::addColumn<double>("driftPpm");
    QTest::addColumn<int>("expectedDelayMs");  // the first tick at or after taken + latency
    QTest::newRow("0.2 s, 10 ticks") << 0.2 << 0.0 << 200;
    QTest::newRow("0.15 s, between ticks") << 0.15 << 0.0 << 160;
    QTest::newRow("0.2 s, clock 300 ppm fast") << 0.2 << 300.0 << 200;
  }
  void reportsAreStampedWhenTheFrameWasTaken() {
    QFETCH(double, latency);
    QFETCH(double, driftPpm);
    QFETCH(int, expectedDelayMs);
    const double seconds = 10.0, dropout = 0.1;
    const Run r = run(world_, SIM_SENSOR_IMU | SIM_SENSOR_VISION, latency, dropout, driftPpm, seconds);
    QVERIFY(r.mask & (1u << CR_MOD_VISION_HEADING));
    // 5 Hz for 10 s: the frames taken and delivered in the run, less the dropped ones.
    const int frames = int((seconds - latency) * 5.0);
    QVERIFY2(int(r.reports.size()) < frames && int(r.reports.size()) > frames * 3 / 4,
             qPrintable(QString("%1 reports of %2 frames").arg(r.reports.size()).arg(frames)));
    const cairn::sim::VisionHeadingOptions sensor;  // the bound the world robot keeps (sim_config_defaults)
    uint32_t last = 0;
    for (const VisionReport &v : r.reports) {
      // The drifting clock may stretch the 200 ms by a rounding step.
      QVERIFY2(std::abs(int(v.sentMs - v.timeMs) - expectedDelayMs) <= (driftPpm != 0.0 ? 1 : 0),
               qPrintable(QString("sent at %1 ms, taken at %2 ms").arg(v.sentMs).arg(v.timeMs)));
      QCOMPARE(int(v.latencyMs), int(v.sentMs - v.timeMs));
      QVERIFY(v.timeMs > last);
      last = v.timeMs;
      QVERIFY2(r.truth.count(v.timeMs), qPrintable(QString("no tick at %1 ms").arg(v.timeMs)));
      const double truthDeg = cairn::bearingDegreesOfHeading(r.truth.at(v.timeMs));
      const double error = std::remainder(v.headingDeg - truthDeg, 360.0);
      QVERIFY2(std::abs(error) <= sensor.boundDeg + 0.006,
               qPrintable(QString("at %1 ms: %2° against the true %3°").arg(v.timeMs).arg(v.headingDeg).arg(truthDeg)));
    }
  }
};

QTEST_APPLESS_MAIN(TestFwVisionHeading)
#include "test_fw_vision_heading.moc"
