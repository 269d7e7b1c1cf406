#include "maps/world_path_planner.h"

#include "maps/text_numbers.h"

#include <algorithm>
#include <cmath>

namespace cairn::maps {

namespace {
// Built by appending: GCC 12 warns falsely (-Wrestrict) on some chained string operator+.
std::string pointText(WorldPoint p) {
  std::string s("(");
  s.append(text::formatNumber(p.x)).append(", ").append(text::formatNumber(p.y)).append(") m");
  return s;
}
}  // namespace

WorldPathPlanner::WorldPathPlanner(const OccupancyGrid &grid, PlanningGridOptions gridOptions)
    : grid_(grid), gridOptions_(gridOptions), planningGrid_(planningGridFromOccupancy(grid, gridOptions)) {}

std::optional<std::string> WorldPathPlanner::checkPoint(WorldPoint p, const std::string &name) const {
  const auto cell = grid_.cellAt(p);
  if (!cell) {
    const WorldPoint o = grid_.origin();
    return name + " " + pointText(p) + " lies outside the map (x " + text::formatNumber(o.x) + " … " +
           text::formatNumber(o.x + grid_.cols() * grid_.cellWidth()) + ", y " + text::formatNumber(o.y) + " … " +
           text::formatNumber(o.y + grid_.rows() * grid_.cellHeight()) + " m)";
  }
  const CellState s = grid_.at(*cell);
  if (s == CellState::Occupied) return name + " " + pointText(p) + " lies in an occupied cell";
  if (s == CellState::Unknown && !gridOptions_.unknownIsTraversable)
    return name + " " + pointText(p) + " lies in an unknown cell";
  if (planningGrid_.isBlocked({cell->col, cell->row, 0}))
    return name + " " + pointText(p) + " lies within the robot's radius (" + text::formatNumber(gridOptions_.robotRadiusMetres) +
           " m) of an obstacle";
  return std::nullopt;
}

MapResult<WorldPath> WorldPathPlanner::plan(WorldPoint start, const std::vector<WorldPoint> &goals,
                                            const GridPlannerOptions &options) {
  using Result = MapResult<WorldPath>;
  if (grid_.empty()) return Result::failure("planning: the map is empty");
  if (goals.empty()) return Result::failure("planning: no goal given");
  if (auto err = checkPoint(start, "start")) return Result::failure(*err);
  std::vector<GridCell> goalCells;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    std::string name("goal");
    if (goals.size() > 1) name.append(" ").append(std::to_string(i + 1));
    if (auto err = checkPoint(goals[i], name)) return Result::failure(*err);
    const CellIndex c = *grid_.cellAt(goals[i]);
    goalCells.push_back({c.col, c.row, 0});
  }
  const CellIndex s = *grid_.cellAt(start);
  planner_.setOptions(options);
  auto planned = planner_.plan(planningGrid_, {s.col, s.row, 0}, goalCells);
  if (!planned) return Result::failure(planned.error());

  WorldPath path;
  path.plan = std::move(planned).value();
  for (const GridCell &c : path.plan.cells) path.points.push_back(grid_.cellCentre({c.x, c.y}));
  for (std::size_t i = 1; i < path.points.size(); ++i)
    path.lengthMetres += std::hypot(path.points[i].x - path.points[i - 1].x, path.points[i].y - path.points[i - 1].y);
  return path;
}

std::optional<TourProblem> WorldPathPlanner::checkTour(std::optional<WorldPoint> start, const std::vector<WorldPoint> &tour) {
  if (grid_.empty()) return std::nullopt;  // nothing known to check against
  if (start && checkPoint(*start, "start")) start.reset();
  for (std::size_t i = 0; i < tour.size(); ++i) {
    const std::string name = "waypoint " + std::to_string(i + 1);
    if (auto err = checkPoint(tour[i], name)) return TourProblem{i, *err};
    const std::optional<WorldPoint> from = i > 0 ? std::optional<WorldPoint>(tour[i - 1]) : start;
    if (!from) continue;
    const std::string fromName = i > 0 ? "waypoint " + std::to_string(i) : std::string("the robot");
    if (auto path = plan(*from, {tour[i]}); !path)
      return TourProblem{i, name + " " + pointText(tour[i]) + " cannot be reached from " + fromName + ": " + path.error()};
    // The firmware turns to each waypoint and drives at it (SPEC §9): a leg the planner
    // can route around a wall is still a leg into the wall.
    if (auto blocked = firstBlockedOnLeg(*from, tour[i]))
      return TourProblem{i, "the straight leg from " + fromName + " to " + name + " " + pointText(tour[i]) +
                                " runs into an obstacle near " + pointText(*blocked) +
                                " (the robot drives straight between waypoints: add one in the doorway)"};
  }
  return std::nullopt;
}

std::optional<WorldPoint> WorldPathPlanner::firstBlockedOnLeg(WorldPoint a, WorldPoint b) const {
  // Samples at half a cell: a blocked cell cannot fall between two of them.
  const double step = 0.5 * std::min(grid_.cellWidth(), grid_.cellHeight());
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int samples = static_cast<int>(std::ceil(length / step));
  for (int k = 0; k <= samples; ++k) {
    const double t = samples > 0 ? double(k) / samples : 0.0;
    const WorldPoint p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    const auto cell = grid_.cellAt(p);
    if (!cell || planningGrid_.isBlocked({cell->col, cell->row, 0})) return p;
  }
  return std::nullopt;
}

}  // namespace cairn::maps
