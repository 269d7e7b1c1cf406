#pragma once
// The line map against the true walls: which map lines lie on a wall (distance and angle
// errors), which are spurious, which overlap another on the same wall (duplicates), and
// which walls the laser saw along the true paths but the map missed.

#include "eval/run_report.h"
#include "eval/trajectory_error.h"
#include "slam/slam_snapshot.h"

#include <Eigen/Core>

#include <functional>
#include <map>
#include <vector>

namespace cairn::eval {

struct Wall {
  Eigen::Vector2d a, b;
  double length() const { return (b - a).norm(); }
  Eigen::Vector2d direction() const { return (b - a) / std::max(length(), 1e-12); }
  double distance(const Eigen::Vector2d &p) const;         ///< to the infinite line
  double segmentDistance(const Eigen::Vector2d &p) const;  ///< to the segment
  double along(const Eigen::Vector2d &p) const { return (p - a).dot(direction()); }
};

struct MapMatchOptions {
  double matchDistance = 0.25;  ///< [m] a map line lies on a true wall when both its end points are this close …
  double matchAngleDeg = 10.0;  ///< … and its direction is within this angle
  double minWallLength = 0.5;   ///< [m] shorter true walls are not counted as missed
  int minBeamsSeen = 12;        ///< a true wall counts as seen after this many beams of one scan hit it
};

/// The range along a ray from (x, y) in direction `angle` up to `range` to the first
/// obstacle, ≤ 0 when there is none (sim::World::castRay).
using RayCast = std::function<double(double x, double y, double angle, double range)>;

/// Per wall: whether the firmware laser (180°, 0.5°, 20 m), cast from the true poses every
/// 0.5 s, put minBeamsSeen beams of one scan within 2 cm of it.
std::vector<bool> wallsSeen(const std::vector<Wall> &walls, const std::map<int, std::vector<TruthSample>> &truth,
                            const RayCast &castRay, int minBeamsSeen);

/// The snapshot's lines against `walls`; `seen` from wallsSeen. Fills every MapFigures
/// field but wallsFile.
MapFigures evaluateMap(const slam::SlamSnapshot &snapshot, const std::vector<Wall> &walls, const std::vector<bool> &seen,
                       const MapMatchOptions &options);

/// The snapshot's lines as the report lists them.
std::vector<MapLine> mapLines(const slam::SlamSnapshot &snapshot);

}  // namespace cairn::eval
