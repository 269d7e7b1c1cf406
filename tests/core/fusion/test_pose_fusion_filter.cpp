// PoseFusionFilter: the compass gate, the feedback of the estimated errors, the sensor
// errors found from the sensors' agreement, and the history that applies late headings
// at their own time.
#include "fusion/pose_fusion_filter.h"

#include <QtTest>

#include <cmath>
#include <limits>

using namespace cairn::fusion;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kDt = 0.02;

/// A noise-free robot with known sensor errors driving a fixed pattern of arcs.
struct Truth {
  double x = 0, y = 0, theta = 0, t = 0;
  double leftError = 0.004, rightError = -0.003, gyroBias = 0.003, gyroScale = 0.01;
  MotionInput next(int k) {
    const double v = 0.3, w = 0.4 * std::sin(0.05 * k);
    const double dl = (v - 0.5 * w * 0.35) * kDt, dr = (v + 0.5 * w * 0.35) * kDt;
    x += 0.5 * (dl + dr) * std::cos(theta + 0.5 * w * kDt);
    y += 0.5 * (dl + dr) * std::sin(theta + 0.5 * w * kDt);
    theta += w * kDt;
    t += kDt;
    MotionInput u;
    u.time = t;
    u.dt = kDt;
    u.leftTravel = dl / (1 + leftError);
    u.rightTravel = dr / (1 + rightError);
    u.gyroRate = (1 + gyroScale) * w + gyroBias;
    u.accel = 0.0;
    return u;
  }
};

double maxDifference(const State &a, const State &b) { return (a - b).cwiseAbs().maxCoeff(); }

}  // namespace

class TestPoseFusionFilter : public QObject {
  Q_OBJECT
 private slots:
  void compassAcceptedOnlyWhileTheFieldStaysNearItsStart() {
    PoseFusionOptions o;
    o.fieldThresholdPercent = 5.0;
    PoseFusionFilter f(o, 0, 0, 0, 0);
    QCOMPARE(f.addCompass(0, 0.0, 47.0), CompassVerdict::Accepted);
    QCOMPARE(f.referenceField(), 47.0);
    const State before = f.state();
    QCOMPARE(f.addCompass(0, 5 * kDeg, 47.0 * 1.06), CompassVerdict::FieldDisturbed);
    QCOMPARE(f.addCompass(0, 5 * kDeg, 47.0 * 0.94), CompassVerdict::FieldDisturbed);
    QCOMPARE(maxDifference(f.state(), before), 0.0);  // a refused reading changes nothing
    QCOMPARE(f.addCompass(0, 0.2 * kDeg, 47.0 * 1.04), CompassVerdict::Accepted);
    QVERIFY(f.state()[kGyroHeading] > 0.0);
    // Within the field threshold but 30° off a heading known to 0.1°: the innovation gate.
    QCOMPARE(f.addCompass(0, 30 * kDeg, 47.0), CompassVerdict::Innovation);
    QCOMPARE(f.counters().compassAccepted, uint64_t(2));
    QCOMPARE(f.counters().compassDisturbed, uint64_t(2));
    QCOMPARE(f.counters().compassInnovation, uint64_t(1));
  }

  void compassLockOutEnds() {
    // A filter too sure of its gyro (bias prior 1e-6 rad/s, no random walk, no wheels to
    // compare with) while the gyro is 0.05 rad/s off: each 1 Hz reading is ~2.9° from a
    // heading it believes to 0.5°. Without recovery the gate refuses them all and the
    // heading runs away; with it, the refusals in a row end the lock-out.
    auto run = [](int recoverReadings, double *finalError, double *meanError) {
      PoseFusionOptions o;
      o.useWheelHeading = false;
      o.useAccelerometer = false;
      o.gyroBiasSigma = 1e-6;
      o.gyroBiasRandomWalk = 0.0;
      o.compassRecoverReadings = recoverReadings;
      PoseFusionFilter f(o, 0, 0, 0, 0);
      double truth = 0.0, sum = 0.0;
      int n = 0;
      for (int k = 1; k <= 60 * 50; ++k) {
        MotionInput u;
        u.time = k * kDt;
        u.dt = kDt;
        u.leftTravel = u.rightTravel = 0.3 * kDt;
        u.gyroRate = 0.1 + 0.05;  // true 0.1 rad/s
        u.hasAccel = false;
        truth += 0.1 * kDt;
        f.step(u);
        if (k % 50 == 0) f.addCompass(u.time, std::remainder(truth, 2 * M_PI), 47.0);
        if (u.time > 30.0) {
          sum += std::fabs(std::remainder(f.heading() - truth, 2 * M_PI));
          ++n;
        }
      }
      *finalError = std::fabs(std::remainder(f.heading() - truth, 2 * M_PI)) / kDeg;
      *meanError = sum / n / kDeg;
      return f.counters();
    };
    double lockedFinal = 0, lockedMean = 0, recoveredFinal = 0, recoveredMean = 0;
    const FusionCounters locked = run(0, &lockedFinal, &lockedMean);
    const FusionCounters recovered = run(3, &recoveredFinal, &recoveredMean);
    qInfo(
        "locked out: %.1f° off at the end (mean %.1f°), %llu of 60 readings used; with recovery: %.2f° (mean %.2f°), "
        "%llu used, %llu recoveries",
        lockedFinal, lockedMean, (unsigned long long)locked.compassAccepted, recoveredFinal, recoveredMean,
        (unsigned long long)recovered.compassAccepted, (unsigned long long)recovered.compassRecoveries);
    QVERIFY(locked.compassAccepted <= 2 && locked.compassRecoveries == 0);
    QVERIFY(lockedMean > 45.0);
    // Bounded by what three refusals in a row let the heading drift (3 × 2.9°), not runaway.
    QVERIFY2(recoveredMean < 10.0, qPrintable(QString::number(recoveredMean)));
    QVERIFY(recovered.compassRecoveries >= 10);
  }

  void calibratedOdometryHasNoHeadingJumps() {
    PoseFusionOptions o;
    o.useWheelHeading = false;
    o.useAccelerometer = false;
    o.compassBiasSigma = 0.01 * kDeg;  // the reading moves the heading, not the compass bias
    PoseFusionFilter f(o, 1.0, 2.0, 0.5, 0.0);
    auto drive = [&f](int steps, double rate) {
      for (int k = 0; k < steps; ++k) {
        MotionInput u;
        u.time = f.time() + kDt;
        u.dt = kDt;
        u.leftTravel = u.rightTravel = 0.3 * kDt;
        u.gyroRate = rate;
        u.hasAccel = false;
        QVERIFY(f.step(u));
      }
    };
    // Without updates the calibrated odometry is the filter's pose.
    drive(100, 0.2);
    const Eigen::Vector3d before(f.x(), f.y(), f.heading());
    QVERIFY2((f.calibratedPose() - before).norm() < 1e-12, "no update, yet the two differ");
    // A compass reading 1° off turns the filter's heading, not the calibrated one.
    QCOMPARE(f.addCompass(f.time(), f.heading() + 1.0 * kDeg, 47.0), CompassVerdict::Accepted);
    const double jump = f.heading() - before.z();
    QVERIFY2(jump > 0.3 * kDeg, qPrintable(QString::number(jump / kDeg)));
    QVERIFY(std::fabs(f.calibratedPose().z() - before.z()) < 1e-12);
    // From then on both move by the same increments, each in its own heading.
    const Eigen::Vector3d calibrated = f.calibratedPose();
    const double fusedHeading = f.heading(), fx = f.x(), fy = f.y();
    drive(50, 0.0);
    QVERIFY(std::fabs((f.calibratedPose().z() - calibrated.z()) - (f.heading() - fusedHeading)) < 1e-9);
    const double along = std::hypot(f.x() - fx, f.y() - fy);
    const Eigen::Vector2d moved = f.calibratedPose().head<2>() - calibrated.head<2>();
    QVERIFY(std::fabs(moved.norm() - along) < 1e-9);
    // … turned by the offset the compass put between the two headings.
    const double offset = std::atan2(moved.y(), moved.x()) - std::atan2(f.y() - fy, f.x() - fx);
    QVERIFY2(std::fabs(offset - (calibrated.z() - fusedHeading)) < 1e-9, qPrintable(QString::number(offset / kDeg)));
  }

  void briefOrScatteredRefusalsAreNoLockOut() {
    PoseFusionOptions o;
    PoseFusionFilter f(o, 0, 0, 0, 0);
    QCOMPARE(f.addCompass(0, 0.0, 47.0), CompassVerdict::Accepted);
    auto still = [&f](double t) {
      MotionInput u;
      u.time = t;
      u.dt = t - f.time();
      u.hasAccel = false;
      QVERIFY(f.step(u));
    };
    // Three readings 10° off on one side, but within 1 s (a deflection near iron).
    for (double t : {0.4, 0.8, 1.2}) {
      still(t);
      QCOMPARE(f.addCompass(t, 10 * kDeg, 47.0), CompassVerdict::Innovation);
    }
    // Alternating sides over seconds: scattered, not a wrong estimate.
    double side = 1.0;
    for (double t = 2.0; t < 8.0; t += 1.0, side = -side) {
      still(t);
      QCOMPARE(f.addCompass(t, side * 10 * kDeg, 47.0), CompassVerdict::Innovation);
    }
    // A disturbed reading breaks a streak: two before, one after, never three calm in a row.
    for (double t : {9.0, 10.5}) {
      still(t);
      QCOMPARE(f.addCompass(t, 10 * kDeg, 47.0), CompassVerdict::Innovation);
    }
    still(11.0);
    QCOMPARE(f.addCompass(11.0, 10 * kDeg, 60.0), CompassVerdict::FieldDisturbed);
    still(12.5);
    QCOMPARE(f.addCompass(12.5, 10 * kDeg, 47.0), CompassVerdict::Innovation);
    QCOMPARE(f.counters().compassRecoveries, uint64_t(0));
    // Then a real lock-out: the same side, calm, over 2 s (12.5, 14.0, 15.5).
    still(14.0);
    QCOMPARE(f.addCompass(14.0, 10 * kDeg, 47.0), CompassVerdict::Innovation);
    still(15.5);
    QCOMPARE(f.addCompass(15.5, 10 * kDeg, 47.0), CompassVerdict::Accepted);
    QCOMPARE(f.counters().compassRecoveries, uint64_t(1));
    QVERIFY2(std::fabs(f.heading() - 10 * kDeg) < 1.0 * kDeg, qPrintable(QString::number(f.heading() / kDeg)));
  }

  void heldCompassAppliedAtItsTimeEqualsTheThesisRule() {
    // No disturbance: holding a reading 0.3 s and applying it at its time gives what
    // applying it at once gives.
    PoseFusionOptions now;
    now.useAccelerometer = false;
    PoseFusionOptions held = now;
    held.compassConfirmSeconds = 0.3;
    PoseFusionFilter a(now, 0, 0, 0, 0), b(held, 0, 0, 0, 0);
    Truth truth;
    for (int k = 0; k < 200; ++k) {
      const MotionInput u = truth.next(k);
      a.step(u);
      b.step(u);
      if (k % 5 == 0) {
        QCOMPARE(a.addCompass(u.time, truth.theta + 0.3 * kDeg, 47.0), CompassVerdict::Accepted);
        QCOMPARE(b.addCompass(u.time, truth.theta + 0.3 * kDeg, 47.0), CompassVerdict::Held);
      }
    }
    for (int k = 200; k < 220; ++k) {  // no readings: the last held ones come due
      const MotionInput u = truth.next(k);
      a.step(u);
      b.step(u);
    }
    QCOMPARE(b.counters().compassAccepted, a.counters().compassAccepted);
    QVERIFY2(maxDifference(a.state(), b.state()) < 1e-9, qPrintable(QString::number(maxDifference(a.state(), b.state()))));
  }

  void heldCompassDroppedNearADisturbance() {
    PoseFusionOptions o;
    o.fieldThresholdPercent = 5.0;
    o.compassConfirmSeconds = 0.3;
    PoseFusionFilter f(o, 0, 0, 0, 0);
    Truth truth;
    double t = 0;
    auto advance = [&](int steps) {
      for (int i = 0; i < steps; ++i) {
        const MotionInput u = truth.next(int(t / kDt));
        f.step(u);
        t = u.time;
      }
    };
    advance(5);
    QCOMPARE(f.addCompass(t, truth.theta, 47.0), CompassVerdict::Held);  // reference field
    advance(20);                                                         // 0.4 s: confirmed
    QCOMPARE(f.counters().compassAccepted, uint64_t(1));
    QCOMPARE(f.addCompass(t, truth.theta, 47.0), CompassVerdict::Held);
    advance(5);                                                                          // 0.1 s later ...
    QCOMPARE(f.addCompass(t, truth.theta, 47.0 * 1.1), CompassVerdict::FieldDisturbed);  // ... iron
    advance(5);
    QCOMPARE(f.addCompass(t, truth.theta, 47.0), CompassVerdict::NearDisturbance);  // 0.1 s after it
    advance(40);
    QCOMPARE(f.counters().compassAccepted, uint64_t(1));  // the held one was dropped
    QCOMPARE(f.counters().compassNearDisturbance, uint64_t(2));
    QCOMPARE(f.addCompass(t, truth.theta, 47.0), CompassVerdict::Held);  // calm again
    advance(20);
    QCOMPARE(f.counters().compassAccepted, uint64_t(2));
  }

  void estimatedErrorsAreFedBackAndReset() {
    PoseFusionOptions o;
    o.useAccelerometer = false;
    o.useWheelHeading = false;  // the step below is then the dead reckoning alone
    PoseFusionFilter f(o, 0, 0, 0, 0);
    MotionInput still;
    still.dt = kDt;
    still.gyroRate = 0.004;  // a gyro bias seen at standstill
    for (int k = 0; k < 10; ++k) {
      still.time = (k + 1) * kDt;
      f.step(still);
    }
    const State before = f.state();
    f.addCompass(f.time(), 0.5 * kDeg, 47.0);
    // The correction went into the state; the error state is zero again.
    QVERIFY(f.lastCorrection().norm() > 0.0);
    QVERIFY(maxDifference(f.state(), State(before + f.lastCorrection())) < 1e-15);
    QCOMPARE(f.errorState().norm(), 0.0);
    // The next step's dead reckoning uses the corrected gyro: a reading equal to the
    // estimated bias turns nothing.
    MotionInput u = still;
    u.time = f.time() + kDt;
    u.gyroRate = f.state()[kGyroBias];
    const double heading = f.state()[kGyroHeading];
    f.step(u);
    QVERIFY(std::fabs(f.state()[kGyroHeading] - heading) < 1e-9);
  }

  void gyroBiasFoundAtStandstillFromTheWheels() {
    // Wheels still, the gyro reads its bias: the heading agreement gives the bias away.
    PoseFusionOptions o;
    PoseFusionFilter f(o, 0, 0, 0, 0);
    MotionInput still;
    still.dt = kDt;
    still.gyroRate = 0.004;
    for (int k = 0; k < 250; ++k) {
      still.time = (k + 1) * kDt;
      f.step(still);
    }
    QVERIFY2(std::fabs(f.state()[kGyroBias] - 0.004) < 2e-4, qPrintable(QString::number(f.state()[kGyroBias])));
    QVERIFY(std::fabs(f.heading()) < 0.1 * kDeg);
  }

  void wheelDifferenceFoundFromGyroAndCompass() {
    // Left and right wheel errors of opposite sign curve the wheel heading; with the
    // compass holding the heading, the filter learns k_R − k_L.
    PoseFusionOptions o;
    o.useAccelerometer = false;
    PoseFusionFilter f(o, 0, 0, 0, 0);
    Truth truth;
    truth.gyroScale = 0.0;
    for (int k = 0; k < 3000; ++k) {
      f.step(truth.next(k));
      if (k % 5 == 0) f.addCompass(truth.t, truth.theta, 47.0);
    }
    const double est = f.state()[kRightScale] - f.state()[kLeftScale];
    const double real = truth.rightError - truth.leftError;
    QVERIFY2(std::fabs(est - real) < 1e-3, qPrintable(QStringLiteral("k_R − k_L %1, truth %2").arg(est).arg(real)));
    QVERIFY2(std::fabs(f.state()[kGyroBias] - truth.gyroBias) < 3e-4, qPrintable(QString::number(f.state()[kGyroBias])));
    QVERIFY(std::hypot(f.x() - truth.x, f.y() - truth.y) < 0.05);
  }

  void lateHeadingAtItsTimeEqualsTheSameHeadingOnTime() {
    PoseFusionOptions o;
    o.useAccelerometer = false;
    PoseFusionFilter onTime(o, 0, 0, 0, 0), late(o, 0, 0, 0, 0);
    Truth truth;
    const int taken = 200, delivered = 215;  // 0.3 s late
    double takenTime = 0, takenHeading = 0;
    for (int k = 0; k < 260; ++k) {
      const MotionInput u = truth.next(k);
      onTime.step(u);
      late.step(u);
      if (k % 5 == 0) {  // compass readings inside the replayed stretch too
        onTime.addCompass(u.time, truth.theta + 0.2 * kDeg, 47.0);
        late.addCompass(u.time, truth.theta + 0.2 * kDeg, 47.0);
      }
      if (k == taken) {
        takenTime = u.time;
        takenHeading = truth.theta - 0.4 * kDeg;
        QCOMPARE(onTime.addAbsoluteHeading(takenTime, takenHeading), DelayedVerdict::Applied);
      }
      if (k == delivered) QCOMPARE(late.addAbsoluteHeading(takenTime, takenHeading), DelayedVerdict::Applied);
      if (k > taken && k < delivered) QVERIFY(maxDifference(onTime.state(), late.state()) > 0.0);
    }
    QVERIFY2(maxDifference(onTime.state(), late.state()) < 1e-9,
             qPrintable(QString::number(maxDifference(onTime.state(), late.state()))));
    QVERIFY((onTime.covariance() - late.covariance()).cwiseAbs().maxCoeff() < 1e-12);
    QCOMPARE(late.counters().replayedSteps, uint64_t(delivered - taken + 1));
    QCOMPARE(late.counters().steps, onTime.counters().steps);
  }

  void lateHeadingOnArrivalIsWorseThanAtItsTime() {
    // Turning at 0.4 rad/s, a heading 0.3 s late is 7° stale: applied as current it pulls
    // the estimate off, applied at its time it does not.
    PoseFusionOptions o;
    o.useAccelerometer = false;
    o.useWheelHeading = false;
    PoseFusionOptions arrival = o;
    arrival.delay = DelayHandling::OnArrival;
    PoseFusionFilter atTime(o, 0, 0, 0, 0), onArrival(arrival, 0, 0, 0, 0);
    Truth truth;
    std::vector<std::pair<double, double>> taken;  // (time, heading)
    double errAtTime = 0, errOnArrival = 0;
    for (int k = 0; k < 1500; ++k) {
      const MotionInput u = [&] {
        MotionInput m = truth.next(k);
        return m;
      }();
      atTime.step(u);
      onArrival.step(u);
      if (k % 10 == 0) taken.emplace_back(u.time, truth.theta);
      while (!taken.empty() && taken.front().first <= u.time - 0.3 + 1e-9) {
        atTime.addAbsoluteHeading(taken.front().first, taken.front().second);
        onArrival.addAbsoluteHeading(taken.front().first, taken.front().second);
        taken.erase(taken.begin());
      }
      if (k > 500) {
        errAtTime += std::pow(atTime.heading() - truth.theta, 2);
        errOnArrival += std::pow(onArrival.heading() - truth.theta, 2);
      }
    }
    QVERIFY2(errAtTime < 0.1 * errOnArrival, qPrintable(QStringLiteral("%1 vs %2").arg(errAtTime).arg(errOnArrival)));
    QCOMPARE(onArrival.counters().replayedSteps, uint64_t(0));
  }

  void nonFiniteInputIsRefusedAndChangesNothing() {
    PoseFusionFilter f(PoseFusionOptions{}, 0, 0, 0, 0);
    Truth truth;
    for (int k = 0; k < 20; ++k) QVERIFY(f.step(truth.next(k)));
    const State before = f.state();
    const Covariance beforeP = f.covariance();
    MotionInput bad = truth.next(20);
    bad.gyroRate = std::nan("");
    QVERIFY(!f.step(bad));
    bad = truth.next(21);
    bad.dt = 0.0;
    QVERIFY(!f.step(bad));
    QCOMPARE(f.addCompass(f.time(), std::numeric_limits<double>::infinity(), 47.0), CompassVerdict::Invalid);
    QCOMPARE(f.addCompass(f.time(), 0.0, std::nan("")), CompassVerdict::Invalid);
    QCOMPARE(f.addAbsoluteHeading(std::nan(""), 0.0), DelayedVerdict::Invalid);
    QCOMPARE(f.counters().invalidInputs, uint64_t(5));
    QCOMPARE(f.referenceField(), 0.0);  // a bad reading sets no reference
    QCOMPARE(maxDifference(f.state(), before), 0.0);
    QCOMPARE((f.covariance() - beforeP).cwiseAbs().maxCoeff(), 0.0);
    QVERIFY(f.state().allFinite());
  }

  void headingOlderThanTheHistoryIsRefused() {
    PoseFusionOptions o;
    o.historySeconds = 0.2;
    PoseFusionFilter f(o, 0, 0, 0, 0);
    Truth truth;
    for (int k = 0; k < 100; ++k) f.step(truth.next(k));
    QVERIFY(f.historySize() <= std::size_t(0.2 / kDt) + 2);
    const State before = f.state();
    QCOMPARE(f.addAbsoluteHeading(f.time() - 0.5, 0.0), DelayedVerdict::TooOld);
    QCOMPARE(f.addAbsoluteHeading(f.time() + 0.5, 0.0), DelayedVerdict::InFuture);
    QCOMPARE(maxDifference(f.state(), before), 0.0);
    QCOMPARE(f.counters().visionTooOld, uint64_t(1));
    QCOMPARE(f.counters().visionInFuture, uint64_t(1));
    QCOMPARE(f.addAbsoluteHeading(f.time() - 0.1, truth.theta), DelayedVerdict::Applied);
  }
};

QTEST_APPLESS_MAIN(TestPoseFusionFilter)
#include "test_pose_fusion_filter.moc"
