#pragma once
// The control center's fused occupancy grid: the coordinators' grids, each placed in the
// global frame by its coordinator's placement, resampled onto one axis-aligned grid. A
// global cell takes the states of the coordinator cells under its centre: occupied when
// any is (a wall one team saw is there for every team's planner), else free when any is,
// else unknown. Plain C++; no Qt.

#include "maps/map_result.h"
#include "maps/occupancy_grid.h"

#include <Eigen/Core>

#include <vector>

namespace cairn::globalmap {

struct PlacedGrid {
  const maps::OccupancyGrid *grid = nullptr;
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  ///< the grid's own axes in the global frame
};

/// Refused: no grid, a cell size not above 0, or a result beyond maxCells.
maps::MapResult<maps::OccupancyGrid> fuseGrids(const std::vector<PlacedGrid> &grids, double resolution,
                                               std::size_t maxCells = 16'000'000);

}  // namespace cairn::globalmap
