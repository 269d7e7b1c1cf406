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
// of the grid padded with a blocked border, so a neighbour needs no bounds test. The state
// of a cell (blocked, goal, reached, closed) is one byte of that copy, rebuilt per plan, so
// nothing else is cleared between plans and a neighbour's test touches g (a separate
// array) only for cells already reached and still open. The search loop is compiled per
// heuristic, tie rule and 2D/3D, so h inlines. The open list is a bucket queue on f
// (1/16-cell buckets, a ring of 256 reused round and round, farther entries held aside)
// whose current bucket is sorted once it becomes current, plus a heap for later pushes
// into it and a front heap for pushes below its minimum (A* with the lowest-h rule walking
// a plateau of equal f). Every entry names the parent that pushed it: an entry whose cell
// has been closed or reached again through a better parent since is superseded and
// dropped when its bucket becomes current — with A* nearly half the entries (on the
// office grid a cell is typically first reached by a sideways step at f + 0.59 and soon
// after on the plateau of equal f: 550k of 1.2M pushes, a 40k-entry heap when kept). The pop
// order is exactly that of one global heap on (f, tie). Nothing is allocated per
// expansion once the buffers have grown.
//
// Ties between equal f (f rounded to 2^-20 cells): LowestH prefers the cell nearer the goal
// (deeper, fewer expansions); CrossProduct prefers cells near the straight start–goal
// line, by |Δ(cell, goal) × Δ(start, goal)|. Neither changes f, so optimality is kept;
// with 8 neighbours A*'s f seldom ties, greedy search's (f = h) often does.
//
// Not thread-safe: one planner per thread. It keeps its buffers between plans.

#include "maps/map_result.h"
#include "maps/planning_grid.h"

#include <string>
#include <vector>

namespace cairn::maps {

/// JumpPointSearch: A* on jump points (2D only; on 3D grids it runs as AStar).
enum class SearchAlgorithm { AStar, Dijkstra, GreedyBestFirst, JumpPointSearch };
enum class Heuristic { Manhattan, Chebyshev, Euclidean, Octile };
enum class TieBreak { LowestH, CrossProduct };

struct GridPlannerOptions {
  /// JPS by default: on 2D grids the same optimal paths as A* at a fraction of the time
  /// (office grid ~2 ms vs ~45 ms), on 3D grids it is A*. The cost field then only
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
    uint64_t key;     ///< f (upper 40 bits, 2^-20 cells) then the tie key (lower 24 bits)
    uint32_t index;   ///< cell of the padded grid
    uint32_t parent;  ///< the cell that pushed it: superseded once the cell's parent is another
  };
  // plan()'s steps (grid_planner.cpp).
  struct PaddedLayout;
  struct SearchContext;
  bool padGrid(const PlanningGrid &grid, const std::vector<GridCell> &goals, PaddedLayout &layout);
  int64_t runSearch(const SearchContext &c, bool is3D, bool crossTie, std::size_t &expanded);
  template <Heuristic H, bool Cross, bool Flat>
  int64_t search(const SearchContext &c, std::size_t &expanded);
  void tracePath(uint32_t reached, bool jumpPoints, const PaddedLayout &layout, GridPlan &plan) const;
  void fillCostField(const PaddedLayout &layout, std::size_t cellCount, GridPlan &plan) const;
  template <typename Priority>
  int64_t jumpPointSearch(uint32_t startIndex, int32_t px, std::size_t &expanded, Priority priority);
  void pushOpen(OpenEntry e);
  void takeFar();
  bool popOpen(OpenEntry &e);
  void clearOpen();

  GridPlannerOptions options_;
  // Per padded cell: g and parent (valid where flags_ has kReached), kept between plans.
  std::vector<double> g_;
  std::vector<uint32_t> parent_;
  std::vector<uint8_t> flags_;  ///< padded grid: blocked / goal / reached / closed per cell
  // Bucket queue: bucket b (f in [b, b + 1) sixteenths of a cell) lives in
  // buckets_[b % 256] while it lies less than 256 buckets above the current one, in far_
  // otherwise. The current bucket is sorted_ (from sortedNext_ on) and heap_ (pushed into
  // it since, or below it, which an inconsistent heuristic can do).
  std::vector<std::vector<OpenEntry>> buckets_;
  std::vector<OpenEntry> sorted_;  ///< the current bucket, sorted when it became current
  std::size_t sortedNext_ = 0;     ///< sorted_[sortedNext_] is its least entry not yet taken
  std::vector<OpenEntry> heap_;    ///< entries pushed into the current bucket since
  std::vector<OpenEntry> front_;   ///< entries pushed below the current bucket's minimum, served first
  std::size_t currentBucket_ = 0;
  std::size_t bucketed_ = 0;    ///< entries in buckets_ (not in heap_)
  std::vector<OpenEntry> far_;  ///< entries beyond the ring's reach
  std::size_t farMin_ = 0;      ///< the least bucket in far_
};

const char *toString(SearchAlgorithm a);
const char *toString(Heuristic h);
const char *toString(TieBreak t);
/// True for the heuristics that never overestimate with 1/√2/√3 step costs (all but Manhattan).
bool isAdmissible(Heuristic h);

}  // namespace cairn::maps
