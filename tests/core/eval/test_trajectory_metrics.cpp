// The trajectory measures every report uses (core/eval/trajectory_metrics): ATE after the
// best SE(2) alignment, and the NEES consistency test — its 95 % bounds and the shares of
// samples outside them for a consistent and for an overconfident estimate.
#include "eval/trajectory_metrics.h"

#include <QtTest>

#include <Eigen/Cholesky>

#include <cmath>
#include <random>

using namespace cairn::eval;

namespace {

/// Samples along a curve whose estimate errs by draws of N(0, scale² · P), reported with covariance P.
std::vector<PoseSample> noisySamples(double scale, int n, unsigned seed) {
  Eigen::Matrix3d P;
  P << 0.04, 0.01, 0.0, 0.01, 0.02, 0.002, 0.0, 0.002, 0.01;
  const Eigen::Matrix3d L = P.llt().matrixL();
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<PoseSample> samples;
  for (int i = 0; i < n; ++i) {
    PoseSample s;
    s.time = 0.1 * i;
    s.truth = Eigen::Vector3d(std::cos(0.01 * i) * 5, std::sin(0.01 * i) * 5, 0.01 * i);
    s.estimate = s.truth + scale * L * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    s.covariance = P;
    samples.push_back(s);
  }
  return samples;
}

}  // namespace

class TestTrajectoryMetrics : public QObject {
  Q_OBJECT
 private slots:
  void boundsAreTheChiSquareQuantiles() {
    const NeesBounds b = neesBounds95();
    QVERIFY2(std::abs(b.low - 0.21580) < 1e-4, qPrintable(QString::number(b.low)));    // χ²₃(0.025), from the tables
    QVERIFY2(std::abs(b.high - 9.34840) < 1e-4, qPrintable(QString::number(b.high)));  // χ²₃(0.975)
  }

  void consistentEstimateHasTwoAndAHalfPercentOnEachSide() {
    const TrajectoryErrors e = evaluateTrajectory(noisySamples(1.0, 20000, 7), 1.0);
    QVERIFY2(std::abs(e.neesMean - 3.0) < 0.1, qPrintable(QString::number(e.neesMean)));
    // 20 000 draws: the share's σ is 0.11 %.
    QVERIFY2(e.neesShareAbove > 0.019 && e.neesShareAbove < 0.031, qPrintable(QString::number(e.neesShareAbove)));
    QVERIFY2(e.neesShareBelow > 0.019 && e.neesShareBelow < 0.031, qPrintable(QString::number(e.neesShareBelow)));
  }

  void overconfidentEstimateIsCaught() {
    // Errors twice the claimed σ: NEES ×4, P(χ²₃ > 9.35 / 4) ≈ 0.50 of the samples above the bound.
    const TrajectoryErrors e = evaluateTrajectory(noisySamples(2.0, 20000, 8), 1.0);
    QVERIFY(e.neesMean > 11.0 && e.neesMean < 13.0);
    QVERIFY2(e.neesShareAbove > 0.45 && e.neesShareAbove < 0.56, qPrintable(QString::number(e.neesShareAbove)));
    // And a pessimistic one (errors half the claimed σ) falls below.
    const TrajectoryErrors p = evaluateTrajectory(noisySamples(0.5, 20000, 9), 1.0);
    QVERIFY(p.neesShareAbove < 0.001);
    QVERIFY(p.neesShareBelow > 0.05);
  }

  void alignmentRemovesARigidMotion() {
    std::vector<PoseSample> samples = noisySamples(0.0, 200, 1);
    const double c = std::cos(0.7), s = std::sin(0.7);
    for (PoseSample &p : samples) {
      const Eigen::Vector2d q(c * p.truth.x() - s * p.truth.y() + 3.0, s * p.truth.x() + c * p.truth.y() - 1.0);
      p.estimate = Eigen::Vector3d(q.x(), q.y(), p.truth.z() + 0.7);
      p.covariance.setZero();  // no covariance: no NEES
    }
    const TrajectoryErrors e = evaluateTrajectory(samples, 1.0);
    QVERIFY(e.ateAligned < 1e-9);
    QVERIFY(e.ateUnaligned > 1.0);
    QCOMPARE(e.neesMean, 0.0);
    QCOMPARE(e.neesShareAbove, 0.0);
  }
};

QTEST_GUILESS_MAIN(TestTrajectoryMetrics)
#include "test_trajectory_metrics.moc"
