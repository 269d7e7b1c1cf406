#pragma once
// The true occupancy grid of a world of wall segments, to judge an online grid against
// (issue 15): a cell is occupied when a wall passes within half a cell of its centre (so a
// wall on a cell boundary marks both cells beside it: neither side's echoes are wrong),
// free when it is reachable from a start position without crossing an occupied cell
// (4-connected flood fill: the inside of the building), unknown otherwise (outside, or
// rooms no robot can reach). Plain C++ and Eigen.

#include "maps/occupancy_grid.h"

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace cairn::eval {

using WallList = std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>;

/// The grid over [min, max] (whole cells from min) at `resolution` metres per cell.
maps::OccupancyGrid trueGridOfWalls(const WallList &walls, const std::vector<Eigen::Vector2d> &starts, double resolution,
                                    maps::WorldPoint min, maps::WorldPoint max);

/// The walls' bounding box grown by `margin` metres on every side.
std::pair<maps::WorldPoint, maps::WorldPoint> boundsOfWalls(const WallList &walls, double margin);

}  // namespace cairn::eval
