#include "maps/grid_edit.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace cairn::maps {

namespace {
void stamp(const OccupancyGrid &grid, CellIndex c, int radius, std::vector<CellIndex> &out) {
  const int r2 = radius * radius;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      if (dx * dx + dy * dy > r2) continue;
      const CellIndex n{c.col + dx, c.row + dy};
      if (grid.contains(n)) out.push_back(n);
    }
}

void bresenham(const OccupancyGrid &grid, CellIndex a, CellIndex b, int radius, std::vector<CellIndex> &out) {
  int x = a.col, y = a.row;
  const int dx = std::abs(b.col - a.col), sx = a.col < b.col ? 1 : -1;
  const int dy = -std::abs(b.row - a.row), sy = a.row < b.row ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    stamp(grid, {x, y}, radius, out);
    if (x == b.col && y == b.row) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y += sy;
    }
  }
}
}  // namespace

std::vector<CellIndex> brushCells(const OccupancyGrid &grid, CellIndex centre, int radius) {
  std::vector<CellIndex> out;
  stamp(grid, centre, std::max(0, radius), out);
  return out;
}

std::vector<CellIndex> lineCells(const OccupancyGrid &grid, CellIndex a, CellIndex b, int radius) {
  std::vector<CellIndex> out;
  bresenham(grid, a, b, std::max(0, radius), out);
  return out;
}

std::vector<CellIndex> rectangleCells(const OccupancyGrid &grid, CellIndex a, CellIndex b, bool filled, int radius) {
  std::vector<CellIndex> out;
  const int c0 = std::min(a.col, b.col), c1 = std::max(a.col, b.col);
  const int r0 = std::min(a.row, b.row), r1 = std::max(a.row, b.row);
  if (filled) {
    for (int r = std::max(0, r0); r <= std::min(r1, grid.rows() - 1); ++r)
      for (int c = std::max(0, c0); c <= std::min(c1, grid.cols() - 1); ++c) out.push_back({c, r});
    return out;
  }
  radius = std::max(0, radius);
  bresenham(grid, {c0, r0}, {c1, r0}, radius, out);
  bresenham(grid, {c1, r0}, {c1, r1}, radius, out);
  bresenham(grid, {c1, r1}, {c0, r1}, radius, out);
  bresenham(grid, {c0, r1}, {c0, r0}, radius, out);
  return out;
}

std::vector<CellIndex> floodFillCells(const OccupancyGrid &grid, CellIndex seed) {
  std::vector<CellIndex> out;
  if (!grid.contains(seed)) return out;
  const CellState target = grid.at(seed);
  std::vector<uint8_t> seen(grid.cellCount(), 0);
  // Scanline fill: a stack of seeds, each run filled left and right at once, so a
  // million-cell room needs a stack of its row count rather than of its cell count.
  std::vector<CellIndex> stack{seed};
  while (!stack.empty()) {
    const CellIndex s = stack.back();
    stack.pop_back();
    if (seen[grid.indexOf(s)] || grid.at(s) != target) continue;
    int left = s.col, right = s.col;
    while (left > 0 && !seen[grid.indexOf({left - 1, s.row})] && grid.at(left - 1, s.row) == target) --left;
    while (right + 1 < grid.cols() && !seen[grid.indexOf({right + 1, s.row})] && grid.at(right + 1, s.row) == target) ++right;
    for (int c = left; c <= right; ++c) {
      seen[grid.indexOf({c, s.row})] = 1;
      out.push_back({c, s.row});
    }
    for (int row : {s.row - 1, s.row + 1}) {
      if (row < 0 || row >= grid.rows()) continue;
      bool inRun = false;
      for (int c = left; c <= right; ++c) {
        const bool match = !seen[grid.indexOf({c, row})] && grid.at(c, row) == target;
        if (match && !inRun) stack.push_back({c, row});
        inRun = match;
      }
    }
  }
  return out;
}

GridEdit paintCells(OccupancyGrid &grid, const std::vector<CellIndex> &cells, CellState state) {
  GridEdit edit;
  for (const CellIndex &c : cells) {
    if (!grid.contains(c)) continue;
    const CellState before = grid.at(c);
    if (before == state) continue;  // also skips a duplicate already painted
    grid.set(c, state);
    edit.push_back({static_cast<uint32_t>(grid.indexOf(c)), before, state});
  }
  return edit;
}

void applyEdit(OccupancyGrid &grid, const GridEdit &edit) {
  for (const CellChange &c : edit)
    if (c.index < grid.cellCount()) grid.cells()[c.index] = c.after;
}

void revertEdit(OccupancyGrid &grid, const GridEdit &edit) {
  for (auto it = edit.rbegin(); it != edit.rend(); ++it)
    if (it->index < grid.cellCount()) grid.cells()[it->index] = it->before;
}

MapResult<double> cmPerPixelFromTwoPoints(PlanPixel a, PlanPixel b, double metres) {
  const double pixels = std::hypot(b.u - a.u, b.v - a.v);
  if (!(pixels > 0.5)) return MapResult<double>::failure("scale: the two points are the same pixel; click two points apart");
  if (!(metres > 0) || !std::isfinite(metres))
    return MapResult<double>::failure("scale: the distance between the points must be a positive number of metres");
  return metres * 100.0 / pixels;
}

std::vector<WorldPoint> pathCorners(const std::vector<WorldPoint> &path) {
  if (path.size() <= 2) return path;
  std::vector<WorldPoint> out{path.front()};
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const double ax = path[i].x - path[i - 1].x, ay = path[i].y - path[i - 1].y;
    const double bx = path[i + 1].x - path[i].x, by = path[i + 1].y - path[i].y;
    const double cross = ax * by - ay * bx;
    const double scale = std::hypot(ax, ay) * std::hypot(bx, by);
    if (std::abs(cross) > 1e-9 * std::max(scale, 1e-12) || ax * bx + ay * by < 0) out.push_back(path[i]);
  }
  out.push_back(path.back());
  return out;
}

}  // namespace cairn::maps
