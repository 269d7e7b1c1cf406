#pragma once
// OccupancyGrid: a 2D grid of free / occupied / unknown cells (SPEC §6), row-major from
// the origin. World frame: x right, y up, metres (as ROS map_server); row 0 lies at the
// origin's y and rows grow with y. Cells may be rectangular (MAPINFO GRIDSIZE w,h).
// The extent is the mapped area itself: a partial cell at the right or top edge counts
// as a whole cell, so extent ≤ cols × cell width (MAPINFO MAPSIZE keeps it exactly).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace cairn::maps {

/// Values as in the MAPINFO GRIDDATA: 0 free, 1 occupied, -1 unknown.
enum class CellState : int8_t { Unknown = -1, Free = 0, Occupied = 1 };

struct CellIndex {
  int col = 0;
  int row = 0;
  bool operator==(const CellIndex &) const = default;
};

struct WorldPoint {
  double x = 0.0;  ///< metres
  double y = 0.0;  ///< metres
  bool operator==(const WorldPoint &) const = default;
};

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// Negative sizes count as 0; non-positive cell sizes are a programmer error (asserted).
  OccupancyGrid(int cols, int rows, double cellWidth, double cellHeight, WorldPoint origin = {},
                CellState fill = CellState::Unknown);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  std::size_t cellCount() const { return cells_.size(); }
  bool empty() const { return cells_.empty(); }
  double cellWidth() const { return cellWidth_; }    ///< metres, along x
  double cellHeight() const { return cellHeight_; }  ///< metres, along y
  /// World position of the outer corner of cell (0, 0).
  WorldPoint origin() const { return origin_; }
  void setOrigin(WorldPoint origin) { origin_ = origin; }
  double extentWidth() const { return extentWidth_; }    ///< metres
  double extentHeight() const { return extentHeight_; }  ///< metres
  /// The mapped area; clamped into ((cols−1)·w, cols·w] so the cell count stays right.
  void setExtent(double width, double height);

  bool contains(CellIndex c) const { return c.col >= 0 && c.row >= 0 && c.col < cols_ && c.row < rows_; }
  std::size_t indexOf(CellIndex c) const {
    return static_cast<std::size_t>(c.row) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c.col);
  }
  CellIndex cellOfIndex(std::size_t i) const {
    return {static_cast<int>(i % static_cast<std::size_t>(cols_)), static_cast<int>(i / static_cast<std::size_t>(cols_))};
  }
  /// Precondition: contains(c).
  CellState at(CellIndex c) const { return cells_[indexOf(c)]; }
  CellState at(int col, int row) const { return at(CellIndex{col, row}); }
  void set(CellIndex c, CellState s) { cells_[indexOf(c)] = s; }
  void set(int col, int row, CellState s) { set(CellIndex{col, row}, s); }
  void fill(CellState s);
  std::size_t count(CellState s) const;

  /// The cell containing p (floor), whether or not it lies on the grid.
  CellIndex cellContaining(WorldPoint p) const;
  /// The cell containing p, or nothing when p is off the grid.
  std::optional<CellIndex> cellAt(WorldPoint p) const;
  WorldPoint cellCentre(CellIndex c) const;

  const std::vector<CellState> &cells() const { return cells_; }
  std::vector<CellState> &cells() { return cells_; }

  bool operator==(const OccupancyGrid &) const = default;
  /// Same cells; geometry equal within `toleranceMetres` (files keep centimetres in text).
  bool sameAs(const OccupancyGrid &other, double toleranceMetres = 1e-9) const;

 private:
  int cols_ = 0;
  int rows_ = 0;
  double cellWidth_ = 1.0;
  double cellHeight_ = 1.0;
  WorldPoint origin_;
  double extentWidth_ = 0.0;
  double extentHeight_ = 0.0;
  std::vector<CellState> cells_;
};

}  // namespace cairn::maps
