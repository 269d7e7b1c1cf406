#pragma once
// Multi-robot frontier exploration on an occupancy grid (issue 17, "explore area"): the
// control center hands in the fused grid, the area to explore and its robots; it gets back
// a goal and a tour of straight legs per robot, or "done" with the reason.
//
// One plan():
//  1. Gaps between laser beams: unknown holes enclosed by known cells and smaller than the
//     robot's footprint are taken as free (planning and frontiers), so far-off speckles
//     neither block paths (inflated, a 1-cell hole blocks a robot-wide disc) nor become
//     frontiers. A hole that small cannot hide a place to go.
//  2. Frontiers: free cells inside the area with an unknown 4-neighbour, 8-connected
//     (maps::findFrontiers); a cluster narrower than the robot (fewer cells than its
//     diameter) cannot be driven through and is dropped. Each cluster's target is the free
//     cell with clearance (not within the robot's radius of an occupied or unknown cell)
//     nearest the cluster's middle cell, within reach of the cluster and in straight sight
//     of it (not behind the wall a frontier lies against).
//  3. Path costs: maps::WorldPathPlanner (jump point search, obstacles inflated by the
//     robot's radius), one multi-goal search per robot and target reached — the nearest
//     target pops first, is removed, the search runs again — so a robot's costs to all
//     targets it needs take one search each, and one final failing search proves the rest
//     unreachable. A robot needs its costs to its nearest (robots + extraCandidates)
//     frontiers only: with one frontier per robot the others can take at most robots − 1
//     of them, and the market's gain (at most informationWeight · π · gainRadius²) lets a
//     frontier a little farther win, which the extra ones cover. Farther frontiers are
//     left unpriced for that robot (the searches are most of plan()'s time).
//  4. Assignment, greedily by lowest bid over all (robot, frontier) pairs, one frontier per
//     robot while frontiers last (robots beyond that share the best remaining):
//     NearestFrontier bids the path length; Market (Burgard et al. 2005's coordinated
//     exploration as a sequential auction) bids path length − informationWeight · gain,
//     the gain (unknown area within gainRadius of the target) of a frontier d from a goal
//     already sold keeps d / (2 · gainRadius) of itself (up to all): the two discs overlap
//     less as d grows and not at all from 2 · gainRadius on. So robots spread out instead
//     of following one another.
//  5. Hysteresis: a robot's current goal, while it is still at a frontier, reachable and
//     not reached, bids switchMargin metres lower. Frontiers move as the map grows; without
//     the margin two nearly equal frontiers swap at every re-plan and the robot dithers
//     between them.
//  6. Tours: the path simplified to straight legs that stay clear of obstacles by the
//     robot's radius (the firmware drives straight legs), each leg as long as the straight
//     sight along the path goes, checked by WorldPathPlanner::checkTour on the grid of 1.
// Plain C++20; not thread-safe (one explorer per thread).

#include "maps/grid_planner.h"
#include "maps/map_result.h"
#include "maps/occupancy_grid.h"
#include "maps/world_path_planner.h"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace cairn::globalmap {

enum class AssignmentMethod { NearestFrontier, Market };
const char *assignmentName(AssignmentMethod method);

struct ExplorerOptions {
  AssignmentMethod method = AssignmentMethod::Market;
  double robotRadius = 0.2;  ///< metres: inflated into obstacles; the frontier width needed is twice it
  /// Within this of its goal a robot has reached it (metres): it then needs a new one.
  double goalReachedDistance = 0.5;
  /// Hysteresis (metres of path): a robot keeps its goal unless another bids at least this
  /// much lower. About the distance driven between two re-plans, so a frontier that merely
  /// moved does not win the robot over.
  double switchMargin = 2.0;
  /// Market: the gain is the unknown area (m²) within gainRadius of a target; a square
  /// metre of it is worth informationWeight metres of path. gainRadius ~ what the robot
  /// sees of it on arrival (a room's depth, not the laser's full range).
  double gainRadius = 2.0;
  double informationWeight = 0.5;
  /// Frontiers priced per robot beyond the number of robots (see 3. above).
  std::size_t extraCandidates = 3;
  maps::GridPlannerOptions planner;  ///< jump point search, as the console's planner
};

/// The area to explore, world frame, metres; min < max on both axes.
struct AreaBox {
  maps::WorldPoint min;
  maps::WorldPoint max;
};

struct ExplorerRobot {
  int id = 0;
  maps::WorldPoint position;               ///< metres, the grid's frame
  std::optional<maps::WorldPoint> goal;    ///< the goal it was given last, if still driving to it
};

struct Frontier {
  std::vector<maps::CellIndex> cells;  ///< inside the area
  maps::WorldPoint centre;             ///< mean of the cells' centres
  std::optional<maps::WorldPoint> target;  ///< free cell with clearance next to it; none when there is none
  double gain = 0.0;                   ///< unknown area near the target, m²
  bool reachable = false;              ///< a robot that priced it has a path to the target
};

struct RobotAssignment {
  int robot = 0;
  std::optional<maps::WorldPoint> goal;   ///< none: nothing to do (see reason)
  std::vector<maps::WorldPoint> tour;     ///< straight legs from the robot's position, ending at goal
  std::optional<std::size_t> frontier;    ///< index into ExplorationPlan::frontiers
  /// The frontier's middle: a robot with a forward-looking sensor turns to it on arrival.
  std::optional<maps::WorldPoint> lookAt;
  double pathMetres = 0.0;                ///< along the planned path
  bool kept = false;                      ///< the robot's previous goal was kept
  std::string reason;                     ///< why this goal (or none)
};

struct ExplorationPlan {
  std::vector<Frontier> frontiers;        ///< wide enough ones, inside the area
  std::vector<RobotAssignment> robots;    ///< in the order given
  std::size_t narrowFrontiers = 0;        ///< clusters dropped as narrower than the robot
  bool done = false;                      ///< no reachable frontier is left in the area
  std::string doneReason;
};

class FrontierExplorer {
 public:
  explicit FrontierExplorer(ExplorerOptions options = {});
  const ExplorerOptions &options() const { return options_; }
  void setOptions(const ExplorerOptions &options) { options_ = options; }

  /// Errors: empty grid, no robot, an area that is empty or off the grid, a robot off the
  /// grid or given twice, a bad option. A robot that stands in no free cell gets no goal
  /// (its reason says so); the others are still planned.
  maps::MapResult<ExplorationPlan> plan(const maps::OccupancyGrid &grid, const AreaBox &area,
                                        const std::vector<ExplorerRobot> &robots);

 private:
  ExplorerOptions options_;
};

/// The planned path (cell centres) as straight legs clear of the planner's blocked cells:
/// each leg ends at the last point of the path before straight sight is lost. The
/// first point (the start) is left out; the last is kept.
std::vector<maps::WorldPoint> straightLegs(const std::vector<maps::WorldPoint> &path,
                                           const maps::WorldPathPlanner &planner);

}  // namespace cairn::globalmap
