#include "widgets/view3d/covariance_geometry.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace cairn::view3d {

std::vector<Eigen::Vector2d> covarianceEllipse(const Eigen::Vector2d &centre, const Eigen::Matrix2d &covariance, double sigma,
                                               int segments) {
  std::vector<Eigen::Vector2d> out;
  if (!covariance.allFinite() || segments < 3) return out;
  const Eigen::Matrix2d symmetric = 0.5 * (covariance + covariance.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(symmetric);
  if (solver.info() != Eigen::Success) return out;
  const Eigen::Vector2d values = solver.eigenvalues();
  if (values.minCoeff() < -1e-12) return out;
  const Eigen::Matrix2d axes =
      solver.eigenvectors() *
      Eigen::Vector2d(std::sqrt(std::max(values(0), 0.0)), std::sqrt(std::max(values(1), 0.0))).asDiagonal();
  out.reserve(static_cast<std::size_t>(segments));
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    out.push_back(centre + sigma * axes * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return out;
}

double lineOffsetSigma(const Eigen::Matrix2d &covariance, double t) {
  const Eigen::Vector2d j(1.0, -t);
  const double variance = j.dot(covariance * j);
  return variance > 0 && std::isfinite(variance) ? std::sqrt(variance) : 0.0;
}

Eigen::Vector3d planeNormal(const Eigen::Vector3d &params) {
  const double theta = params(1), phi = params(2);
  return {std::cos(theta) * std::sin(phi), std::sin(theta) * std::sin(phi), std::cos(phi)};
}

std::vector<Eigen::Vector3d> planeSquare(const Eigen::Vector3d &params, double extent, double centreHeight) {
  const Eigen::Vector3d n = planeNormal(params);
  const Eigen::Vector3d q(0, 0, centreHeight);
  const Eigen::Vector3d centre = q - (n.dot(q) - params(0)) * n;
  Eigen::Vector3d u = n.cross(Eigen::Vector3d::UnitZ());
  if (u.norm() < 1e-6) u = Eigen::Vector3d::UnitX();  // horizontal plane
  u.normalize();
  const Eigen::Vector3d v = n.cross(u);
  const double h = extent / 2;
  return {centre - h * u - h * v, centre + h * u - h * v, centre + h * u + h * v, centre - h * u + h * v};
}

}  // namespace cairn::view3d
