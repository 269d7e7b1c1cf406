#include "globalmap/grid_fusion.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace cairn::globalmap {

namespace {

Eigen::Vector2d toGlobal(const Eigen::Vector3d &pose, double x, double y) {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  return {pose.x() + c * x - s * y, pose.y() + s * x + c * y};
}

/// The grid's four corners in the global frame.
std::array<Eigen::Vector2d, 4> corners(const PlacedGrid &g) {
  const maps::WorldPoint o = g.grid->origin();
  const double w = g.grid->cols() * g.grid->cellWidth(), h = g.grid->rows() * g.grid->cellHeight();
  return {toGlobal(g.pose, o.x, o.y), toGlobal(g.pose, o.x + w, o.y), toGlobal(g.pose, o.x, o.y + h),
          toGlobal(g.pose, o.x + w, o.y + h)};
}

int rank(maps::CellState s) { return s == maps::CellState::Occupied ? 2 : s == maps::CellState::Free ? 1 : 0; }

}  // namespace

maps::MapResult<maps::OccupancyGrid> fuseGrids(const std::vector<PlacedGrid> &grids, double resolution, std::size_t maxCells) {
  using R = maps::MapResult<maps::OccupancyGrid>;
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    return R::failure("grid fusion: a cell of " + std::to_string(resolution) + " m");
  Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  std::vector<const PlacedGrid *> used;
  for (const PlacedGrid &g : grids) {
    if (!g.grid || g.grid->empty() || !g.pose.allFinite()) continue;
    used.push_back(&g);
    for (const Eigen::Vector2d &p : corners(g)) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  if (used.empty()) return R::failure("grid fusion: no grid to fuse");
  const Eigen::Vector2d origin = (lo / resolution).array().floor() * resolution;
  const double cols = std::ceil((hi.x() - origin.x()) / resolution), rows = std::ceil((hi.y() - origin.y()) / resolution);
  if (!(cols * rows <= double(maxCells)))
    return R::failure("grid fusion: the placed grids span " + std::to_string(cols * resolution) + " × " +
                      std::to_string(rows * resolution) + " m, more than " + std::to_string(maxCells) + " cells");
  maps::OccupancyGrid out(int(std::max(1.0, cols)), int(std::max(1.0, rows)), resolution, resolution, {origin.x(), origin.y()});
  for (const PlacedGrid *g : used) {
    // Each global cell inside the grid's placed box looks up the grid cell under its centre
    // (inverse mapping: a rotated grid leaves no holes).
    Eigen::Vector2d glo(INFINITY, INFINITY), ghi(-INFINITY, -INFINITY);
    for (const Eigen::Vector2d &p : corners(*g)) glo = glo.cwiseMin(p), ghi = ghi.cwiseMax(p);
    const maps::CellIndex c0 = out.cellContaining({glo.x(), glo.y()}), c1 = out.cellContaining({ghi.x(), ghi.y()});
    const double c = std::cos(g->pose.z()), s = std::sin(g->pose.z());
    for (int row = std::max(0, c0.row); row <= std::min(out.rows() - 1, c1.row); ++row)
      for (int col = std::max(0, c0.col); col <= std::min(out.cols() - 1, c1.col); ++col) {
        const maps::WorldPoint p = out.cellCentre({col, row});
        const double dx = p.x - g->pose.x(), dy = p.y - g->pose.y();
        const auto local = g->grid->cellAt({c * dx + s * dy, -s * dx + c * dy});
        if (!local) continue;
        const maps::CellState state = g->grid->at(*local);
        if (rank(state) > rank(out.at(col, row))) out.set(col, row, state);
      }
  }
  return out;
}

}  // namespace cairn::globalmap
