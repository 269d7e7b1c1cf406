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

/// Why a tour cannot be driven: its first waypoint that cannot, and the reason.
struct TourProblem {
  std::size_t waypoint = 0;  ///< 0-based
  std::string reason;        ///< "waypoint 2 (1.5, -1) m lies outside the map (…)", "… no path …"
};

class WorldPathPlanner {
 public:
  /// Keeps a reference to `grid`: it must outlive the planner.
  WorldPathPlanner(const OccupancyGrid &grid, PlanningGridOptions gridOptions = {});
  const PlanningGrid &planningGrid() const { return planningGrid_; }

  /// Errors name the point in metres and why: off the map, in an occupied or unknown
  /// cell, within the robot's radius of an obstacle, or no path.
  MapResult<WorldPath> plan(WorldPoint start, const std::vector<WorldPoint> &goals, const GridPlannerOptions &options = {});
  /// Why a robot cannot stand at `p` (off the map, occupied, unknown, within its radius of
  /// an obstacle), naming it `name`; nullopt when it can.
  std::optional<std::string> checkPoint(WorldPoint p, const std::string &name) const;
  /// The first waypoint of a tour the robot cannot drive to: each must be a place it can
  /// stand, reachable from the one before, and the straight leg to it clear of obstacles by
  /// the robot's radius — the firmware drives straight legs (the first from `start`, when
  /// the robot's pose is known and is itself a free place; a robot that touched a wall is
  /// still sent on).
  std::optional<TourProblem> checkTour(std::optional<WorldPoint> start, const std::vector<WorldPoint> &tour);
  /// The first point of the straight segment a → b on a blocked cell (or off the map), if
  /// any: what a path is simplified against to become straight legs.
  std::optional<WorldPoint> firstBlockedOnLeg(WorldPoint a, WorldPoint b) const;

 private:

  const OccupancyGrid &grid_;
  PlanningGridOptions gridOptions_;
  PlanningGrid planningGrid_;
  GridPlanner planner_;
};

}  // namespace cairn::maps
