#pragma once
// The visible extent of a plane feature, like LineSegment for lines: a convex polygon on the
// plane kept beside the state (global frame). Association asks for overlap, a match merges
// the polygons (convex hull of both), so the extent only grows.

#include <Eigen/Core>

#include <vector>

namespace cairn::slam {

/// Orthonormal e1, e2 in the plane with e1 × e2 = normal.
void planeBasis(const Eigen::Vector3d &normal, Eigen::Vector3d &e1, Eigen::Vector3d &e2);

/// Convex hull (Andrew's monotone chain), counter-clockwise, without collinear points.
std::vector<Eigen::Vector2d> convexHull2d(std::vector<Eigen::Vector2d> points);

/// Polygon seen from a sensor at `robot` (x, y, θ) and height `sensorHeight`, to the global frame.
std::vector<Eigen::Vector3d> transformBoundary(const std::vector<Eigen::Vector3d> &sensorFrame, const Eigen::Vector3d &robot,
                                               double sensorHeight);

/// Both polygons projected on the plane (ρ, θ, φ) overlap, or come within `tolerance` metres
/// (separating axis test). A polygon with fewer than 3 corners has no known extent: true.
bool boundariesOverlap(const std::vector<Eigen::Vector3d> &a, const std::vector<Eigen::Vector3d> &b, const Eigen::Vector3d &plane,
                       double tolerance);

/// Convex hull of both polygons, projected on the plane (ρ, θ, φ).
std::vector<Eigen::Vector3d> mergedBoundary(const std::vector<Eigen::Vector3d> &a, const std::vector<Eigen::Vector3d> &b,
                                            const Eigen::Vector3d &plane);

/// Area of the polygon projected on the plane [m²].
double boundaryArea(const std::vector<Eigen::Vector3d> &polygon, const Eigen::Vector3d &plane);

}  // namespace cairn::slam
