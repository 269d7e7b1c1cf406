#include "slam/line_fit.h"

#include "slam/angle.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cairn::slam {

namespace {

// The normal angle minimising Σ w (n·(p−c))²: 2α = atan2(−2 S_xy, S_yy − S_xx).
inline double normalAngle(double sxx, double sxy, double syy) { return 0.5 * std::atan2(-2.0 * sxy, syy - sxx); }

constexpr double kDegenerate = 1e-18;

}  // namespace

bool LineMoments::line(double &rho, double &alpha) const {
  if (!(w > 0.0)) return false;
  const double mx = wx / w, my = wy / w;
  const double sxx = wxx - wx * mx, sxy = wxy - wx * my, syy = wyy - wy * my;
  const double N = -2.0 * sxy, D = syy - sxx;
  if (N * N + D * D <= kDegenerate * w * w) return false;
  alpha = 0.5 * std::atan2(N, D);
  rho = mx * std::cos(alpha) + my * std::sin(alpha);
  if (rho < 0.0) {
    rho = -rho;
    alpha += std::numbers::pi;
  }
  alpha = normaliseAngle(alpha);
  return true;
}

LineFit fitLine(const ScanPoint *pts, int n, double bearingVariance) {
  LineFit fit;
  if (n < 2) return fit;
  double W = 0, mx = 0, my = 0;
  for (int i = 0; i < n; ++i) {
    const double w = 1.0 / pts[i].rangeVariance;
    W += w;
    mx += w * pts[i].x;
    my += w * pts[i].y;
  }
  if (!(W > 0.0) || !std::isfinite(W)) return fit;
  mx /= W;
  my /= W;
  double sxx = 0, sxy = 0, syy = 0;
  for (int i = 0; i < n; ++i) {
    const double w = 1.0 / pts[i].rangeVariance;
    const double dx = pts[i].x - mx, dy = pts[i].y - my;
    sxx += w * dx * dx;
    sxy += w * dx * dy;
    syy += w * dy * dy;
  }
  const double N = -2.0 * sxy, D = syy - sxx;
  const double nd2 = N * N + D * D;
  if (nd2 <= kDegenerate * W * W) return fit;
  double alpha = normalAngle(sxx, sxy, syy);
  double c = std::cos(alpha), s = std::sin(alpha);
  double rho = mx * c + my * s;
  // ρ = x̄ cos α + ȳ sin α ⇒ ∂ρ/∂α = −x̄ sin α + ȳ cos α (before the sign flip).
  const double dRhoDAlpha = -mx * s + my * c;
  double sign = 1.0;
  if (rho < 0.0) {
    sign = -1.0;
    rho = -rho;
    alpha += std::numbers::pi;
  }
  alpha = normaliseAngle(alpha);
  c = std::cos(alpha);
  s = std::sin(alpha);

  // First-order propagation: J_i = ∂(ρ, α)/∂(x_i, y_i) from the closed form; the centroid
  // terms of ∂S/∂p_i vanish because Σ w (p − c) = 0.
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  double chi2 = 0.0, ss = 0.0, maxD = 0.0;
  const double k = 0.5 / nd2;
  for (int i = 0; i < n; ++i) {
    const ScanPoint &p = pts[i];
    const double w = 1.0 / p.rangeVariance;
    const double dx = p.x - mx, dy = p.y - my;
    // dN/dx = −2w dy, dN/dy = −2w dx, dD/dx = −2w dx, dD/dy = 2w dy
    const double dAx = k * (D * (-2.0 * w * dy) - N * (-2.0 * w * dx));
    const double dAy = k * (D * (-2.0 * w * dx) - N * (2.0 * w * dy));
    // ρ row in the unflipped parametrisation, then the sign of the normalisation.
    const double cu = sign * c, su = sign * s;  // the unflipped normal
    const double dRx = sign * ((w / W) * cu + dRhoDAlpha * dAx);
    const double dRy = sign * ((w / W) * su + dRhoDAlpha * dAy);
    // Along the beam (range noise) and across it (bearing noise).
    const double ux = p.cosBearing, uy = p.sinBearing;
    const double jr0 = dRx * ux + dRy * uy, ja0 = dAx * ux + dAy * uy;
    C(0, 0) += p.rangeVariance * jr0 * jr0;
    C(0, 1) += p.rangeVariance * jr0 * ja0;
    C(1, 1) += p.rangeVariance * ja0 * ja0;
    double perpVar = p.rangeVariance * (ux * c + uy * s) * (ux * c + uy * s);
    if (bearingVariance > 0.0) {
      const double tv = bearingVariance * p.range * p.range;
      const double jr1 = -dRx * uy + dRy * ux, ja1 = -dAx * uy + dAy * ux;
      C(0, 0) += tv * jr1 * jr1;
      C(0, 1) += tv * jr1 * ja1;
      C(1, 1) += tv * ja1 * ja1;
      perpVar += tv * (-uy * c + ux * s) * (-uy * c + ux * s);
    }
    const double d = p.x * c + p.y * s - rho;
    ss += d * d;
    maxD = std::max(maxD, std::abs(d));
    chi2 += d * d / std::max(perpVar, 1e-12);
  }
  C(1, 0) = C(0, 1);
  fit.ok = std::isfinite(rho) && std::isfinite(alpha) && C.allFinite();
  fit.params = {rho, alpha};
  fit.covariance = C;
  fit.chi2 = chi2;
  fit.dof = n - 2;
  fit.rms = std::sqrt(ss / n);
  fit.maxDistance = maxD;
  const Eigen::Vector2d normal(c, s);
  const Eigen::Vector2d foot = rho * normal;
  const Eigen::Vector2d dir(-s, c);
  fit.segment.a = foot + dir * dir.dot(Eigen::Vector2d(pts[0].x, pts[0].y) - foot);
  fit.segment.b = foot + dir * dir.dot(Eigen::Vector2d(pts[n - 1].x, pts[n - 1].y) - foot);
  return fit;
}

}  // namespace cairn::slam
