#pragma once
// Paths in metres on an OccupancyGrid: inflates the robot's radius into the grid, maps
// start and goals to cells, runs GridPlanner and hands back the cell centres. This is
// what the console's path tool and `cairn plan-path` call. Not thread-safe (one per thread).

#include "maps/grid_planner.h"
#include "maps/occupancy_grid.h"
#include "maps/planning_grid.h"

namespace cairn::maps {

struct WorldPath {
  std::vector<WorldPoint> points;  ///< cell centres, start … goal
  double lengthMetres = 0.0;       ///< along the cell centres
  GridPlan plan;                   ///< cells, cost in cells, expansions, time, cost field
};

class WorldPathPlanner {
 public:
  /// Keeps a reference to `grid`: it must outlive the planner.
  WorldPathPlanner(const OccupancyGrid &grid, PlanningGridOptions gridOptions = {});
  const PlanningGrid &planningGrid() const { return planningGrid_; }

  /// Errors name the point in metres and why: off the map, in an occupied or unknown
  /// cell, within the robot's radius of an obstacle, or no path.
  MapResult<WorldPath> plan(WorldPoint start, const std::vector<WorldPoint> &goals, const GridPlannerOptions &options = {});

 private:
  std::optional<std::string> checkPoint(WorldPoint p, const std::string &name) const;

  const OccupancyGrid &grid_;
  PlanningGridOptions gridOptions_;
  PlanningGrid planningGrid_;
  GridPlanner planner_;
};

}  // namespace cairn::maps
