#pragma once
// Hand edits of an OccupancyGrid for the grid editor (issue 7): the cells a brush, a line,
// a rectangle or a flood fill covers, and edits as lists of changed cells with their old
// and new states, so the editor's undo stack stores only what changed (a brush stroke on a
// 2000 × 2000 grid is a few hundred cells, not a copy of four million).
// Also the corner points of a planned cell path, which become a robot's waypoint list.

#include "maps/line_map.h"
#include "maps/map_result.h"
#include "maps/occupancy_grid.h"

#include <cstdint>
#include <vector>

namespace cairn::maps {

struct CellChange {
  uint32_t index = 0;  ///< OccupancyGrid::indexOf
  CellState before = CellState::Unknown;
  CellState after = CellState::Unknown;
  bool operator==(const CellChange &) const = default;
};
using GridEdit = std::vector<CellChange>;

/// A square-ish disc brush: the cells within `radius` cells (Euclidean, centre to centre) of
/// `centre`, clipped to the grid. Radius 0 is the one cell.
std::vector<CellIndex> brushCells(const OccupancyGrid &grid, CellIndex centre, int radius);
/// Bresenham's line from a to b (both ends included), each cell stamped with the brush.
std::vector<CellIndex> lineCells(const OccupancyGrid &grid, CellIndex a, CellIndex b, int radius);
/// The axis-aligned rectangle with corners a and b: filled, or its outline stamped with the brush.
std::vector<CellIndex> rectangleCells(const OccupancyGrid &grid, CellIndex a, CellIndex b, bool filled, int radius);
/// The 4-connected region of cells in the seed's state, seed included; empty off the grid.
std::vector<CellIndex> floodFillCells(const OccupancyGrid &grid, CellIndex seed);

/// Sets `cells` (duplicates and cells off the grid are skipped) to `state`; returns the
/// cells that changed, in the order given.
GridEdit paintCells(OccupancyGrid &grid, const std::vector<CellIndex> &cells, CellState state);
/// Replays an edit (after states) or reverts it (before states, in reverse order).
void applyEdit(OccupancyGrid &grid, const GridEdit &edit);
void revertEdit(OccupancyGrid &grid, const GridEdit &edit);

/// Plan scale from two clicked plan pixels and the real distance between them.
/// Errors: the points coincide, or the distance is not a positive number.
MapResult<double> cmPerPixelFromTwoPoints(PlanPixel a, PlanPixel b, double metres);

/// The points of a path where its direction changes, with both ends: a straight run of
/// cells becomes one leg, so a robot gets a few waypoints instead of one per cell.
std::vector<WorldPoint> pathCorners(const std::vector<WorldPoint> &path);

}  // namespace cairn::maps
