// PoseFusionFeed's vision heading intake (issue 16). The real firmware on a core/sim robot
// with an IMU and the vision camera (no compass), turning in the office world; its bytes are
// framed and decoded by the built-in layout as the coordinator does and handed to two feeds,
// one taking VisionHeadingData and one not. The gyro's bias and the wheels' base error let the
// heading of the feed without vision drift; the one with vision, fed headings 0.2 s late and
// applied at their frames' time, stays within a fraction of a degree of the truth. Then the
// counters: every heading applied, its latency, repeats dropped, and one that comes before
// the filter started or without a start heading dropped and counted. And the heading trace
// the console's Pose Fusion tab draws: a robot turning with a biased gyro and exact wheels,
// its compass accepted but for one reading the firmware refused — each source's heading in
// the world frame, unwrapped, the fused one closer to the truth than the raw gyro, every
// compass reading with its verdict; a robot without an IMU has none.
#include "protocol/layout_loader.h"
#include "protocol/packet_framer.h"
#include "protocol/payload_codec.h"
#include "protocol/protocol_layout.h"
#include "runtime/pose_fusion_feed.h"
#include "support/report_builder.h"
#include "team/coordinator.h"

#include "common/angle.h"
#include "cr_frame.h"
#include "cr_protocol.h"
#include "sensor_set.h"
#include "sim/sensors.h"
#include "sim/world.h"
#include "world_robot.h"

#include <QtTest>

#include <cmath>
#include <vector>

using namespace cairn;

namespace {

constexpr uint8_t kRobot = 3;
constexpr double kDeg = M_PI / 180.0;

size_t capture(void *context, const uint8_t *bytes, size_t n) {
  auto *sent = static_cast<std::vector<uint8_t> *>(context);
  sent->insert(sent->end(), bytes, bytes + n);
  return n;
}

struct Collect : FrameSink {
  std::vector<Packet> packets;
  void onPacket(const Packet &packet, uint64_t) override { packets.push_back(packet); }
};

DecodedReport decoded(const ProtocolLayoutPtr &layout, const Packet &packet, qint64 receivedAtMs) {
  DecodedReport report;
  report.robot = packet.src;
  report.receivedAtMs = receivedAtMs;
  report.packet = packet;
  report.layout = layout;
  report.packetLayout = layout->find(PacketKind::Report, packet.type);
  if (report.packetLayout) report.values = decodePayload(*report.packetLayout, packet.payload());
  return report;
}

struct Outcome {
  double withVision = 0, withoutVision = 0;  ///< |fused − true| heading at the end, radians
  double worstWithVision = 0;                ///< over the run's last half
  runtime::PoseFusionFeedCounters counters;  ///< of the feed with vision
  int visionReports = 0;
  bool fused = false;
};

double headingError(const runtime::FusedMotion &m, double truth) { return std::abs(normaliseAngle(m.fused.z() - truth)); }

// `seconds` of turning back and forth (0.7 rad/s, reversed every 6 s) while creeping forward.
Outcome drive(const sim::World &world, double seconds) {
  const ProtocolLayoutPtr layout = builtinRobotLayout();
  sim_config config;
  sim_config_defaults(&config);
  config.sensors = SIM_SENSOR_IMU | SIM_SENSOR_VISION;
  const double start[3] = {10.0, 6.0, 0.4};  // a start heading off the axes: the frame conversion shows
  char error[256] = "";
  std::vector<uint8_t> sent;
  cr_world_robot *robot = cr_world_robot_create_in(world, start, &config, kRobot, nullptr, capture, &sent, error, sizeof error);
  if (!robot) qFatal("%s", error);
  runtime::PoseFusionFeedSettings noVision = runtime::builtInRobotFusionSettings();
  noVision.useVision = false;
  runtime::PoseFusionFeed with, without(noVision);
  with.setStartHeading(kRobot, start[2]);
  without.setStartHeading(kRobot, start[2]);
  PacketFramer framer;
  Outcome out;
  const int tickMs = cr_world_robot_tick_ms(robot);
  const int ticks = int(seconds * 1000 / tickMs);
  for (int i = 0; i < ticks; ++i) {
    if (i % 25 == 0) {                                       // a Velocity command twice a second, within its timeout
      const int16_t v = 30, w = (i / 300) % 2 ? -700 : 700;  // mm/s, mrad/s
      const uint8_t payload[] = {uint8_t(v), uint8_t(v >> 8), uint8_t(w), uint8_t(w >> 8)};
      uint8_t frame[CR_MAX_FRAME];
      const uint16_t n = cr_frame_build(frame, CR_HEADER_COMMAND, kRobot, 254, CR_PT_VELOCITY, payload, sizeof payload);
      cr_world_robot_receive(robot, frame, n);
    }
    sent.clear();
    cr_world_robot_step(robot);
    Collect sink;
    framer.feed(sent, sink);
    double x, y, truth;
    cr_world_robot_pose(robot, &x, &y, &truth);
    truth = normaliseAngle(truth - start[2]);  // the odometry frame starts at the start pose
    for (const Packet &packet : sink.packets) {
      const DecodedReport report = decoded(layout, packet, qint64(i) * tickMs);
      if (report.packetLayout && report.packetLayout->name == "VisionHeadingData") ++out.visionReports;
      // Fused poses come out for dead-reckoning reports of this tick: compare with the truth now.
      for (const runtime::FusedMotion &m : with.onReport(report)) {
        out.withVision = headingError(m, truth);
        if (i > ticks / 2) out.worstWithVision = std::max(out.worstWithVision, out.withVision);
      }
      for (const runtime::FusedMotion &m : without.onReport(report)) out.withoutVision = headingError(m, truth);
    }
  }
  out.counters = with.counters(kRobot);
  out.fused = with.fuses(kRobot) && without.fuses(kRobot);
  cr_world_robot_destroy(robot);
  return out;
}

class ReportMaker {
 public:
  ReportMaker() {
    for (PacketLayout *p : {&deadReckoning_, &imu_, &compass_}) p->kind = PacketKind::Report;
    deadReckoning_.name = "DeadReckoningData";
    imu_.name = "ImuData";
    compass_.name = "CompassData";
  }
  DecodedReport deadReckoning(int robot, double t, double left, double right, double x, double y, double theta) const {
    return make(robot, t, deadReckoning_,
                {{"time", t}, {"left_ticks", left}, {"right_ticks", right}, {"x", x}, {"y", y}, {"theta", theta}});
  }
  DecodedReport imu(int robot, double t, double gz) const { return make(robot, t, imu_, {{"time", t}, {"gz", gz}, {"ax", 0.0}}); }
  DecodedReport compass(int robot, double t, double worldHeading, double fieldUt, bool accepted) const {
    return make(robot, t, compass_,
                {{"heading", bearingDegreesOfHeading(worldHeading)}, {"field", fieldUt}, {"accepted", accepted ? 1.0 : 0.0}});
  }

 private:
  static DecodedReport make(int robot, double t, const PacketLayout &layout,
                            std::initializer_list<std::pair<const char *, double>> fields) {
    DecodedReport r;
    r.robot = uint8_t(robot);
    r.receivedAtMs = qint64(std::llround(t * 1000.0)) + 20;
    r.packetLayout = &layout;
    for (const auto &[name, value] : fields) r.values.fields.push_back({name, nullptr, {value}, false});
    return r;
  }
  PacketLayout deadReckoning_, imu_, compass_;
};

}  // namespace

class TestPoseFusionFeed : public QObject {
  Q_OBJECT
  sim::World world_;

 private slots:
  void initTestCase() {
    auto loaded = sim::World::load(CAIRN_SOURCE_DIR "/resources/maps/office.xml");
    QVERIFY2(loaded, loaded ? "" : loaded.error().c_str());
    world_ = std::move(loaded).value();
  }

  void lateVisionHeadingsCorrectTheGyroDrift() {
    const Outcome o = drive(world_, 90.0);
    QVERIFY(o.fused);
    qInfo(
        "heading error after 90 s: %.3f° with vision, %.3f° without (worst of the last half with: %.3f°); "
        "%d vision reports, %ld applied, %ld refused",
        o.withVision / kDeg, o.withoutVision / kDeg, o.worstWithVision / kDeg, o.visionReports, o.counters.visionApplied,
        o.counters.visionRefused);
    // 5 Hz with 5 % dropped over 90 s; every heading was applied (0.2 s late, within the
    // filter's 1 s history) and none refused.
    QVERIFY2(o.visionReports > 400, qPrintable(QString::number(o.visionReports)));
    QCOMPARE(o.counters.visionApplied, long(o.visionReports));
    QCOMPARE(o.counters.visionRefused, 0L);
    QVERIFY(std::abs(o.counters.visionLatency - 0.2) < 1e-9);
    // The sensor is within ±1° of the truth; fused it keeps the heading well inside that.
    QVERIFY2(o.worstWithVision < 0.6 * kDeg, qPrintable(QString::number(o.worstWithVision / kDeg)));
    QVERIFY2(o.withoutVision > 4.0 * o.withVision && o.withoutVision > 0.5 * kDeg,
             qPrintable(QString("%1° without, %2° with").arg(o.withoutVision / kDeg).arg(o.withVision / kDeg)));
  }

  void headingsBeforeTheStartOrRepeatedAreCounted() {
    const ProtocolLayoutPtr layout = builtinRobotLayout();
    const FieldInputs vision{{"time", {0.5}}, {"heading", {10.0}}, {"latency", {0.2}}};
    runtime::PoseFusionFeed feed;
    // No filter yet (no dead reckoning after an IMU sample): dropped and counted.
    feed.onReport(testing::makeReport(layout, kRobot, "VisionHeadingData", vision, 100));
    QCOMPARE(feed.counters(kRobot).visionBeforeStart, 1L);
    QCOMPARE(feed.counters(kRobot).visionRefused, 1L);
    QCOMPARE(feed.counters(kRobot).visionApplied, 0L);
    // The filter starts; without a start heading the world heading has no frame to go to.
    const FieldInputs imu{{"time", {0.4}}, {"ax", {0}}, {"ay", {0}}, {"az", {9.81}}, {"gx", {0}}, {"gy", {0}}, {"gz", {0}}};
    const auto deadReckoning = [](double t) {
      return FieldInputs{{"time", {t}}, {"x", {0}}, {"y", {0}},          {"theta", {0}},
                         {"v", {0}},    {"w", {0}}, {"left_ticks", {0}}, {"right_ticks", {0}}};
    };
    feed.onReport(testing::makeReport(layout, kRobot, "ImuData", imu, 400));
    feed.onReport(testing::makeReport(layout, kRobot, "DeadReckoningData", deadReckoning(0.4), 400));
    QVERIFY(feed.filter(kRobot));
    feed.onReport(testing::makeReport(layout, kRobot, "VisionHeadingData", vision, 500));
    QCOMPARE(feed.counters(kRobot).visionBeforeStart, 2L);
    // With it: the robot started facing east, so the bearing 89° (clockwise from north) is
    // +1° in the odometry frame; applied once its step came, pulling the heading up from 0,
    // and a repeat of the same frame dropped.
    feed.setStartHeading(kRobot, 0.0);
    const FieldInputs east{{"time", {0.45}}, {"heading", {89.0}}, {"latency", {0.15}}};
    feed.onReport(testing::makeReport(layout, kRobot, "VisionHeadingData", east, 600));
    QCOMPARE(feed.counters(kRobot).visionApplied, 0L);  // taken after the filter's last step: waits
    const FieldInputs imu2{{"time", {0.5}}, {"ax", {0}}, {"ay", {0}}, {"az", {9.81}}, {"gx", {0}}, {"gy", {0}}, {"gz", {0}}};
    feed.onReport(testing::makeReport(layout, kRobot, "DeadReckoningData", deadReckoning(0.5), 600));
    feed.onReport(testing::makeReport(layout, kRobot, "ImuData", imu2, 600));
    QCOMPARE(feed.counters(kRobot).visionApplied, 1L);
    QVERIFY(std::abs(feed.counters(kRobot).visionLatency - 0.15) < 1e-9);
    const double pulled = feed.filter(kRobot)->heading();
    QVERIFY2(pulled > 1e-4 * kDeg && pulled < 1.0 * kDeg, qPrintable(QString::number(pulled / kDeg)));
    feed.onReport(testing::makeReport(layout, kRobot, "VisionHeadingData", east, 700));
    QCOMPARE(feed.counters(kRobot).visionApplied, 1L);
    QCOMPARE(feed.counters(kRobot).outOfOrder, 1L);
    // Older than the filter's history (1 s): refused as too old.
    for (int k = 6; k <= 20; ++k) {
      const double t = k * 0.1;
      const FieldInputs imuK{{"time", {t}}, {"ax", {0}}, {"ay", {0}}, {"az", {9.81}}, {"gx", {0}}, {"gy", {0}}, {"gz", {0}}};
      feed.onReport(testing::makeReport(layout, kRobot, "DeadReckoningData", deadReckoning(t), qint64(t * 1000)));
      feed.onReport(testing::makeReport(layout, kRobot, "ImuData", imuK, qint64(t * 1000)));
    }
    const FieldInputs old{{"time", {0.6}}, {"heading", {90.0}}, {"latency", {1.4}}};
    feed.onReport(testing::makeReport(layout, kRobot, "VisionHeadingData", old, 2000));
    QCOMPARE(feed.counters(kRobot).visionTooOld, 1L);
    QCOMPARE(feed.counters(kRobot).visionRefused, 3L);
  }

  void theTraceHoldsEverySourceAndVerdict() {
    const runtime::PoseFusionFeedSettings settings = runtime::builtInRobotFusionSettings();
    runtime::PoseFusionFeed feed(settings);
    const ReportMaker make;
    constexpr int kRobot = 3, kWheelsOnly = 4;
    const double start = 2.8;  // near +π: the heading crosses ±π within seconds
    feed.setStartHeading(kRobot, start);
    const double v = 0.3, w = 0.25, bias = 0.002, dt = 0.1, duration = 130.0;
    const double b = settings.filter.wheelBase, tick = settings.metresPerTick;
    const sim::CompassOptions magnet;
    const double field = std::hypot(magnet.horizontalFieldUt, magnet.verticalFieldUt);
    double left = 0, right = 0, x = 0, y = 0, theta = 0;  // odometry frame: starts at zero
    const int refusedAt = 700;
    for (int k = 0; k <= int(duration / dt); ++k) {
      const double t = 1.0 + k * dt;
      if (k > 0) {
        left += (v - w * b / 2) * dt;
        right += (v + w * b / 2) * dt;
        x += v * dt * std::cos(theta + w * dt / 2);
        y += v * dt * std::sin(theta + w * dt / 2);
        theta = normaliseAngle(theta + w * dt);
      }
      const double ticksL = std::round(left / tick), ticksR = std::round(right / tick);
      feed.onReport(make.deadReckoning(kRobot, t, ticksL, ticksR, x, y, theta));
      feed.onReport(make.imu(kRobot, t, w + bias));
      feed.onReport(make.compass(kRobot, t, normaliseAngle(start + theta), field, k != refusedAt));
      feed.onReport(make.deadReckoning(kWheelsOnly, t, ticksL, ticksR, x, y, theta));
    }

    QVERIFY(!feed.trace(kWheelsOnly));  // no gyro: no filter, nothing traced
    const fusion::HeadingTrace *trace = feed.trace(kRobot);
    QVERIFY(trace);
    const double end = 1.0 + duration;
    QCOMPARE(trace->latestTime(), end);
    // Two minutes kept, one entry per step.
    QVERIFY(trace->steps().front().time >= end - trace->keepSeconds() - 1e-9);
    QVERIFY(trace->steps().size() >= 1190 && trace->steps().size() <= 1201);

    // World frame, unwrapped: continuous across ±π, and the wheels (exact here) on the truth.
    for (std::size_t i = 1; i < trace->steps().size(); ++i) {
      const auto &a = trace->steps()[i - 1], &c = trace->steps()[i];
      QVERIFY(std::fabs(c.wheels - a.wheels) < 0.05 && std::fabs(c.gyro - a.gyro) < 0.05 && std::fabs(c.fused - a.fused) < 0.05);
    }
    const double truth = start + w * duration;
    const fusion::HeadingTrace::Step &last = trace->steps().back();
    QVERIFY2(std::fabs(last.wheels - truth) < 1e-3, qPrintable(QString("wheels %1 truth %2").arg(last.wheels).arg(truth)));
    qInfo("after %.0f s: wheels %.4f°, gyro %.3f°, fused %.3f° off the truth", duration, (last.wheels - truth) * 180 / M_PI,
          (last.gyro - truth) * 180 / M_PI, (last.fused - truth) * 180 / M_PI);
    // The raw gyro drifts by its bias; the filter, told by wheels and compass, does not.
    QVERIFY2(std::fabs(last.gyro - truth - bias * duration) < 0.01 * bias * duration + 1e-3,
             qPrintable(QString("gyro %1 truth %2").arg(last.gyro).arg(truth)));
    QVERIFY2(std::fabs(last.fused - truth) < 0.2 * std::fabs(last.gyro - truth),
             qPrintable(QString("fused %1 gyro %2 truth %3").arg(last.fused).arg(last.gyro).arg(truth)));

    // Every compass reading of the kept window, wrapped, with its verdict: the one the
    // firmware refused is marked refused; the calm rest is used.
    int used = 0, refused = 0;
    bool sawFirmwareRefusal = false;
    for (const fusion::HeadingTrace::Reading &r : trace->compass()) {
      QVERIFY(r.heading > -M_PI - 1e-9 && r.heading <= M_PI + 1e-9);
      (r.used ? used : refused) += 1;
      if (std::fabs(r.time - (1.0 + refusedAt * dt)) < 1e-6) {
        QVERIFY(!r.used);
        sawFirmwareRefusal = true;
      }
    }
    QVERIFY(sawFirmwareRefusal);
    QVERIFY2(used > 0.9 * trace->compass().size(), qPrintable(QString("%1 used, %2 refused").arg(used).arg(refused)));
    QVERIFY(refused >= 1 && refused <= feed.counters(kRobot).compassRefused);
  }
};

QTEST_APPLESS_MAIN(TestPoseFusionFeed)
#include "test_pose_fusion_feed.moc"
