#pragma once
// The occupancy grid as the 3D view's floor: one conversion for the world grid of the live
// view and the recorded grids (map_snapshots) of a session's view.

#include "maps/occupancy_grid.h"
#include "scene_types.h"

namespace cairn::view3d {

/// Free cells 0, occupied 100, unknown -1. The floor has square cells: a grid whose cells
/// are not square (MAPINFO allows it) is drawn with its cell width, close enough for a floor.
FloorGrid floorFromGrid(const maps::OccupancyGrid &grid);

}  // namespace cairn::view3d
