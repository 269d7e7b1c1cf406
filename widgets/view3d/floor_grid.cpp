#include "floor_grid.h"

namespace cairn::view3d {

FloorGrid floorFromGrid(const maps::OccupancyGrid &grid) {
  FloorGrid floor;
  floor.width = grid.cols();
  floor.height = grid.rows();
  floor.cellSize = grid.cellWidth();
  floor.originX = grid.origin().x;
  floor.originY = grid.origin().y;
  floor.cells.reserve(grid.cellCount());
  for (const maps::CellState s : grid.cells())
    floor.cells.push_back(s == maps::CellState::Occupied ? int8_t(100) : s == maps::CellState::Free ? int8_t(0) : int8_t(-1));
  return floor;
}

}  // namespace cairn::view3d
