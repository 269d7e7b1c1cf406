#include "maps/occupancy_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace cairn::maps {

OccupancyGrid::OccupancyGrid(int cols, int rows, double cellWidth, double cellHeight, WorldPoint origin, CellState fill)
    : cols_(std::max(cols, 0)),
      rows_(std::max(rows, 0)),
      cellWidth_(cellWidth),
      cellHeight_(cellHeight),
      origin_(origin),
      extentWidth_(cols_ * cellWidth),
      extentHeight_(rows_ * cellHeight),
      cells_(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), fill) {
  assert(cellWidth > 0.0 && cellHeight > 0.0);
  if (cols_ == 0 || rows_ == 0) {
    cols_ = rows_ = 0;
    extentWidth_ = extentHeight_ = 0.0;
  }
}

void OccupancyGrid::setExtent(double width, double height) {
  auto clampTo = [](double v, int n, double cell) {
    if (n == 0) return 0.0;
    const double hi = n * cell;
    const double lo = (n - 1) * cell;
    return (v > lo && v <= hi) ? v : hi;
  };
  extentWidth_ = clampTo(width, cols_, cellWidth_);
  extentHeight_ = clampTo(height, rows_, cellHeight_);
}

void OccupancyGrid::fill(CellState s) { std::fill(cells_.begin(), cells_.end(), s); }

std::size_t OccupancyGrid::count(CellState s) const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), s));
}

CellIndex OccupancyGrid::cellContaining(WorldPoint p) const {
  return {static_cast<int>(std::floor((p.x - origin_.x) / cellWidth_)),
          static_cast<int>(std::floor((p.y - origin_.y) / cellHeight_))};
}

std::optional<CellIndex> OccupancyGrid::cellAt(WorldPoint p) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;
  const double col = std::floor((p.x - origin_.x) / cellWidth_);
  const double row = std::floor((p.y - origin_.y) / cellHeight_);
  if (col < 0 || row < 0 || col >= cols_ || row >= rows_) return std::nullopt;
  return CellIndex{static_cast<int>(col), static_cast<int>(row)};
}

WorldPoint OccupancyGrid::cellCentre(CellIndex c) const {
  return {origin_.x + (c.col + 0.5) * cellWidth_, origin_.y + (c.row + 0.5) * cellHeight_};
}

bool OccupancyGrid::sameAs(const OccupancyGrid &o, double tol) const {
  auto near = [tol](double a, double b) { return std::abs(a - b) <= tol; };
  return cols_ == o.cols_ && rows_ == o.rows_ && cells_ == o.cells_ && near(cellWidth_, o.cellWidth_) &&
         near(cellHeight_, o.cellHeight_) && near(origin_.x, o.origin_.x) && near(origin_.y, o.origin_.y) &&
         near(extentWidth_, o.extentWidth_) && near(extentHeight_, o.extentHeight_);
}

}  // namespace cairn::maps
