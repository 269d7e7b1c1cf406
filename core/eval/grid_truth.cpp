#include "eval/grid_truth.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

namespace cairn::eval {

namespace {

double distanceToSegment(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

std::pair<maps::WorldPoint, maps::WorldPoint> boundsOfWalls(const WallList &walls, double margin) {
  double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const auto &[a, b] : walls)
    for (const Eigen::Vector2d &p : {a, b}) {
      x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
      x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
    }
  if (walls.empty()) x0 = y0 = x1 = y1 = 0.0;
  return {maps::WorldPoint{x0 - margin, y0 - margin}, maps::WorldPoint{x1 + margin, y1 + margin}};
}

maps::OccupancyGrid trueGridOfWalls(const WallList &walls, const std::vector<Eigen::Vector2d> &starts, double resolution,
                                    maps::WorldPoint min, maps::WorldPoint max) {
  const int cols = std::max(1, static_cast<int>(std::ceil((max.x - min.x) / resolution - 1e-9)));
  const int rows = std::max(1, static_cast<int>(std::ceil((max.y - min.y) / resolution - 1e-9)));
  maps::OccupancyGrid grid(cols, rows, resolution, resolution, min, maps::CellState::Unknown);
  const double reach = resolution / 2.0 + 1e-9;
  for (const auto &[a, b] : walls) {
    // Only the cells of the segment's box grown by one cell can lie within half a cell.
    const maps::CellIndex lo = grid.cellContaining({std::min(a.x(), b.x()) - resolution, std::min(a.y(), b.y()) - resolution});
    const maps::CellIndex hi = grid.cellContaining({std::max(a.x(), b.x()) + resolution, std::max(a.y(), b.y()) + resolution});
    for (int r = std::max(0, lo.row); r <= std::min(rows - 1, hi.row); ++r)
      for (int c = std::max(0, lo.col); c <= std::min(cols - 1, hi.col); ++c) {
        const maps::WorldPoint centre = grid.cellCentre({c, r});
        if (distanceToSegment(Eigen::Vector2d(centre.x, centre.y), a, b) <= reach) grid.set(c, r, maps::CellState::Occupied);
      }
  }
  std::deque<maps::CellIndex> open;
  for (const Eigen::Vector2d &s : starts)
    if (const auto cell = grid.cellAt({s.x(), s.y()}); cell && grid.at(*cell) == maps::CellState::Unknown) {
      grid.set(*cell, maps::CellState::Free);
      open.push_back(*cell);
    }
  while (!open.empty()) {
    const maps::CellIndex c = open.front();
    open.pop_front();
    for (const maps::CellIndex n : {maps::CellIndex{c.col + 1, c.row}, maps::CellIndex{c.col - 1, c.row},
                                    maps::CellIndex{c.col, c.row + 1}, maps::CellIndex{c.col, c.row - 1}})
      if (grid.contains(n) && grid.at(n) == maps::CellState::Unknown) {
        grid.set(n, maps::CellState::Free);
        open.push_back(n);
      }
  }
  return grid;
}

}  // namespace cairn::eval
