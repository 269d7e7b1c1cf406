#include "eval/trajectory_metrics.h"

#include "slam/angle.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace cairn::eval {

using slam::normaliseAngle;

namespace {

Eigen::Vector3d between(const Eigen::Vector3d &a, const Eigen::Vector3d &b) {
  const double c = std::cos(a(2)), s = std::sin(a(2));
  const Eigen::Vector2d d = b.head<2>() - a.head<2>();
  return {c * d(0) + s * d(1), -s * d(0) + c * d(1), normaliseAngle(b(2) - a(2))};
}

}  // namespace

namespace {

/// P(χ²₃ ≤ x), exact: erf(√(x/2)) − √(2x/π)·e^(−x/2).
double chiSquare3Cdf(double x) {
  if (x <= 0) return 0.0;
  return std::erf(std::sqrt(x / 2.0)) - std::sqrt(2.0 * x / M_PI) * std::exp(-x / 2.0);
}

/// Its inverse by bisection: the gates' Wilson–Hilferty approximation (slam/chi_square.h) is
/// 16 % off in the lower tail at 3 dof, where this test needs it.
double chiSquare3Quantile(double p) {
  double lo = 0.0, hi = 100.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chiSquare3Cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

NeesBounds neesBounds95() {
  static const NeesBounds bounds{chiSquare3Quantile(0.025), chiSquare3Quantile(0.975)};
  return bounds;
}

TrajectoryErrors evaluateTrajectory(const std::vector<PoseSample> &samples, double rpeWindow) {
  TrajectoryErrors e;
  const size_t n = samples.size();
  e.samples = static_cast<int>(n);
  if (n == 0) return e;
  Eigen::Vector2d me = Eigen::Vector2d::Zero(), mg = Eigen::Vector2d::Zero();
  for (const auto &s : samples) {
    me += s.estimate.head<2>();
    mg += s.truth.head<2>();
  }
  me /= static_cast<double>(n);
  mg /= static_cast<double>(n);
  // Closed-form 2D Umeyama (no scale): the rotation maximising Σ gᵀ R e.
  double sxx = 0, sxy = 0;
  for (const auto &s : samples) {
    const Eigen::Vector2d a = s.estimate.head<2>() - me, b = s.truth.head<2>() - mg;
    sxx += a.dot(b);
    sxy += a(0) * b(1) - a(1) * b(0);
  }
  const double phi = std::atan2(sxy, sxx);
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(phi).toRotationMatrix();
  const Eigen::Vector2d t = mg - R * me;
  double aligned = 0, unaligned = 0, nees = 0;
  int neesCount = 0, above = 0, below = 0;
  const NeesBounds bounds = neesBounds95();
  for (const auto &s : samples) {
    aligned += (R * s.estimate.head<2>() + t - s.truth.head<2>()).squaredNorm();
    unaligned += (s.estimate.head<2>() - s.truth.head<2>()).squaredNorm();
    if (s.covariance.trace() > 0) {
      Eigen::Vector3d d = s.estimate - s.truth;
      d(2) = normaliseAngle(d(2));
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(s.covariance);
      const double v = d.dot(ldlt.solve(d));
      nees += v;
      ++neesCount;
      above += v > bounds.high ? 1 : 0;
      below += v < bounds.low ? 1 : 0;
    }
  }
  e.ateAligned = std::sqrt(aligned / static_cast<double>(n));
  e.ateUnaligned = std::sqrt(unaligned / static_cast<double>(n));
  e.neesMean = neesCount > 0 ? nees / neesCount : 0.0;
  e.neesShareAbove = neesCount > 0 ? double(above) / neesCount : 0.0;
  e.neesShareBelow = neesCount > 0 ? double(below) / neesCount : 0.0;

  double rpe = 0;
  int rpeCount = 0;
  size_t j = 0;
  for (size_t i = 0; i < n; ++i) {
    while (j < n && samples[j].time < samples[i].time + rpeWindow) ++j;
    if (j >= n) break;
    const Eigen::Vector3d de = between(samples[i].estimate, samples[j].estimate);
    const Eigen::Vector3d dg = between(samples[i].truth, samples[j].truth);
    rpe += (de.head<2>() - dg.head<2>()).squaredNorm();
    ++rpeCount;
  }
  e.rpe = rpeCount > 0 ? std::sqrt(rpe / rpeCount) : 0.0;
  return e;
}

}  // namespace cairn::eval
