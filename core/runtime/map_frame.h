#pragma once
// The SLAM filter's own frame is the world frame shifted by a map origin: a line through the
// frame's origin has ρ ≈ 0, where its Hessian normal flips and one wall becomes two
// features. So the origin is put where no wall's line passes (originAwayFromWalls), and
// every snapshot is turned back into the world frame (toWorldFrame) before anyone sees it.

#include "slam/slam_snapshot.h"

#include <QString>

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace cairn::runtime {

using WallSegments = std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>;

/// The point of the walls' bounding box farthest from every wall's infinite line.
Eigen::Vector2d originAwayFromWalls(const WallSegments &walls);
/// The walls of a line-map file (world frame); empty when it cannot be read.
WallSegments wallsOfLineMapFile(const QString &path);
/// A snapshot of the filter frame (origin at `origin` of the world) in the world frame:
/// poses, points, lines (ρ grows by the origin's projection on the normal, with the
/// covariance transformed alike) and planes with their boundaries.
slam::SlamSnapshot toWorldFrame(const slam::SlamSnapshot &filterFrame, const Eigen::Vector2d &origin);

}  // namespace cairn::runtime
