#pragma once
// Weighted total-least-squares line fit in Hessian form (SPEC §7 Line fit): minimises
// Σ w_i (x_i cos α + y_i sin α − ρ)² with w_i = 1/σ_i², so there is no x/y bias, and
// propagates the range (and optional bearing) noise of every beam into the 2×2
// covariance of (ρ, α) to first order. ρ ≥ 0, α ∈ (−π, π].

#include "slam/line_segment.h"

#include <Eigen/Core>

namespace cairn::slam {

/// One laser return in the sensor frame.
struct ScanPoint {
  double x = 0.0;
  double y = 0.0;
  double range = 0.0;       ///< r [m]
  double cosBearing = 1.0;  ///< beam direction u = (cos φ, sin φ)
  double sinBearing = 0.0;
  double rangeVariance = 1e-4;  ///< σ_r² [m²]; the weight of the point is 1/σ_r²
  int beam = 0;                 ///< index in the scan
};

struct LineFit {
  bool ok = false;
  Eigen::Vector2d params = Eigen::Vector2d::Zero();      ///< (ρ, α)
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< of (ρ, α), first order
  double chi2 = 0.0;         ///< Σ d_i² / σ⊥_i², with σ⊥ the noise of point i across the line
  int dof = 0;               ///< points − 2
  double rms = 0.0;          ///< [m] RMS point-to-line distance
  double maxDistance = 0.0;  ///< [m] largest point-to-line distance
  LineSegment segment;       ///< first and last point projected onto the line
};

/// Running weighted moments of a point set: the closed-form fit in O(1) per added point
/// (line tracking, merge tests). No covariance.
struct LineMoments {
  double w = 0, wx = 0, wy = 0, wxx = 0, wxy = 0, wyy = 0;
  void add(double x, double y, double weight) {
    w += weight;
    wx += weight * x;
    wy += weight * y;
    wxx += weight * x * x;
    wxy += weight * x * y;
    wyy += weight * y * y;
  }
  void add(const LineMoments &o) { w += o.w, wx += o.wx, wy += o.wy, wxx += o.wxx, wxy += o.wxy, wyy += o.wyy; }
  /// (ρ, α) of the weighted TLS line; false when the points do not define a direction.
  bool line(double &rho, double &alpha) const;
};

/// Fits points[0..n) (n ≥ 2). `bearingVariance` [rad²] adds the angular noise of each beam.
LineFit fitLine(const ScanPoint *points, int n, double bearingVariance = 0.0);

}  // namespace cairn::slam
