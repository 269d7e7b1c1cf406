#include "maps/world_path_planner.h"

#include "maps/text_numbers.h"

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

}  // namespace cairn::maps
