// The simulator's sensor errors for pose fusion (issue 16): gyro scale error, accelerometer
// bias and scale, wheel slip events and the late vision heading — each off by default, so
// every existing seed gives the same readings as before.
#include <QtTest>

#include <cmath>
#include <map>

#include "common/angle.h"
#include "sim/simulator.h"

using namespace cairn::sim;

namespace {

constexpr double kDeg = M_PI / 180.0;

World box() { return World::fromSegments({{-10, -10, 10, -10}, {10, -10, 10, 10}, {10, 10, -10, 10}, {-10, 10, -10, -10}}); }

RobotOptions quiet() {
  RobotOptions o;
  o.seed = 5;
  SensorSetOptions &s = o.sensors;
  s.laser.enabled = s.ultrasonic.enabled = s.infrared.enabled = s.bumpers.enabled = s.landmarks.enabled = false;
  s.battery.enabled = s.depthCamera.enabled = s.compass.enabled = false;
  return o;
}

}  // namespace

class TestSimInertial : public QObject {
  Q_OBJECT
 private slots:
  void newSensorErrorsAreOffByDefault() {
    const SensorSetOptions s;
    QVERIFY(!s.visionHeading.enabled);
    QCOMPARE(s.gyro.scaleError, 0.0);
    QCOMPARE(s.accelerometer.bias, 0.0);
    QCOMPARE(s.accelerometer.scaleError, 0.0);
    QCOMPARE(BodyOptions{}.slipEventRate, 0.0);
    World w = box();
    Robot r(w, RobotOptions{});
    r.setVelocity(0.2, 0.3);
    for (int i = 0; i < 300; ++i) r.step(0.01);
    for (const SensorReading &reading : r.takeReadings()) QVERIFY(!std::holds_alternative<VisionHeadingReading>(reading));
  }

  void gyroScaleErrorScalesTheRate() {
    World w = box();
    RobotOptions o = quiet();
    o.sensors.gyro.bias = 0.01;
    o.sensors.gyro.biasRandomWalk = 0.0;
    o.sensors.gyro.sigma = 0.0;
    o.sensors.gyro.scaleError = 0.05;
    Robot r(w, o);
    r.setVelocity(0.0, 0.5);
    for (int i = 0; i < 200; ++i) r.step(0.01);
    const double expected = 1.05 * r.state().w + 0.01;
    QVERIFY(std::fabs(r.gyro().wz - expected) < 1e-12);
    QCOMPARE(r.gyroBias(), 0.01);
  }

  void accelerometerBiasAndScale() {
    World w = box();
    RobotOptions o = quiet();
    o.sensors.accelerometer.sigma = 0.0;
    o.sensors.accelerometer.bias = 0.07;
    o.sensors.accelerometer.scaleError = 0.1;
    Robot r(w, o);
    r.step(0.01);
    QVERIFY(std::fabs(r.accelerometer().ax - 0.07) < 1e-12);  // at rest: the bias alone
    r.setVelocity(0.3, 0.0);
    r.step(0.01);
    QVERIFY(std::fabs(r.accelerometer().ax - (1.1 * r.state().accel + 0.07)) < 1e-12);
  }

  void slipEventsLoseGroundTravelNotEncoderCounts() {
    World w = box();
    RobotOptions o = quiet();
    o.body.slipSigma = 0.0;
    RobotOptions slipping = o;
    slipping.body.slipEventRate = 2.0;  // per metre: several on a 3 m run
    slipping.body.slipEventLength = 0.2;
    slipping.body.slipEventLoss = 0.5;
    Robot a(w, o), b(w, slipping);
    a.setVelocity(0.3, 0.0);
    b.setVelocity(0.3, 0.0);
    for (int i = 0; i < 1000; ++i) a.step(0.01), b.step(0.01);
    QCOMPARE(a.leftTicks(), b.leftTicks());
    QCOMPARE(a.rightTicks(), b.rightTicks());
    QVERIFY2(b.state().distance < a.state().distance - 0.1, qPrintable(QStringLiteral("%1 vs %2").arg(b.state().distance).arg(a.state().distance)));
    QVERIFY(std::fabs(b.pose().theta) > 1.0 * kDeg);  // one wheel at a time slips: the robot turns
  }

  void visionHeadingIsLateBoundedAndSometimesMissing() {
    World w = box();
    RobotOptions o = quiet();
    VisionHeadingOptions &v = o.sensors.visionHeading;
    v.enabled = true;
    v.rateHz = 5.0;
    v.latency = 0.3;
    v.sigmaDeg = 0.5;
    v.boundDeg = 0.6;
    v.dropout = 0.2;
    Robot r(w, o);
    r.setVelocity(0.0, 0.4);
    std::map<long, double> truth;  // physics step → true heading
    int frames = 0, atBound = 0;
    for (int i = 1; i <= 6000; ++i) {
      r.step(0.01);
      truth[i] = r.pose().theta;
      for (const SensorReading &reading : r.takeReadings()) {
        const auto *h = std::get_if<VisionHeadingReading>(&reading);
        if (!h) continue;
        ++frames;
        QVERIFY(std::fabs(h->arrival - h->time - 0.3) < 1e-9);
        QVERIFY(r.time() >= h->arrival - 1e-9 && r.time() < h->arrival + 0.01 + 1e-9);  // delivered when due
        const long at = std::lround(h->time / 0.01);
        const double error = cairn::normaliseAngle(h->theta - truth.at(at));
        QVERIFY2(std::fabs(error) <= 0.6 * kDeg + 1e-12, qPrintable(QString::number(error / kDeg)));
        atBound += std::fabs(error) > 0.6 * kDeg - 1e-9;
      }
    }
    // 60 s at 5 Hz = 300 frames, a fifth dropped (binomial: 240 ± 7).
    QVERIFY2(frames > 210 && frames < 270, qPrintable(QString::number(frames)));
    QVERIFY(atBound > 0);  // σ 0.5° against a 0.6° bound: some are clipped
  }
};

QTEST_APPLESS_MAIN(TestSimInertial)
#include "test_sim_inertial.moc"
