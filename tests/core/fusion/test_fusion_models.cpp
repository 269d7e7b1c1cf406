// The App. A error models: every analytic Jacobian against central differences, at
// states and inputs away from zero so no term hides behind a zero factor.
#include "fusion/error_models.h"

#include <QtTest>

#include <functional>
#include <sstream>

using namespace cairn::fusion;

namespace {

State sampleState(int variant) {
  State x;
  x << 1.2, -0.7, 0.4 + 0.1 * variant, 0.45 + 0.1 * variant, 0.004, -0.003, 0.006, 0.01, 0.002, 0.21, -0.015, 0.04, 0.02;
  return x;
}

MotionInput sampleInput(int variant) {
  MotionInput u;
  u.time = 3.0;
  u.dt = 0.02;
  u.leftTravel = 0.0051 - 0.002 * variant;
  u.rightTravel = 0.0062 + 0.001 * variant;
  u.gyroRate = 0.3 - 0.5 * variant;
  u.accel = 0.8 - 0.3 * variant;
  return u;
}

template <int Rows>
Eigen::Matrix<double, Rows, kStateSize> numeric(const std::function<Eigen::Matrix<double, Rows, 1>(const State &)> &f, const State &x) {
  Eigen::Matrix<double, Rows, kStateSize> J;
  for (int i = 0; i < kStateSize; ++i) {
    const double h = 1e-6;
    State a = x, b = x;
    a[i] += h;
    b[i] -= h;
    J.col(i) = (f(a) - f(b)) / (2 * h);
  }
  return J;
}

RowJacobian numericRow(const std::function<double(const State &)> &f, const State &x) {
  return numeric<1>([&](const State &s) { return Eigen::Matrix<double, 1, 1>(f(s)); }, x);
}

void compare(const Eigen::MatrixXd &analytic, const Eigen::MatrixXd &num, const char *what) {
  const double err = (analytic - num).cwiseAbs().maxCoeff();
  if (err > 1e-7) {
    std::ostringstream out;
    out << "analytic\n" << analytic << "\nnumeric\n" << num;
    qWarning().noquote() << what << out.str().c_str();
  }
  QVERIFY2(err < 1e-7, qPrintable(QStringLiteral("%1: max difference %2").arg(what).arg(err)));
}

}  // namespace

class TestFusionModels : public QObject {
  Q_OBJECT
 private slots:
  void propagationJacobian_data() {
    QTest::addColumn<int>("variant");
    QTest::addColumn<bool>("accel");
    QTest::newRow("turning left, accelerometer") << 0 << true;
    QTest::newRow("turning right, accelerometer") << 1 << true;
    QTest::newRow("turning right, no accelerometer") << 1 << false;
  }
  void propagationJacobian() {
    QFETCH(int, variant);
    QFETCH(bool, accel);
    const State x = sampleState(variant);
    MotionInput u = sampleInput(variant);
    u.hasAccel = accel;
    const double base = 0.35;
    const Jacobian F = propagateJacobian(x, u, base);
    const auto num = numeric<kStateSize>([&](const State &s) { return State(propagate(s, u, base)); }, x);
    compare(F, num, "propagate");
  }

  void processNoiseIsTheInputNoiseCarriedThrough() {
    // Q = G Σ Gᵀ with G = ∂propagate/∂input: check against inputs perturbed numerically.
    const State x = sampleState(0);
    const MotionInput u = sampleInput(0);
    ProcessNoise n;
    n.leftTravel = 1e-4;
    n.rightTravel = 2e-4;
    n.gyroRate = 0.002;
    n.accel = 0.02;
    const Covariance Q = processCovariance(x, u, 0.35, n);
    Eigen::Matrix<double, kStateSize, 4> G;
    const double h = 1e-7;
    for (int k = 0; k < 4; ++k) {
      MotionInput a = u, b = u;
      double *pa[] = {&a.leftTravel, &a.rightTravel, &a.gyroRate, &a.accel};
      double *pb[] = {&b.leftTravel, &b.rightTravel, &b.gyroRate, &b.accel};
      *pa[k] += h;
      *pb[k] -= h;
      G.col(k) = (propagate(x, a, 0.35) - propagate(x, b, 0.35)) / (2 * h);
    }
    const Eigen::Vector4d s(n.leftTravel, n.rightTravel, n.gyroRate, n.accel);
    const Covariance expected = G * s.cwiseAbs2().asDiagonal() * G.transpose();
    QVERIFY((Q - expected).cwiseAbs().maxCoeff() < 1e-12);
    // The random walks land on their own states only.
    ProcessNoise walk;
    walk.gyroBiasStep = 1e-4;
    walk.scaleStep = 1e-5;
    const Covariance W = processCovariance(x, u, 0.35, walk);
    QCOMPARE(W(kGyroBias, kGyroBias), 1e-8);
    QCOMPARE(W(kLeftScale, kLeftScale), 1e-10);
    QCOMPARE(W(kX, kX), 0.0);
  }

  void propagationRemovesTheSensorErrors() {
    // A robot whose left wheel is 1 % large, gyro 2 % fast with a bias: with those errors
    // in the state, the dead reckoning gives the true motion.
    State x = State::Zero();
    x[kLeftScale] = 0.01;
    x[kGyroScale] = 0.02;
    x[kGyroBias] = 0.005;
    MotionInput u;
    u.dt = 0.1;
    u.leftTravel = 0.1 / 1.01;
    u.rightTravel = 0.1;
    u.gyroRate = 0.005;  // bias only: no turn
    const State n = propagate(x, u, 0.35);
    QVERIFY(std::fabs(n[kX] - 0.1) < 1e-12);
    QVERIFY(std::fabs(n[kWheelHeading]) < 1e-12);
    QVERIFY(std::fabs(n[kGyroHeading]) < 1e-12);
  }

  void measurementJacobians() {
    for (int variant : {0, 1}) {
      const State x = sampleState(variant);
      const MotionInput u = sampleInput(variant);
      compare(headingAgreementJacobian(), numericRow([](const State &s) { return headingAgreement(s); }, x), "heading agreement");
      compare(speedAgreementJacobian(x, u), numericRow([&](const State &s) { return speedAgreement(s, u); }, x), "speed agreement");
      compare(compassHeadingJacobian(), numericRow([](const State &s) { return compassHeading(s); }, x), "compass");
      compare(absoluteHeadingJacobian(x, u.gyroRate, 0.013),
              numericRow([&](const State &s) { return absoluteHeading(s, u.gyroRate, 0.013); }, x), "absolute heading");
    }
  }
};

QTEST_APPLESS_MAIN(TestFusionModels)
#include "test_fusion_models.moc"
