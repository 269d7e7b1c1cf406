#pragma once
// Synthetic laser scans for the line tests and benchmarks: walls as segments in the world,
// a ray cast per beam, Gaussian range noise.

#include "slam/angle.h"
#include "slam/line_segment.h"

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace cairn::slam::test {

/// Range along the beam from `pose` at bearing `bearing` (robot frame); +∞ when nothing is hit.
inline double castRay(const std::vector<LineSegment> &walls, const Eigen::Vector3d &pose, double bearing) {
  const double a = pose(2) + bearing;
  const Eigen::Vector2d o = pose.head<2>();
  const Eigen::Vector2d d(std::cos(a), std::sin(a));
  double best = std::numeric_limits<double>::infinity();
  for (const auto &w : walls) {
    const Eigen::Vector2d e = w.b - w.a;
    const double den = d(0) * (-e(1)) - d(1) * (-e(0));
    if (std::abs(den) < 1e-12) continue;
    const Eigen::Vector2d r = w.a - o;
    const double t = (r(0) * (-e(1)) - r(1) * (-e(0))) / den;
    const double u = (d(0) * r(1) - d(1) * r(0)) / den;
    if (t > 1e-9 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
  }
  return best;
}

struct SyntheticScan {
  double angleMin = -M_PI / 2;
  double angleStep = M_PI / 360;
  std::vector<double> ranges;
};

inline SyntheticScan makeScan(const std::vector<LineSegment> &walls, const Eigen::Vector3d &pose, double sigma, std::mt19937 &rng,
                              int beams = 361, double angleMin = -M_PI / 2, double angleStep = M_PI / 360) {
  SyntheticScan s;
  s.angleMin = angleMin;
  s.angleStep = angleStep;
  s.ranges.resize(static_cast<size_t>(beams));
  std::normal_distribution<double> g(0.0, sigma);
  for (int i = 0; i < beams; ++i) {
    const double r = castRay(walls, pose, angleMin + angleStep * i);
    s.ranges[static_cast<size_t>(i)] = std::isfinite(r) ? r + (sigma > 0 ? g(rng) : 0.0) : 100.0;
  }
  return s;
}

inline LineSegment wall(double ax, double ay, double bx, double by) {
  LineSegment s;
  s.a = {ax, ay};
  s.b = {bx, by};
  return s;
}

/// (ρ, α) of the infinite line through a segment, ρ ≥ 0.
inline Eigen::Vector2d lineOf(const LineSegment &s) {
  const Eigen::Vector2d d = (s.b - s.a).normalized();
  Eigen::Vector2d n(-d(1), d(0));
  double rho = n.dot(s.a);
  if (rho < 0) {
    rho = -rho;
    n = -n;
  }
  return {rho, std::atan2(n(1), n(0))};
}

}  // namespace cairn::slam::test
