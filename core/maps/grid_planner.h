#pragma once
// GridPlanner: best-first search on a PlanningGrid (SPEC §9). 8 neighbours in 2D, 26 in
// 3D, step costs 1, √2, √3 (in cells); a diagonal step may not cut the corner of a
// blocked cell. f = g + h for A*, h = 0 for Dijkstra, f = h for greedy best-first.
// Several goals: h is the minimum over the goals and the first goal popped wins.
//
// Heuristics for these step costs: Chebyshev (max |Δ|) and Euclidean never overestimate
// and are consistent, so A* with them returns optimal paths (as Dijkstra does); Manhattan
// (Σ |Δ|) overestimates every diagonal step (2 > √2), so A* with it is fast but may
// return a longer path. Closed cells are never reopened.
//
// Ties between equal f (f rounded to 1e-9): LowestH prefers the cell nearer the goal
// (deeper, fewer expansions); CrossProduct prefers cells near the straight start–goal
// line, by |Δ(cell, goal) × Δ(start, goal)|. Neither changes f, so optimality is kept;
// with 8 neighbours A*'s f seldom ties, greedy search's (f = h) often does.
//
// Not thread-safe: one planner per thread. It keeps its buffers between plans.

#include "map_result.h"
#include "planning_grid.h"

#include <string>
#include <vector>

namespace cairn::maps {

enum class SearchAlgorithm { AStar, Dijkstra, GreedyBestFirst };
enum class Heuristic { Manhattan, Chebyshev, Euclidean };
enum class TieBreak { LowestH, CrossProduct };

struct GridPlannerOptions {
  SearchAlgorithm algorithm = SearchAlgorithm::AStar;
  Heuristic heuristic = Heuristic::Euclidean;
  TieBreak tieBreak = TieBreak::LowestH;
  bool keepCostField = true;  ///< hand out g per cell for drawing (costs a copy-free move of the buffer)
};

struct GridPlan {
  std::vector<GridCell> cells;    ///< start … goal, inclusive
  double cost = 0.0;              ///< sum of step costs, in cells
  std::size_t goalIndex = 0;      ///< which of the goals was reached
  std::size_t expandedCells = 0;  ///< cells taken off the open list
  double planningMs = 0.0;        ///< wall time of plan()
  /// g per cell (cells, PlanningGrid order); +inf where the search never reached.
  /// Empty unless GridPlannerOptions::keepCostField.
  std::vector<double> costField;
};

class GridPlanner {
 public:
  explicit GridPlanner(GridPlannerOptions options = {});
  const GridPlannerOptions &options() const { return options_; }
  void setOptions(const GridPlannerOptions &options) { options_ = options; }

  /// Errors: start or a goal off the grid or in a blocked cell, no goals, no path.
  MapResult<GridPlan> plan(const PlanningGrid &grid, GridCell start, const std::vector<GridCell> &goals);

 private:
  // 16 bytes, so the open list stays cache-friendly on million-cell grids.
  struct OpenEntry {
    double f;        ///< priority
    float tie;       ///< second key among equal f
    uint32_t index;  ///< cell
  };
  GridPlannerOptions options_;
  std::vector<double> g_;
  std::vector<uint32_t> parent_;
  std::vector<uint8_t> flags_;  ///< blocked / closed / goal per cell
  std::vector<OpenEntry> open_;
};

const char *toString(SearchAlgorithm a);
const char *toString(Heuristic h);
const char *toString(TieBreak t);
/// True for the heuristics that never overestimate with 1/√2/√3 step costs.
bool isAdmissible(Heuristic h);

}  // namespace cairn::maps
