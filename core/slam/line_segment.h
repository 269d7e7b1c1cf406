#pragma once
// The visible extent of a line feature (SPEC §7 Segments): end points kept beside the state.
// Two collinear segments overlap when an end point of either projects inside the other.

#include <Eigen/Core>

namespace cairn::slam {

struct LineSegment {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();

  double length() const { return (b - a).norm(); }

  /// u = ((C−A)·(B−A)) / |B−A|²; C projects inside AB when 0 ≤ u ≤ 1.
  double projectionParameter(const Eigen::Vector2d &c) const;
  bool projectsInside(const Eigen::Vector2d &c, double tolerance = 0.0) const;
  /// SPEC rule; `tolerance` in metres lets segments that almost touch count as overlapping.
  bool overlaps(const LineSegment &other, double tolerance = 0.0) const;
  /// Both segments projected on the line (ρ, α); the result spans the longest extent.
  static LineSegment merged(const LineSegment &first, const LineSegment &second, double rho, double alpha);
  /// The segment's end points projected onto the line (ρ, α).
  LineSegment projectedOnto(double rho, double alpha) const;
  /// Maps a segment measured in the robot frame into the global frame.
  LineSegment transformed(const Eigen::Vector3d &pose) const;
};

}  // namespace cairn::slam
