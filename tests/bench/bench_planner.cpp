// Planner benchmarks (issue #5): plan time on 1000 × 1000 grids — open, maze, office —
// for A* with each heuristic, Dijkstra, greedy best-first and jump point search (JPS: the
// "expanded" counter counts jump points), corner to corner.
// Target: the office grid with A* well under 50 ms on one core.
// Each benchmark plans once before timing, as a robot's planner does: it keeps its
// buffers (16 bytes per cell) between plans, so the first plan's page faults are not
// what a replan costs. The cost field (a copy of g for drawing) is off except in the
// "_costfield" rows, which show what handing it out adds.
#include "maps/grid_planner.h"

#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include <random>

namespace {

using namespace cairn::maps;

constexpr int kSize = 1000;

PlanningGrid fromMask(const cv::Mat &blocked) {
  PlanningGrid g(blocked.cols, blocked.rows);
  for (int y = 0; y < blocked.rows; ++y)
    for (int x = 0; x < blocked.cols; ++x) g.setBlocked({x, y, 0}, blocked.at<uint8_t>(y, x) != 0);
  return g;
}

const PlanningGrid &openGrid() {
  static const PlanningGrid g(kSize, kSize);
  return g;
}

// A perfect maze (depth-first backtracker, seeded): 100 × 100 nodes, 8-cell passages, 2-cell walls.
const PlanningGrid &mazeGrid() {
  static const PlanningGrid g = [] {
    const int nodes = kSize / 10, pitch = 10, wall = 2;
    cv::Mat m(kSize, kSize, CV_8UC1, cv::Scalar(1));
    std::vector<uint8_t> seen(static_cast<std::size_t>(nodes * nodes), 0);
    std::mt19937 rng(5);
    std::vector<std::pair<int, int>> stack{{0, 0}};
    seen[0] = 1;
    auto open = [&](int x0, int y0, int x1, int y1) { cv::rectangle(m, {x0, y0}, {x1, y1}, cv::Scalar(0), cv::FILLED); };
    open(wall, wall, pitch - 1, pitch - 1);
    while (!stack.empty()) {
      const auto [x, y] = stack.back();
      std::vector<std::pair<int, int>> next;
      for (auto [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
        const int nx = x + dx, ny = y + dy;
        if (nx >= 0 && ny >= 0 && nx < nodes && ny < nodes && !seen[static_cast<std::size_t>(ny * nodes + nx)])
          next.push_back({nx, ny});
      }
      if (next.empty()) {
        stack.pop_back();
        continue;
      }
      const auto [nx, ny] = next[std::uniform_int_distribution<std::size_t>(0, next.size() - 1)(rng)];
      seen[static_cast<std::size_t>(ny * nodes + nx)] = 1;
      open(std::min(x, nx) * pitch + wall, std::min(y, ny) * pitch + wall, std::max(x, nx) * pitch + pitch - 1,
           std::max(y, ny) * pitch + pitch - 1);
      stack.push_back({nx, ny});
    }
    return fromMask(m);
  }();
  return g;
}

// An office floor at 5 cm cells (50 × 50 m): three bands of two room rows (7.25 m deep,
// 5.75 m wide) on both sides of a 2 m corridor, corridors joined at both ends (loops),
// one 1 m door per room, 20 cm walls. Carved out of solid rock.
const PlanningGrid &officeGrid() {
  static const PlanningGrid g = [] {
    cv::Mat m(kSize, kSize, CV_8UC1, cv::Scalar(1));
    auto carve = [&](int x0, int y0, int x1, int y1) { cv::rectangle(m, {x0, y0}, {x1, y1}, cv::Scalar(0), cv::FILLED); };
    const int rooms = 8, roomW = 115, left = 45, depth = 145, corridor = 40, band = 2 * depth + corridor, half = 2;
    carve(7, 7, left - half, kSize - 7);                          // west corridor
    carve(left + rooms * roomW + half, 7, kSize - 7, kSize - 7);  // east corridor
    for (int k = 0; k < 3; ++k) {
      const int y0 = 5 + k * band;
      carve(7, y0 + depth + half, kSize - 7, y0 + depth + corridor - half);  // band corridor
      for (int i = 0; i < rooms; ++i) {
        const int x0 = left + i * roomW, cx = x0 + roomW / 2;
        carve(x0 + half, y0 + half, x0 + roomW - half, y0 + depth - half);                    // north room
        carve(x0 + half, y0 + depth + corridor + half, x0 + roomW - half, y0 + band - half);  // south room
        carve(cx - 10, y0 + depth - half, cx + 10, y0 + depth + half);                        // its door
        carve(cx - 10, y0 + depth + corridor - half, cx + 10, y0 + depth + corridor + half);
      }
    }
    return fromMask(m);
  }();
  return g;
}

void runPlan(benchmark::State &state, const PlanningGrid &grid, GridCell start, GridCell goal, SearchAlgorithm a, Heuristic h,
             bool costField) {
  GridPlannerOptions o;
  o.algorithm = a;
  o.heuristic = h;
  o.keepCostField = costField;
  GridPlanner planner(o);
  if (!planner.plan(grid, start, {goal})) {
    state.SkipWithError("no path");
    return;
  }
  std::size_t expanded = 0;
  double cost = 0;
  for (auto _ : state) {
    auto r = planner.plan(grid, start, {goal});
    if (!r) {
      state.SkipWithError(r.error().c_str());
      return;
    }
    expanded = r->expandedCells;
    cost = r->cost;
    benchmark::DoNotOptimize(r);
  }
  state.counters["expanded"] = static_cast<double>(expanded);
  state.counters["cost"] = cost;
}

struct Scenario {
  const char *name;
  const PlanningGrid &(*grid)();
  GridCell start, goal;
};

const Scenario kScenarios[] = {
    {"open", &openGrid, {10, 10, 0}, {989, 989, 0}},
    {"maze", &mazeGrid, {5, 5, 0}, {995, 995, 0}},
    {"office", &officeGrid, {60, 20, 0}, {950, 980, 0}},  // north-west room to south-east room
};

struct Variant {
  const char *name;
  SearchAlgorithm algorithm;
  Heuristic heuristic;
  bool costField = false;
};

const Variant kVariants[] = {
    {"astar_manhattan", SearchAlgorithm::AStar, Heuristic::Manhattan},
    {"astar_chebyshev", SearchAlgorithm::AStar, Heuristic::Chebyshev},
    {"astar_euclidean", SearchAlgorithm::AStar, Heuristic::Euclidean},
    {"astar_octile", SearchAlgorithm::AStar, Heuristic::Octile},
    {"astar_octile_costfield", SearchAlgorithm::AStar, Heuristic::Octile, true},
    {"dijkstra", SearchAlgorithm::Dijkstra, Heuristic::Euclidean},
    {"greedy_euclidean", SearchAlgorithm::GreedyBestFirst, Heuristic::Euclidean},
    {"greedy_octile", SearchAlgorithm::GreedyBestFirst, Heuristic::Octile},
    {"jps_octile", SearchAlgorithm::JumpPointSearch, Heuristic::Octile},
    {"jps_octile_costfield", SearchAlgorithm::JumpPointSearch, Heuristic::Octile, true},
};

const bool kRegistered = [] {
  for (const Scenario &s : kScenarios)
    for (const Variant &v : kVariants)
      benchmark::RegisterBenchmark((std::string("BM_Plan1000/") + s.name + "/" + v.name).c_str(), [s, v](benchmark::State &st) {
        runPlan(st, s.grid(), s.start, s.goal, v.algorithm, v.heuristic, v.costField);
      })->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
