#include "globalmap/frontier_explorer.h"

#include "maps/online_grid.h"
#include "maps/planning_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <set>

namespace cairn::globalmap {

using maps::CellIndex;
using maps::CellState;
using maps::OccupancyGrid;
using maps::WorldPoint;

const char *assignmentName(AssignmentMethod method) {
  switch (method) {
    case AssignmentMethod::NearestFrontier: return "nearest-frontier";
    case AssignmentMethod::Market: return "market";
  }
  return "?";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double distance(WorldPoint a, WorldPoint b) { return std::hypot(a.x - b.x, a.y - b.y); }

std::string pointText(WorldPoint p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f) m", p.x, p.y);
  return buf;
}

/// Unknown 4-connected holes of at most maxCells that do not touch the grid's border become
/// free (see the header: gaps between beams).
void fillSmallHoles(OccupancyGrid &grid, std::size_t maxCells) {
  std::vector<uint8_t> visited(grid.cellCount(), 0);
  std::vector<CellIndex> stack, component;
  for (std::size_t i = 0; i < grid.cellCount(); ++i) {
    if (visited[i] || grid.cells()[i] != CellState::Unknown) continue;
    component.clear();
    bool border = false;
    visited[i] = 1;
    stack.push_back(grid.cellOfIndex(i));
    while (!stack.empty()) {
      const CellIndex c = stack.back();
      stack.pop_back();
      if (component.size() <= maxCells) component.push_back(c);
      for (const CellIndex n : {CellIndex{c.col - 1, c.row}, CellIndex{c.col + 1, c.row}, CellIndex{c.col, c.row - 1},
                                CellIndex{c.col, c.row + 1}}) {
        if (!grid.contains(n)) {
          border = true;
          continue;
        }
        const std::size_t k = grid.indexOf(n);
        if (visited[k] || grid.cells()[k] != CellState::Unknown) continue;
        visited[k] = 1;
        stack.push_back(n);
      }
    }
    if (!border && component.size() <= maxCells)
      for (const CellIndex c : component) grid.set(c, CellState::Free);
  }
}

bool insideArea(WorldPoint p, const AreaBox &a) { return p.x >= a.min.x && p.x <= a.max.x && p.y >= a.min.y && p.y <= a.max.y; }

/// Offsets (in cells) of the disc of `radius` metres around a cell centre.
std::vector<CellIndex> discOffsets(const OccupancyGrid &grid, double radius) {
  std::vector<CellIndex> out;
  const int hx = static_cast<int>(std::ceil(radius / grid.cellWidth())), hy = static_cast<int>(std::ceil(radius / grid.cellHeight()));
  for (int j = -hy; j <= hy; ++j)
    for (int i = -hx; i <= hx; ++i)
      if (std::hypot(i * grid.cellWidth(), j * grid.cellHeight()) <= radius) out.push_back({i, j});
  return out;
}

/// No occupied cell on the straight line a → b (samples at half a cell): a target must see
/// its frontier, not stand behind the wall the frontier lies against.
bool inSight(const OccupancyGrid &grid, WorldPoint a, WorldPoint b) {
  const double step = 0.5 * std::min(grid.cellWidth(), grid.cellHeight());
  const int samples = static_cast<int>(std::ceil(distance(a, b) / step));
  for (int k = 1; k < samples; ++k) {
    const double t = double(k) / samples;
    const auto c = grid.cellAt({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    if (!c || grid.at(*c) == CellState::Occupied) return false;
  }
  return true;
}

bool freeForPlanner(const maps::PlanningGrid &pg, CellIndex c) {
  return c.col >= 0 && c.row >= 0 && c.col < pg.sizeX() && c.row < pg.sizeY() && !pg.isBlocked({c.col, c.row, 0});
}

/// The free planning cell nearest `from` within the disc, or nothing.
std::optional<CellIndex> nearestFreeCell(const maps::PlanningGrid &pg, const OccupancyGrid &grid, CellIndex from,
                                         const std::vector<CellIndex> &disc) {
  std::optional<CellIndex> best;
  double bestD = kInf;
  for (const CellIndex o : disc) {
    const CellIndex c{from.col + o.col, from.row + o.row};
    if (!freeForPlanner(pg, c)) continue;
    const double d = std::hypot(o.col * grid.cellWidth(), o.row * grid.cellHeight());
    if (d < bestD) {
      bestD = d;
      best = c;
    }
  }
  return best;
}

struct RobotCosts {
  std::optional<WorldPoint> start;               ///< where its paths begin; none: stands nowhere free
  std::string startProblem;
  std::vector<double> cost;                      ///< per frontier; +inf: unreachable
  std::vector<std::vector<WorldPoint>> path;     ///< per frontier
  std::optional<std::size_t> keptFrontier;       ///< its live goal's frontier
  double keptCost = kInf;
  std::vector<WorldPoint> keptPath;
  std::string goalNote;                          ///< what became of its previous goal
};

}  // namespace

std::vector<WorldPoint> straightLegs(const std::vector<WorldPoint> &path, const maps::WorldPathPlanner &planner) {
  std::vector<WorldPoint> legs;
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    // Adjacent path cells always see each other (the planner cuts no corner); extend the
    // leg while the straight line stays clear.
    std::size_t j = i + 1;
    while (j + 1 < path.size() && !planner.firstBlockedOnLeg(path[i], path[j + 1])) ++j;
    legs.push_back(path[j]);
    i = j;
  }
  return legs;
}

FrontierExplorer::FrontierExplorer(ExplorerOptions options) : options_(options) {}

maps::MapResult<ExplorationPlan> FrontierExplorer::plan(const OccupancyGrid &input, const AreaBox &area,
                                                        const std::vector<ExplorerRobot> &robots) {
  using Result = maps::MapResult<ExplorationPlan>;
  const ExplorerOptions &o = options_;
  if (input.empty()) return Result::failure("explore: the grid is empty");
  if (robots.empty()) return Result::failure("explore: no robot given");
  if (!(o.robotRadius > 0.0) || !(o.goalReachedDistance >= 0.0) || !(o.switchMargin >= 0.0) || !(o.gainRadius >= 0.0) ||
      !(o.informationWeight >= 0.0))
    return Result::failure("explore: the robot radius must be positive and the other distances and weights not negative");
  if (!(area.min.x < area.max.x && area.min.y < area.max.y))
    return Result::failure("explore: the area " + pointText(area.min) + " … " + pointText(area.max) + " is empty");
  const WorldPoint gmin = input.origin();
  const WorldPoint gmax{gmin.x + input.cols() * input.cellWidth(), gmin.y + input.rows() * input.cellHeight()};
  if (area.max.x <= gmin.x || area.min.x >= gmax.x || area.max.y <= gmin.y || area.min.y >= gmax.y)
    return Result::failure("explore: the area " + pointText(area.min) + " … " + pointText(area.max) + " lies off the grid (" +
                           pointText(gmin) + " … " + pointText(gmax) + ")");
  {
    std::set<int> ids;
    for (const ExplorerRobot &r : robots) {
      if (!ids.insert(r.id).second) return Result::failure("explore: robot " + std::to_string(r.id) + " is given twice");
      if (!input.cellAt(r.position))
        return Result::failure("explore: robot " + std::to_string(r.id) + " at " + pointText(r.position) + " lies off the grid (" +
                               pointText(gmin) + " … " + pointText(gmax) + ")");
    }
  }

  const double cellMin = std::min(input.cellWidth(), input.cellHeight());
  OccupancyGrid grid = input;
  fillSmallHoles(grid, static_cast<std::size_t>(std::numbers::pi * o.robotRadius * o.robotRadius /
                                                (input.cellWidth() * input.cellHeight())));
  maps::WorldPathPlanner planner(grid, {o.robotRadius, false});
  const maps::PlanningGrid &pg = planner.planningGrid();

  // Frontiers inside the area only: the cells outside it count as walls for this.
  OccupancyGrid inArea = grid;
  for (std::size_t i = 0; i < inArea.cellCount(); ++i)
    if (!insideArea(inArea.cellCentre(inArea.cellOfIndex(i)), area)) inArea.cells()[i] = CellState::Occupied;
  const std::size_t minCells = static_cast<std::size_t>(std::ceil(2.0 * o.robotRadius / cellMin - 1e-9));
  ExplorationPlan out;
  const std::vector<CellIndex> reach = discOffsets(grid, o.robotRadius + 2.0 * std::hypot(grid.cellWidth(), grid.cellHeight()));
  const std::vector<CellIndex> gainDisc = discOffsets(grid, o.gainRadius);
  std::vector<uint32_t> candidate(grid.cellCount(), 0);
  uint32_t stamp = 0;
  for (maps::FrontierRegion &region : maps::findFrontiers(inArea, 1)) {
    if (region.size() < minCells) {
      ++out.narrowFrontiers;
      continue;
    }
    Frontier f;
    f.centre = region.centre;
    // Target: the clear cell near the cluster that lies nearest its middle cell.
    ++stamp;
    const WorldPoint middle = grid.cellCentre(region.nearestCell);
    double best = kInf;
    for (const CellIndex c : region.cells)
      for (const CellIndex d : reach) {
        const CellIndex n{c.col + d.col, c.row + d.row};
        if (!freeForPlanner(pg, n)) continue;
        uint32_t &mark = candidate[grid.indexOf(n)];
        if (mark == stamp || !inSight(grid, grid.cellCentre(c), grid.cellCentre(n))) continue;
        mark = stamp;
        const double dist = distance(grid.cellCentre(n), middle);
        if (dist < best) {
          best = dist;
          f.target = grid.cellCentre(n);
        }
      }
    if (f.target) {
      const CellIndex t = *grid.cellAt(*f.target);
      std::size_t unknown = 0;
      for (const CellIndex d : gainDisc) {
        const CellIndex n{t.col + d.col, t.row + d.row};
        if (inArea.contains(n) && inArea.at(n) == CellState::Unknown) ++unknown;
      }
      f.gain = static_cast<double>(unknown) * grid.cellWidth() * grid.cellHeight();
    }
    f.cells = std::move(region.cells);
    out.frontiers.push_back(std::move(f));
  }
  const std::size_t nf = out.frontiers.size();

  // Path costs per robot: repeated multi-goal searches, nearest target first.
  std::vector<RobotCosts> costs(robots.size());
  const std::vector<CellIndex> snap = discOffsets(grid, o.robotRadius + 2.0 * cellMin);
  bool anyStart = false;
  for (std::size_t ri = 0; ri < robots.size(); ++ri) {
    const ExplorerRobot &r = robots[ri];
    RobotCosts &rc = costs[ri];
    rc.cost.assign(nf, kInf);
    rc.path.resize(nf);
    // A robot near a wall stands on a cell the inflation blocked: start from the nearest clear cell.
    if (const auto problem = planner.checkPoint(r.position, "robot " + std::to_string(r.id))) {
      if (const auto c = nearestFreeCell(pg, grid, *grid.cellAt(r.position), snap)) rc.start = grid.cellCentre(*c);
      else {
        char within[48];
        std::snprintf(within, sizeof within, ", with no free cell within %.2f m", o.robotRadius + 2.0 * cellMin);
        rc.startProblem = *problem + within;
      }
    } else {
      rc.start = r.position;
    }
    if (!rc.start) continue;
    anyStart = true;
    std::vector<WorldPoint> goals;
    std::vector<std::size_t> goalFrontier;
    for (std::size_t fi = 0; fi < nf; ++fi)
      if (out.frontiers[fi].target) {
        goals.push_back(*out.frontiers[fi].target);
        goalFrontier.push_back(fi);
      }
    std::size_t priced = 0;
    while (!goals.empty() && priced < robots.size() + o.extraCandidates) {
      ++priced;
      auto path = planner.plan(*rc.start, goals, o.planner);
      if (!path) break;  // the remaining targets are unreachable from this robot
      const std::size_t g = path->plan.goalIndex;
      const std::size_t fi = goalFrontier[g];
      rc.cost[fi] = path->lengthMetres;
      rc.path[fi] = std::move(path->points);
      out.frontiers[fi].reachable = true;
      goals.erase(goals.begin() + static_cast<std::ptrdiff_t>(g));
      goalFrontier.erase(goalFrontier.begin() + static_cast<std::ptrdiff_t>(g));
    }
    // The previous goal: kept while not reached, still at a frontier and reachable.
    if (r.goal) {
      if (distance(r.position, *r.goal) <= o.goalReachedDistance) {
        rc.goalNote = "reached its goal " + pointText(*r.goal);
      } else {
        const double near = o.robotRadius + 3.0 * std::hypot(grid.cellWidth(), grid.cellHeight());
        double bestD = kInf;
        for (std::size_t fi = 0; fi < nf; ++fi)
          for (const CellIndex c : out.frontiers[fi].cells)
            if (const double d = distance(grid.cellCentre(c), *r.goal); d < bestD && d <= near) {
              bestD = d;
              rc.keptFrontier = fi;
            }
        if (!rc.keptFrontier) {
          rc.goalNote = "its goal " + pointText(*r.goal) + " is no longer at a frontier";
        } else if (auto path = planner.plan(*rc.start, {*r.goal}, o.planner); !path) {
          rc.goalNote = "its goal " + pointText(*r.goal) + " became unreachable: " + path.error();
          rc.keptFrontier.reset();
        } else {
          out.frontiers[*rc.keptFrontier].reachable = true;
          rc.keptCost = path->lengthMetres;
          rc.keptPath = std::move(path->points);
        }
      }
    }
  }

  // Sequential auction: the lowest bid over all free robots and unsold frontiers wins.
  std::vector<double> utility(nf, 1.0);
  std::vector<bool> sold(nf, false);
  std::vector<std::optional<std::size_t>> won(robots.size());
  auto bid = [&](std::size_t ri, std::size_t fi) {
    const RobotCosts &rc = costs[ri];
    const bool keep = rc.keptFrontier == fi;
    const double c = keep ? rc.keptCost : rc.cost[fi];
    if (!std::isfinite(c)) return kInf;
    double b = c - (keep ? o.switchMargin : 0.0);
    if (o.method == AssignmentMethod::Market) b -= o.informationWeight * out.frontiers[fi].gain * utility[fi];
    return b;
  };
  auto sell = [&](std::size_t ri, std::size_t fi) {
    won[ri] = fi;
    sold[fi] = true;
    if (o.method != AssignmentMethod::Market) return;
    for (std::size_t k = 0; k < nf; ++k)
      if (out.frontiers[k].target && o.gainRadius > 0.0)
        utility[k] *= std::min(1.0, distance(*out.frontiers[k].target, *out.frontiers[fi].target) / (2.0 * o.gainRadius));
  };
  for (bool shared : {false, true}) {
    // First one frontier per robot; once they are all sold, the robots left share them.
    while (true) {
      double best = kInf;
      std::size_t bestR = 0, bestF = 0;
      for (std::size_t ri = 0; ri < robots.size(); ++ri) {
        if (won[ri]) continue;
        for (std::size_t fi = 0; fi < nf; ++fi) {
          if (sold[fi] && !shared) continue;
          if (const double b = bid(ri, fi); b < best) {
            best = b;
            bestR = ri;
            bestF = fi;
          }
        }
      }
      if (!std::isfinite(best)) break;
      sell(bestR, bestF);
    }
  }

  for (std::size_t ri = 0; ri < robots.size(); ++ri) {
    const ExplorerRobot &r = robots[ri];
    RobotCosts &rc = costs[ri];
    RobotAssignment a;
    a.robot = r.id;
    if (!rc.start) {
      a.reason = rc.startProblem;
    } else if (!won[ri]) {
      a.reason = "no reachable frontier";
    } else {
      const std::size_t fi = *won[ri];
      a.frontier = fi;
      a.kept = rc.keptFrontier == fi;
      a.lookAt = out.frontiers[fi].centre;
      std::vector<WorldPoint> path = a.kept ? std::move(rc.keptPath) : std::move(rc.path[fi]);
      a.goal = a.kept ? *r.goal : *out.frontiers[fi].target;
      a.pathMetres = a.kept ? rc.keptCost : rc.cost[fi];
      // The legs start at the robot itself when it stands clear, else at the cell it was moved to.
      const bool fromRobot = !planner.checkPoint(r.position, "robot");
      if (fromRobot && !path.empty()) path.front() = r.position;
      a.tour = straightLegs(path, planner);
      if (!fromRobot && !path.empty()) a.tour.insert(a.tour.begin(), path.front());
      if (a.tour.empty()) a.tour.push_back(*a.goal);  // it stands on the target already
      if (auto problem = planner.checkTour(fromRobot ? std::optional<WorldPoint>(r.position) : std::nullopt, a.tour)) {
        a.reason = "its tour cannot be driven: " + problem->reason;
        a.goal.reset();
        a.tour.clear();
        a.frontier.reset();
        a.lookAt.reset();
      } else {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s frontier %zu (%zu cells, %.1f m² unknown) at %.1f m of path", a.kept ? "keeps" : "to",
                      fi, out.frontiers[fi].cells.size(), out.frontiers[fi].gain, a.pathMetres);
        a.reason = buf;
      }
    }
    if (!rc.goalNote.empty()) a.reason = rc.goalNote + "; " + a.reason;
    out.robots.push_back(std::move(a));
  }

  const std::size_t reachable = static_cast<std::size_t>(
      std::count_if(out.frontiers.begin(), out.frontiers.end(), [](const Frontier &f) { return f.reachable; }));
  if (anyStart && reachable == 0) {
    out.done = true;
    const std::string narrow =
        out.narrowFrontiers ? " (" + std::to_string(out.narrowFrontiers) + " narrower than the robot ignored)" : std::string();
    if (nf == 0) {
      out.doneReason = "no frontier left in the area" + narrow;
    } else {
      const std::size_t noTarget = static_cast<std::size_t>(
          std::count_if(out.frontiers.begin(), out.frontiers.end(), [](const Frontier &f) { return !f.target; }));
      out.doneReason = std::to_string(nf) + " frontier(s) left in the area, none reachable by any robot (" +
                       std::to_string(noTarget) + " with no clear cell beside them, the rest behind obstacles)" + narrow;
    }
  }
  return out;
}

}  // namespace cairn::globalmap
