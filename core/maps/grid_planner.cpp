#include "grid_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace cairn::maps {

namespace {

constexpr uint8_t kClosed = 1;
constexpr uint8_t kGoal = 2;
constexpr uint8_t kBlocked = 4;
constexpr uint32_t kNoParent = std::numeric_limits<uint32_t>::max();

struct Move {
  int dx, dy, dz;
  std::ptrdiff_t offset;  // index step
  double cost;
  std::vector<std::ptrdiff_t> corners;  // index offsets that must be free (no corner cutting)
};

std::vector<Move> movesFor(const PlanningGrid &grid) {
  const std::ptrdiff_t sx = grid.sizeX(), sxy = static_cast<std::ptrdiff_t>(grid.sizeX()) * grid.sizeY();
  const int zRange = grid.is3D() ? 1 : 0;
  std::vector<Move> moves;
  for (int dz = -zRange; dz <= zRange; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int axes = (dx != 0) + (dy != 0) + (dz != 0);
        if (axes == 0) continue;
        Move m{dx, dy, dz, dx + dy * sx + dz * sxy, std::sqrt(static_cast<double>(axes)), {}};
        // Every proper sub-move (drop some of the non-zero components) passes a corner.
        for (int mask = 1; mask < 7; ++mask) {
          const int sdx = (mask & 1) ? dx : 0, sdy = (mask & 2) ? dy : 0, sdz = (mask & 4) ? dz : 0;
          const int subAxes = (sdx != 0) + (sdy != 0) + (sdz != 0);
          if (subAxes == 0 || subAxes == axes) continue;
          const std::ptrdiff_t off = sdx + sdy * sx + sdz * sxy;
          if (std::find(m.corners.begin(), m.corners.end(), off) == m.corners.end()) m.corners.push_back(off);
        }
        moves.push_back(std::move(m));
      }
  return moves;
}

// Built by appending: GCC 12 warns falsely (-Wrestrict) on chained string operator+.
std::string cellText(GridCell c, bool is3D) {
  std::string s("(");
  s.append(std::to_string(c.x)).append(", ").append(std::to_string(c.y));
  if (is3D) s.append(", ").append(std::to_string(c.z));
  s.append(")");
  return s;
}

}  // namespace

GridPlanner::GridPlanner(GridPlannerOptions options) : options_(options) {}

const char *toString(SearchAlgorithm a) {
  switch (a) {
    case SearchAlgorithm::AStar: return "astar";
    case SearchAlgorithm::Dijkstra: return "dijkstra";
    case SearchAlgorithm::GreedyBestFirst: return "greedy";
  }
  return "astar";
}
const char *toString(Heuristic h) {
  switch (h) {
    case Heuristic::Manhattan: return "manhattan";
    case Heuristic::Chebyshev: return "chebyshev";
    case Heuristic::Euclidean: return "euclidean";
  }
  return "euclidean";
}
const char *toString(TieBreak t) { return t == TieBreak::LowestH ? "lowest-h" : "cross-product"; }
bool isAdmissible(Heuristic h) { return h != Heuristic::Manhattan; }

MapResult<GridPlan> GridPlanner::plan(const PlanningGrid &grid, GridCell start, const std::vector<GridCell> &goals) {
  using Result = MapResult<GridPlan>;
  const auto began = std::chrono::steady_clock::now();
  const bool is3D = grid.is3D();
  if (grid.empty()) return Result::failure("planning: the grid is empty");
  if (grid.cellCount() >= std::numeric_limits<uint32_t>::max()) return Result::failure("planning: the grid is too large");
  if (!grid.contains(start)) return Result::failure("start " + cellText(start, is3D) + " lies outside the grid");
  if (grid.isBlocked(start)) return Result::failure("start " + cellText(start, is3D) + " lies in an obstacle (or within the robot's radius of one)");
  if (goals.empty()) return Result::failure("planning: no goal given");
  for (std::size_t i = 0; i < goals.size(); ++i) {
    std::string name("goal ");
    if (goals.size() > 1) name.append(std::to_string(i + 1)).append(" ");
    if (!grid.contains(goals[i])) return Result::failure(name + cellText(goals[i], is3D) + " lies outside the grid");
    if (grid.isBlocked(goals[i])) return Result::failure(name + cellText(goals[i], is3D) + " lies in an obstacle (or within the robot's radius of one)");
  }

  const std::size_t n = grid.cellCount();
  g_.assign(n, std::numeric_limits<double>::infinity());
  parent_.assign(n, kNoParent);
  // One byte per cell for blocked, closed and goal: one memory access per neighbour.
  const std::vector<uint8_t> &mask = grid.blockedMask();
  flags_.resize(n);
  for (std::size_t i = 0; i < n; ++i) flags_[i] = mask[i] ? kBlocked : 0;
  open_.clear();
  for (const GridCell &goal : goals) flags_[grid.indexOf(goal)] |= kGoal;
  const std::vector<Move> moves = movesFor(grid);
  uint8_t *flags = flags_.data();
  double *g = g_.data();
  const int sx = grid.sizeX(), sy = grid.sizeY(), sz = grid.sizeZ();
  const std::size_t sxy = static_cast<std::size_t>(sx) * static_cast<std::size_t>(sy);

  const SearchAlgorithm algorithm = options_.algorithm;
  const Heuristic heuristic = options_.heuristic;
  const bool crossTie = options_.tieBreak == TieBreak::CrossProduct;
  auto distance = [heuristic](double ax, double ay, double az) {
    switch (heuristic) {
      case Heuristic::Manhattan: return ax + ay + az;
      case Heuristic::Chebyshev: return std::max({ax, ay, az});
      case Heuristic::Euclidean: break;
    }
    return std::sqrt(ax * ax + ay * ay + az * az);
  };
  // h and the tie key of a cell; Dijkstra ignores h in f but still breaks ties with it.
  auto estimate = [&](int x, int y, int z, double &tie) {
    double best = std::numeric_limits<double>::infinity();
    const GridCell *nearest = &goals.front();
    for (const GridCell &goal : goals) {
      const double d = distance(std::abs(x - goal.x), std::abs(y - goal.y), std::abs(z - goal.z));
      if (d < best) {
        best = d;
        nearest = &goal;
      }
    }
    if (crossTie) {
      const double ux = x - nearest->x, uy = y - nearest->y, uz = z - nearest->z;
      const double vx = start.x - nearest->x, vy = start.y - nearest->y, vz = start.z - nearest->z;
      const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
      tie = std::abs(cz) + std::abs(cx) + std::abs(cy);
    } else {
      tie = best;
    }
    return best;
  };
  // f is rounded to 1e-9 so sums of √2 that are equal on paper tie despite rounding;
  // the tie key then decides. Paths stay optimal to 1e-9 cells.
  auto priority = [algorithm](double g, double h) {
    const double f = algorithm == SearchAlgorithm::AStar ? g + h : algorithm == SearchAlgorithm::Dijkstra ? g : h;
    return std::round(f * 1e9) * 1e-9;
  };
  // std heap is a max-heap: "a < b" means a is served later.
  auto later = [](const OpenEntry &a, const OpenEntry &b) { return a.f > b.f || (a.f == b.f && a.tie > b.tie); };

  const std::size_t startIndex = grid.indexOf(start);
  g[startIndex] = 0.0;
  double tie = 0.0;
  const double h0 = estimate(start.x, start.y, start.z, tie);
  open_.push_back({priority(0.0, h0), static_cast<float>(tie), static_cast<uint32_t>(startIndex)});

  std::size_t expanded = 0;
  int64_t reached = -1;
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), later);
    const std::size_t cur = open_.back().index;
    open_.pop_back();
    // A cell may sit in the list several times; its first pop has the best g (consistent h).
    if (flags[cur] & kClosed) continue;
    flags[cur] |= kClosed;
    ++expanded;
    if (flags[cur] & kGoal) {
      reached = static_cast<int64_t>(cur);
      break;
    }
    const int cz = static_cast<int>(cur / sxy);
    const std::size_t inLayer = cur - static_cast<std::size_t>(cz) * sxy;
    const int cy = static_cast<int>(inLayer / static_cast<std::size_t>(sx)), cx = static_cast<int>(inLayer % static_cast<std::size_t>(sx));
    const double gCur = g[cur];
    for (const Move &m : moves) {
      const int x = cx + m.dx, y = cy + m.dy, z = cz + m.dz;
      if (x < 0 || y < 0 || z < 0 || x >= sx || y >= sy || z >= sz) continue;
      const std::size_t next = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(cur) + m.offset);
      if (flags[next] & (kBlocked | kClosed)) continue;
      bool cutsCorner = false;
      for (std::ptrdiff_t off : m.corners)
        if (flags[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(cur) + off)] & kBlocked) {
          cutsCorner = true;
          break;
        }
      if (cutsCorner) continue;
      const double gNext = gCur + m.cost;
      if (gNext >= g[next]) continue;
      g[next] = gNext;
      parent_[next] = static_cast<uint32_t>(cur);
      const double h = estimate(x, y, z, tie);
      open_.push_back({priority(gNext, h), static_cast<float>(tie), static_cast<uint32_t>(next)});
      std::push_heap(open_.begin(), open_.end(), later);
    }
  }

  const double elapsedMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - began).count();
  if (reached < 0)
    return Result::failure("no path: no goal can be reached from the start " + cellText(start, is3D) + " (" + std::to_string(expanded) + " cells explored)");

  GridPlan plan;
  plan.cost = g_[static_cast<std::size_t>(reached)];
  plan.expandedCells = expanded;
  for (uint32_t i = static_cast<uint32_t>(reached); i != kNoParent; i = parent_[i]) plan.cells.push_back(grid.cellOfIndex(i));
  std::reverse(plan.cells.begin(), plan.cells.end());
  const GridCell goalCell = plan.cells.back();
  plan.goalIndex = static_cast<std::size_t>(std::find(goals.begin(), goals.end(), goalCell) - goals.begin());
  if (options_.keepCostField) plan.costField = std::move(g_);  // the next plan() reallocates
  plan.planningMs = elapsedMs;
  return plan;
}

}  // namespace cairn::maps
