#pragma once
// GridPlanner: best-first search on a PlanningGrid (SPEC §9). 8 neighbours in 2D, 26 in
// 3D, step costs 1, √2, √3 (in cells); a diagonal step may not cut the corner of a
// blocked cell. f = g + h for A*, h = 0 for Dijkstra, f = h for greedy best-first.
// Several goals: h is the minimum over the goals and the first goal popped wins.
//
// Jump point search (Harabor & Grastien 2011), 2D only: A* over jump points, in the
// variant without corner cutting (the rule above), on the same open list. Jumps skip the
// cells whose optimal paths symmetric ones already cover; the path handed out is filled
// in cell by cell, so callers see A*'s path format and cost. expandedCells counts jump
// points, and the cost field holds g at the jump points reached only. Several goals work
// (every goal is a jump point). On 3D grids JumpPointSearch runs as AStar.
//
// Heuristics for these step costs: Octile (the exact cost of the best path on an empty
// grid: (√2−1)·min + max in 2D, √3/√2/1 by the sorted |Δ| in 3D), Chebyshev (max |Δ|)
// and Euclidean never overestimate and are consistent, so A* with them returns optimal
// paths (as Dijkstra does); Octile is the tightest, so it expands the fewest cells.
// Manhattan (Σ |Δ|) overestimates every diagonal step (2 > √2), so A* with it is fast but
// may return a longer path. Closed cells are never reopened.
//
// Speed (1000 × 1000 grids, tests/bench/bench_planner.cpp): the search runs on a copy
// of the grid padded with a blocked border, so a neighbour needs no bounds test; per cell
// one 16-byte node (g, parent, generation stamp), so nothing is cleared between plans;
// the open list is a bucket queue on f (1/16-cell buckets) whose current bucket is a
// 4-ary heap, plus a front heap for entries pushed below that heap's minimum (A* with
// the lowest-h rule walking a plateau of equal f: otherwise a 40k-entry heap on the
// office grid). The pop order is exactly that of one global heap on (f, tie) — a push
// below the current bucket goes into the heaps — but the heaps stay small and in cache.
// Nothing is allocated per expansion once the buffers have grown.
//
// Ties between equal f (f rounded to 2^-20 cells): LowestH prefers the cell nearer the goal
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

/// JumpPointSearch: A* on jump points (2D only; on 3D grids it runs as AStar).
enum class SearchAlgorithm { AStar, Dijkstra, GreedyBestFirst, JumpPointSearch };
enum class Heuristic { Manhattan, Chebyshev, Euclidean, Octile };
enum class TieBreak { LowestH, CrossProduct };

struct GridPlannerOptions {
  /// JPS by default: on 2D grids the same optimal paths as A* at a fraction of the time
  /// (office grid ~2 ms vs ~140 ms), on 3D grids it is A*. The cost field then only
  /// holds g at the jump points: ask for AStar to draw the explored region.
  SearchAlgorithm algorithm = SearchAlgorithm::JumpPointSearch;
  Heuristic heuristic = Heuristic::Octile;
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
    uint64_t key;    ///< f (upper 40 bits, 2^-20 cells) then the tie key (lower 24 bits)
    uint32_t index;  ///< cell of the padded grid
  };
  // One per padded cell: g and parent are valid when stamp ≥ generation_ (reached), the
  // cell is closed when stamp == generation_ + 1. 16 bytes: one cache line access per neighbour.
  struct Node {
    double g;
    uint32_t parent;
    uint32_t stamp;
  };
  template <typename Priority>
  int64_t jumpPointSearch(uint32_t startIndex, int32_t px, std::size_t &expanded, Priority priority);
  void pushOpen(const OpenEntry &e);
  bool popOpen(OpenEntry &e);
  void clearOpen();

  GridPlannerOptions options_;
  std::vector<Node> nodes_;
  uint32_t generation_ = 1;
  std::vector<uint8_t> flags_;  ///< padded grid: blocked / goal per cell
  // Bucket queue: bucket b holds f in [b, b + 1); heap_ holds the current bucket (and
  // anything pushed below it, which an inconsistent heuristic can do).
  std::vector<std::vector<OpenEntry>> buckets_;
  std::vector<OpenEntry> heap_;
  std::vector<OpenEntry> front_;  ///< entries pushed below heap_'s minimum, served first
  std::size_t currentBucket_ = 0;
  std::size_t bucketed_ = 0;  ///< entries in buckets_ (not in heap_)
};

const char *toString(SearchAlgorithm a);
const char *toString(Heuristic h);
const char *toString(TieBreak t);
/// True for the heuristics that never overestimate with 1/√2/√3 step costs (all but Manhattan).
bool isAdmissible(Heuristic h);

}  // namespace cairn::maps
