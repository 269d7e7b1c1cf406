// DeviceClock (issue 16, device time): a robot's clock estimated from its report stream —
// offset and drift under latency and jitter, older acquisition times, reboots, bad input.
#include "team/device_clock.h"

#include <QtTest>

#include <cmath>
#include <random>

using namespace cairn;

namespace {

/// A robot whose clock starts `boot` s into the coordinator's and runs `ppm` fast, reporting
/// ten times a second over a link of `latency` ± `jitter` s (uniform).
struct SimulatedStream {
  double boot = 1000.0, ppm = 80.0, latency = 0.05, jitter = 0.02;
  std::mt19937 rng{7};
  double deviceAt(double local) const { return (local - boot) * (1.0 + ppm * 1e-6); }
  double localOf(double device) const { return boot + device / (1.0 + ppm * 1e-6); }
  /// Feeds reports taken from `from` to `to` (coordinator seconds) into the clock.
  void feed(DeviceClock &clock, double from, double to) {
    std::uniform_real_distribution<double> delay(latency - jitter, latency + jitter);
    for (double t = from; t < to; t += 0.1) clock.observe(deviceAt(t), t + delay(rng));
  }
};

}  // namespace

class TestDeviceClock : public QObject {
  Q_OBJECT
 private slots:
  // The map is the time of taking plus the fastest delay seen (latency − jitter): the same
  // shift for every report, whatever the delay of each; the drift within a few ppm of 80.
  void offsetAndDriftUnderJitter() {
    SimulatedStream s;
    DeviceClock clock;
    QVERIFY(!clock.valid());
    QVERIFY(std::isnan(clock.toLocal(1.0)));
    s.feed(clock, s.boot + 0.5, s.boot + 120.0);
    QVERIFY(clock.valid());
    QCOMPARE(clock.resets(), 0);
    const double fastest = s.latency - s.jitter;
    double worst = 0;
    for (double t = s.boot + 70; t < s.boot + 120; t += 1.3)
      worst = std::max(worst, std::abs(clock.toLocal(s.deviceAt(t)) - (t + fastest)));
    qInfo("mapped time off by at most %.2f ms; clock %.1f ppm fast (true 80)", worst * 1e3, clock.clockFast() * 1e6);
    QVERIFY2(worst < 0.002, qPrintable(QString::number(worst)));
    QVERIFY(std::abs(clock.clockFast() * 1e6 - 80.0) < 10.0);
    // Its standard error is finite and the truth within 3 of it.
    QVERIFY(std::isfinite(clock.driftSigma()));
    QVERIFY2(std::abs(-clock.drift() - 80e-6) < 3 * clock.driftSigma() + 1e-6,
             qPrintable(QString::number(clock.driftSigma() * 1e6)));
    // Arrival timing would be off by the jitter itself: up to 40 ms between two reports.
  }

  // The console busy for the first 8 s (every report 60–100 ms late, as at start-up): the
  // line rests on the fast reports after it, not tilted by the slow stretch.
  void aBusyStretchDoesNotTiltTheLine() {
    SimulatedStream s;
    DeviceClock clock;
    std::uniform_real_distribution<double> busy(0.06, 0.10);
    for (double t = s.boot; t < s.boot + 8.0; t += 0.1) clock.observe(s.deviceAt(t), t + s.latency + busy(s.rng));
    s.feed(clock, s.boot + 8.0, s.boot + 40.0);
    const double fastest = s.latency - s.jitter;
    const double off = clock.toLocal(s.deviceAt(s.boot + 39.0)) - (s.boot + 39.0 + fastest);
    qInfo("after a busy start: mapped %.2f ms off, clock %.1f ± %.1f ppm fast (true 80)", off * 1e3, clock.clockFast() * 1e6,
          clock.driftSigma() * 1e6);
    QVERIFY2(std::abs(off) < 0.002, qPrintable(QString::number(off)));
    QVERIFY(std::abs(clock.clockFast() * 1e6 - 80.0) < 20.0);
  }

  // A scan's fragments go out over later ticks with the time it was taken: older times are
  // normal and change nothing; a reboot (the clock back to zero) starts afresh.
  void olderAcquisitionTimesAndReboots() {
    SimulatedStream s;
    s.jitter = 0.0;
    DeviceClock clock;
    s.feed(clock, s.boot, s.boot + 30.0);
    const double before = clock.toLocal(s.deviceAt(s.boot + 29.0));
    clock.observe(s.deviceAt(s.boot + 29.5), s.boot + 30.3);  // an old scan's last fragment
    QCOMPARE(clock.resets(), 0);
    QVERIFY(std::abs(clock.toLocal(s.deviceAt(s.boot + 29.0)) - before) < 1e-9);

    s.boot += 31.0;  // the robot rebooted: its clock starts at zero again
    s.feed(clock, s.boot, s.boot + 10.0);
    QCOMPARE(clock.resets(), 1);
    QVERIFY(std::abs(clock.toLocal(s.deviceAt(s.boot + 9.0)) - (s.boot + 9.0 + s.latency)) < 1e-3);
  }

  // A clock that jumps forward against the fit (an operator set it; a wrong field) is taken
  // afresh too; non-finite pairs are ignored.
  void jumpsAndBadInput() {
    SimulatedStream s;
    DeviceClock clock;
    s.feed(clock, s.boot, s.boot + 10.0);
    const long seen = clock.observations();
    clock.observe(std::nan(""), s.boot + 10.0);
    clock.observe(5.0, std::numeric_limits<double>::infinity());
    QCOMPARE(clock.observations(), seen);
    clock.observe(s.deviceAt(s.boot + 10.0) + 3600.0, s.boot + 10.1);
    QCOMPARE(clock.resets(), 1);
    QVERIFY(std::abs(clock.toLocal(s.deviceAt(s.boot + 10.0) + 3600.0) - (s.boot + 10.1)) < 1e-9);
  }
};

QTEST_APPLESS_MAIN(TestDeviceClock)
#include "test_device_clock.moc"
