#pragma once
// PlanningGrid: what the planner searches — blocked or free cells on a 2D or 3D grid
// (x fastest, then y, then z). Built from an OccupancyGrid with the robot's radius
// inflated into the obstacles, so the planner can treat the robot as a point.

#include "maps/map_result.h"
#include "maps/occupancy_grid.h"

#include <cstdint>
#include <vector>

namespace cairn::maps {

struct GridCell {
  int x = 0;
  int y = 0;
  int z = 0;
  bool operator==(const GridCell &) const = default;
};

class PlanningGrid {
 public:
  PlanningGrid() = default;
  /// All cells free; sizeZ 1 is a 2D grid (8 neighbours), more is 3D (26 neighbours).
  PlanningGrid(int sizeX, int sizeY, int sizeZ = 1);

  int sizeX() const { return sizeX_; }
  int sizeY() const { return sizeY_; }
  int sizeZ() const { return sizeZ_; }
  bool is3D() const { return sizeZ_ > 1; }
  std::size_t cellCount() const { return blocked_.size(); }
  bool empty() const { return blocked_.empty(); }

  bool contains(GridCell c) const { return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < sizeX_ && c.y < sizeY_ && c.z < sizeZ_; }
  std::size_t indexOf(GridCell c) const {
    return (static_cast<std::size_t>(c.z) * static_cast<std::size_t>(sizeY_) + static_cast<std::size_t>(c.y)) *
               static_cast<std::size_t>(sizeX_) +
           static_cast<std::size_t>(c.x);
  }
  GridCell cellOfIndex(std::size_t i) const;
  /// Precondition: contains(c).
  bool isBlocked(GridCell c) const { return blocked_[indexOf(c)] != 0; }
  void setBlocked(GridCell c, bool blocked) { blocked_[indexOf(c)] = blocked ? 1 : 0; }
  const std::vector<uint8_t> &blockedMask() const { return blocked_; }  ///< 1 blocked, 0 free
  std::vector<uint8_t> &blockedMask() { return blocked_; }

 private:
  int sizeX_ = 0, sizeY_ = 0, sizeZ_ = 0;
  std::vector<uint8_t> blocked_;
};

struct PlanningGridOptions {
  double robotRadiusMetres = 0.0;     ///< cells whose centre is closer than this to a blocked cell are blocked
  bool unknownIsTraversable = false;  ///< unknown cells are obstacles unless told otherwise
};

/// Grid column/row become x/y. Cells closer to a blocked cell's nearest edge than the
/// radius are blocked, so a disc robot at any free cell centre touches no obstacle.
PlanningGrid planningGridFromOccupancy(const OccupancyGrid &grid, const PlanningGridOptions &options = {});

}  // namespace cairn::maps
