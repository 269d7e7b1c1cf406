// The pose-fusion adapter's heading trace (what the console's pose-fusion view draws), fed
// decoded reports as the firmware sends them: a robot turning at a constant rate with a
// biased gyro and exact wheels, its compass accepted but for one reading the firmware
// refused. The trace must hold each source's own heading in the world frame, unwrapped,
// the filter's heading closer to the truth than the raw gyro, and every compass reading
// with its verdict; a robot without an IMU has none.
#include "runtime/pose_fusion_feed.h"

#include "common/angle.h"
#include "protocol/protocol_layout.h"
#include "sim/sensors.h"
#include "team/coordinator.h"

#include <QtTest>

#include <cmath>

using namespace cairn;

namespace {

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
    const double clockwiseFromNorth = 90.0 - worldHeading * 180.0 / M_PI;
    return make(
        robot, t, compass_,
        {{"heading", std::fmod(clockwiseFromNorth + 720.0, 360.0)}, {"field", fieldUt}, {"accepted", accepted ? 1.0 : 0.0}});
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

 private slots:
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

QTEST_GUILESS_MAIN(TestPoseFusionFeed)
#include "test_pose_fusion_feed.moc"
