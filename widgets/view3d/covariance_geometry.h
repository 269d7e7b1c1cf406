#pragma once
// Outlines of uncertainty, as plain point lists (the scene turns them into lines):
// the ellipse of a 2D covariance, the band of a line feature, a plane's square.

#include <Eigen/Core>

#include <vector>

namespace cairn::view3d {

/// Closed outline (first point not repeated) of the `sigma`-σ ellipse of `covariance`
/// around `centre`. A covariance that is not positive semi-definite gives an empty list.
std::vector<Eigen::Vector2d> covarianceEllipse(const Eigen::Vector2d &centre, const Eigen::Matrix2d &covariance, double sigma,
                                               int segments);

/// Standard deviation, perpendicular to the line (ρ, α), of the point of the line whose
/// coordinate along the line from the foot point ρ(cos α, sin α) is t: δn = δρ − t δα.
double lineOffsetSigma(const Eigen::Matrix2d &covariance, double t);

/// The corners, counter-clockwise about the normal, of a square of side `extent` on the
/// plane (ρ, θ, φ) — n = (cos θ sin φ, sin θ sin φ, cos φ), n·x = ρ — centred on the
/// point of the plane nearest to (0, 0, centreHeight), so a wall's square stands on the floor.
std::vector<Eigen::Vector3d> planeSquare(const Eigen::Vector3d &params, double extent, double centreHeight);

/// Unit normal of the plane (ρ, θ, φ).
Eigen::Vector3d planeNormal(const Eigen::Vector3d &params);

}  // namespace cairn::view3d
