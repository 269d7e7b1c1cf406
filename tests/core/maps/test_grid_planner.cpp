// GridPlanner and WorldPathPlanner: optimality against an independent reference and
// Dijkstra, valid moves, several goals, inflation, tie-breaks, the cost field, errors.
#include "maps/grid_planner.h"
#include "maps/world_path_planner.h"

#include <QtTest>

#include <cmath>
#include <limits>
#include <random>

using namespace cairn::maps;

namespace {

PlanningGrid randomGrid(int sx, int sy, int sz, double density, std::mt19937 &rng) {
  PlanningGrid g(sx, sy, sz);
  std::bernoulli_distribution blocked(density);
  for (auto &b : g.blockedMask()) b = blocked(rng) ? 1 : 0;
  return g;
}

GridCell randomFreeCell(const PlanningGrid &g, std::mt19937 &rng) {
  std::uniform_int_distribution<int> x(0, g.sizeX() - 1), y(0, g.sizeY() - 1), z(0, g.sizeZ() - 1);
  for (;;) {
    const GridCell c{x(rng), y(rng), z(rng)};
    if (!g.isBlocked(c)) return c;
  }
}

bool legalStep(const PlanningGrid &g, GridCell a, GridCell b, double &cost) {
  const int dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z;
  if (std::abs(dx) > 1 || std::abs(dy) > 1 || std::abs(dz) > 1 || (dx == 0 && dy == 0 && dz == 0)) return false;
  if (!g.contains(b) || g.isBlocked(b)) return false;
  // No corner cutting: every cell reached by a subset of the step's components is free.
  for (int mask = 1; mask < 8; ++mask) {
    const GridCell c{a.x + ((mask & 1) ? dx : 0), a.y + ((mask & 2) ? dy : 0), a.z + ((mask & 4) ? dz : 0)};
    if (g.isBlocked(c)) return false;
  }
  cost = std::sqrt(double(std::abs(dx) + std::abs(dy) + std::abs(dz)));
  return true;
}

// Independent reference: relax every cell until nothing changes (Bellman–Ford on the grid).
std::vector<double> referenceCosts(const PlanningGrid &g, GridCell start) {
  std::vector<double> d(g.cellCount(), std::numeric_limits<double>::infinity());
  d[g.indexOf(start)] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < g.cellCount(); ++i) {
      if (d[i] == std::numeric_limits<double>::infinity()) continue;
      const GridCell a = g.cellOfIndex(i);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const GridCell b{a.x + dx, a.y + dy, a.z + dz};
            double step;
            if (!g.contains(b) || !legalStep(g, a, b, step)) continue;
            if (d[i] + step < d[g.indexOf(b)] - 1e-12) {
              d[g.indexOf(b)] = d[i] + step;
              changed = true;
            }
          }
    }
  }
  return d;
}

void checkPath(const PlanningGrid &g, const GridPlan &plan, GridCell start, GridCell goal) {
  QVERIFY(!plan.cells.empty());
  QCOMPARE(plan.cells.front(), start);
  QCOMPARE(plan.cells.back(), goal);
  double sum = 0;
  for (std::size_t i = 1; i < plan.cells.size(); ++i) {
    double step = 0;
    QVERIFY(legalStep(g, plan.cells[i - 1], plan.cells[i], step));
    sum += step;
  }
  QVERIFY(std::abs(sum - plan.cost) < 1e-9);
}

// The office floor of tests/bench/bench_planner.cpp (1000 × 1000 cells at 5 cm): three
// bands of room rows on both sides of corridors, one door per room, carved out of rock.
PlanningGrid officeGrid() {
  constexpr int kSize = 1000;
  PlanningGrid g(kSize, kSize);
  for (auto &b : g.blockedMask()) b = 1;
  auto carve = [&](int x0, int y0, int x1, int y1) {  // inclusive, like cv::rectangle FILLED
    for (int y = std::max(0, y0); y <= std::min(kSize - 1, y1); ++y)
      for (int x = std::max(0, x0); x <= std::min(kSize - 1, x1); ++x) g.setBlocked({x, y, 0}, false);
  };
  const int rooms = 8, roomW = 115, left = 45, depth = 145, corridor = 40, band = 2 * depth + corridor, half = 2;
  carve(7, 7, left - half, kSize - 7);
  carve(left + rooms * roomW + half, 7, kSize - 7, kSize - 7);
  for (int k = 0; k < 3; ++k) {
    const int y0 = 5 + k * band;
    carve(7, y0 + depth + half, kSize - 7, y0 + depth + corridor - half);
    for (int i = 0; i < rooms; ++i) {
      const int x0 = left + i * roomW, cx = x0 + roomW / 2;
      carve(x0 + half, y0 + half, x0 + roomW - half, y0 + depth - half);
      carve(x0 + half, y0 + depth + corridor + half, x0 + roomW - half, y0 + band - half);
      carve(cx - 10, y0 + depth - half, cx + 10, y0 + depth + half);
      carve(cx - 10, y0 + depth + corridor - half, cx + 10, y0 + depth + corridor + half);
    }
  }
  return g;
}

// Random walls (straight runs) on an otherwise random grid: long jumps and many forced neighbours.
PlanningGrid wallGrid(int sx, int sy, double density, int walls, std::mt19937 &rng) {
  PlanningGrid g = randomGrid(sx, sy, 1, density, rng);
  std::uniform_int_distribution<int> x(0, sx - 1), y(0, sy - 1), len(3, 20), dir(0, 1);
  for (int w = 0; w < walls; ++w) {
    const int x0 = x(rng), y0 = y(rng), n = len(rng), horizontal = dir(rng);
    for (int i = 0; i < n; ++i) {
      const GridCell c{horizontal ? x0 + i : x0, horizontal ? y0 : y0 + i, 0};
      if (g.contains(c)) g.setBlocked(c, true);
    }
  }
  return g;
}

GridPlannerOptions with(SearchAlgorithm a, Heuristic h = Heuristic::Euclidean, TieBreak t = TieBreak::LowestH) {
  GridPlannerOptions o;
  o.algorithm = a;
  o.heuristic = h;
  o.tieBreak = t;
  return o;
}

}  // namespace

class TestGridPlanner : public QObject {
  Q_OBJECT
 private slots:
  void admissibleAStarMatchesDijkstraOnRandomGrids() {
    std::mt19937 rng(2024);
    int solved = 0, unsolvable = 0;
    for (int trial = 0; trial < 120; ++trial) {
      const bool threeD = trial % 4 == 3;
      const PlanningGrid grid = threeD ? randomGrid(12, 10, 6, 0.3, rng) : randomGrid(50, 35, 1, 0.25 + 0.1 * (trial % 3), rng);
      const GridCell start = randomFreeCell(grid, rng), goal = randomFreeCell(grid, rng);
      const double reference = referenceCosts(grid, start)[grid.indexOf(goal)];
      GridPlanner dijkstra(with(SearchAlgorithm::Dijkstra));
      const auto d = dijkstra.plan(grid, start, {goal});
      if (!std::isfinite(reference)) {
        QVERIFY(!d.ok());
        QVERIFY(d.error().find("no path") != std::string::npos);
        ++unsolvable;
        continue;
      }
      QVERIFY2(d.ok(), d.error().c_str());
      QVERIFY(std::abs(d->cost - reference) < 1e-9);
      checkPath(grid, d.value(), start, goal);
      for (Heuristic h : {Heuristic::Chebyshev, Heuristic::Euclidean, Heuristic::Octile}) {
        for (TieBreak t : {TieBreak::LowestH, TieBreak::CrossProduct}) {
          GridPlanner astar(with(SearchAlgorithm::AStar, h, t));
          const auto a = astar.plan(grid, start, {goal});
          QVERIFY2(a.ok(), a.error().c_str());
          QVERIFY2(
              std::abs(a->cost - d->cost) < 1e-9,
              qPrintable(
                  QString("trial %1 %2/%3: %4 vs %5").arg(trial).arg(toString(h)).arg(toString(t)).arg(a->cost).arg(d->cost)));
          QVERIFY(a->expandedCells <= d->expandedCells);
          checkPath(grid, a.value(), start, goal);
        }
      }
      // Inadmissible or greedy: a valid path, never shorter than the optimum.
      for (const auto &o :
           {with(SearchAlgorithm::AStar, Heuristic::Manhattan), with(SearchAlgorithm::GreedyBestFirst, Heuristic::Euclidean)}) {
        GridPlanner p(o);
        const auto r = p.plan(grid, start, {goal});
        QVERIFY2(r.ok(), r.error().c_str());
        QVERIFY(r->cost >= d->cost - 1e-9);
        checkPath(grid, r.value(), start, goal);
      }
      ++solved;
    }
    QVERIFY(solved > 50);
    QVERIFY(unsolvable > 0);
  }

  void jumpPointSearchMatchesDijkstraOnRandomGrids() {
    int solved = 0, unsolvable = 0;
    for (const unsigned seed : {1u, 7u, 42u, 2024u, 31337u}) {
      std::mt19937 rng(seed);
      for (int trial = 0; trial < 60; ++trial) {
        const double density = 0.05 * (trial % 9);  // 0 … 0.4
        const PlanningGrid grid = trial % 2 ? wallGrid(64, 48, density / 2, 25, rng) : randomGrid(64, 48, 1, density, rng);
        const GridCell start = randomFreeCell(grid, rng), goal = randomFreeCell(grid, rng);
        GridPlanner dijkstra(with(SearchAlgorithm::Dijkstra));
        const auto d = dijkstra.plan(grid, start, {goal});
        for (Heuristic h : {Heuristic::Octile, Heuristic::Euclidean, Heuristic::Chebyshev}) {
          for (TieBreak t : {TieBreak::LowestH, TieBreak::CrossProduct}) {
            GridPlanner jps(with(SearchAlgorithm::JumpPointSearch, h, t));
            const auto j = jps.plan(grid, start, {goal});
            if (!d.ok()) {
              QVERIFY(!j.ok());
              QVERIFY2(j.error().find("no path") != std::string::npos, j.error().c_str());
              continue;
            }
            QVERIFY2(j.ok(), j.error().c_str());
            QVERIFY2(std::abs(j->cost - d->cost) < 1e-9, qPrintable(QString("seed %1 trial %2 %3/%4: jps %5 vs dijkstra %6")
                                                                        .arg(seed)
                                                                        .arg(trial)
                                                                        .arg(toString(h))
                                                                        .arg(toString(t))
                                                                        .arg(j->cost)
                                                                        .arg(d->cost)));
            checkPath(grid, j.value(), start, goal);  // cell by cell, legal steps, cost = sum of steps
          }
        }
        if (d.ok())
          ++solved;
        else
          ++unsolvable;
        // Several goals: the cost of the nearest by path, and the goal reported is one at that cost.
        std::vector<GridCell> goals{goal, randomFreeCell(grid, rng), randomFreeCell(grid, rng)};
        const auto dm = dijkstra.plan(grid, start, goals);
        GridPlanner jps(with(SearchAlgorithm::JumpPointSearch, Heuristic::Octile));
        const auto jm = jps.plan(grid, start, goals);
        QCOMPARE(jm.ok(), dm.ok());
        if (!dm.ok()) continue;
        QVERIFY(std::abs(jm->cost - dm->cost) < 1e-9);
        QVERIFY(jm->goalIndex < goals.size());
        checkPath(grid, jm.value(), start, goals[jm->goalIndex]);
      }
    }
    QVERIFY(solved > 200);
    QVERIFY(unsolvable > 0);
  }

  void jumpPointSearchOnTheOfficeGrid() {
    const PlanningGrid grid = officeGrid();
    const GridCell start{60, 20, 0}, goal{950, 980, 0};
    GridPlanner dijkstra(with(SearchAlgorithm::Dijkstra)), astar(with(SearchAlgorithm::AStar, Heuristic::Octile)),
        jps(with(SearchAlgorithm::JumpPointSearch, Heuristic::Octile));
    const auto d = dijkstra.plan(grid, start, {goal});
    const auto a = astar.plan(grid, start, {goal});
    const auto j = jps.plan(grid, start, {goal});
    QVERIFY2(d.ok() && a.ok() && j.ok(), "the office corners are connected");
    QVERIFY2(std::abs(j->cost - d->cost) < 1e-9, qPrintable(QString("jps %1 vs dijkstra %2").arg(j->cost).arg(d->cost)));
    checkPath(grid, j.value(), start, goal);
    // Jump points only: orders of magnitude fewer than A*'s cells.
    QVERIFY2(j->expandedCells * 100 < a->expandedCells,
             qPrintable(QString("%1 jump points vs %2 cells").arg(j->expandedCells).arg(a->expandedCells)));
    // The cost field holds g at the jump points reached (the start and the goal among them).
    QCOMPARE(j->costField.size(), grid.cellCount());
    QCOMPARE(j->costField[grid.indexOf(start)], 0.0);
    QVERIFY(std::abs(j->costField[grid.indexOf(goal)] - j->cost) < 1e-12);
    // Walled-in goal: reported as A* reports it.
    PlanningGrid closed = grid;
    for (int x = 940; x <= 960; ++x) closed.setBlocked({x, 970, 0}, true), closed.setBlocked({x, 990, 0}, true);
    for (int y = 970; y <= 990; ++y) closed.setBlocked({940, y, 0}, true), closed.setBlocked({960, y, 0}, true);
    const auto none = jps.plan(closed, start, {goal});
    QVERIFY(!none.ok());
    QVERIFY2(none.error().find("no path: no goal can be reached from the start (60, 20)") != std::string::npos,
             none.error().c_str());
    // Replanning with the same planner after that failure: no stale state.
    const auto again = jps.plan(grid, start, {goal});
    QVERIFY(again.ok());
    QCOMPARE(again->cells.size(), j->cells.size());
  }

  void jumpPointSearchOnA3DGridIsAStar() {
    std::mt19937 rng(9);
    const PlanningGrid grid = randomGrid(12, 10, 6, 0.2, rng);
    const GridCell start = randomFreeCell(grid, rng), goal = randomFreeCell(grid, rng);
    GridPlanner astar(with(SearchAlgorithm::AStar, Heuristic::Octile)),
        jps(with(SearchAlgorithm::JumpPointSearch, Heuristic::Octile));
    const auto a = astar.plan(grid, start, {goal});
    const auto j = jps.plan(grid, start, {goal});
    QCOMPARE(j.ok(), a.ok());
    if (a.ok()) {
      QCOMPARE(j->cost, a->cost);
      QCOMPARE(j->expandedCells, a->expandedCells);
    }
    QCOMPARE(QString(toString(SearchAlgorithm::JumpPointSearch)), QString("jps"));
  }

  void admissibility() {
    QVERIFY(isAdmissible(Heuristic::Chebyshev));
    QVERIFY(isAdmissible(Heuristic::Euclidean));
    QVERIFY(isAdmissible(Heuristic::Octile));
    QVERIFY(!isAdmissible(Heuristic::Manhattan));
  }

  void severalGoalsPickTheNearestByPath() {
    PlanningGrid grid(60, 60);
    // Goal 1 is nearer as the crow flies but walled in except for a far opening.
    for (int y = 20; y <= 40; ++y) grid.setBlocked({25, y, 0}, true);
    for (int x = 25; x <= 59; ++x) grid.setBlocked({x, 20, 0}, true);
    for (int x = 25; x <= 55; ++x) grid.setBlocked({x, 40, 0}, true);
    const GridCell start{20, 30, 0};
    const std::vector<GridCell> goals{{30, 30, 0}, {5, 55, 0}, {50, 5, 0}};
    for (const auto &o : {with(SearchAlgorithm::AStar, Heuristic::Euclidean), with(SearchAlgorithm::AStar, Heuristic::Chebyshev),
                          with(SearchAlgorithm::Dijkstra)}) {
      GridPlanner planner(o);
      double best = std::numeric_limits<double>::infinity();
      std::size_t bestIndex = 0;
      for (std::size_t i = 0; i < goals.size(); ++i) {
        const auto single = planner.plan(grid, start, {goals[i]});
        QVERIFY(single.ok());
        if (single->cost < best) {
          best = single->cost;
          bestIndex = i;
        }
      }
      const auto multi = planner.plan(grid, start, goals);
      QVERIFY2(multi.ok(), multi.error().c_str());
      QCOMPARE(multi->goalIndex, bestIndex);
      QVERIFY(std::abs(multi->cost - best) < 1e-9);
      QVERIFY(bestIndex != 0);  // the crow-flies nearest is not the nearest by path
    }
  }

  void costFieldIsTheExploredG() {
    PlanningGrid grid(40, 30);
    GridPlanner astar(with(SearchAlgorithm::AStar));
    const auto a = astar.plan(grid, {2, 2, 0}, {{35, 20, 0}});
    QVERIFY(a.ok());
    QCOMPARE(a->costField.size(), grid.cellCount());
    QCOMPARE(a->costField[grid.indexOf({2, 2, 0})], 0.0);
    QVERIFY(std::abs(a->costField[grid.indexOf({35, 20, 0})] - a->cost) < 1e-12);
    QVERIFY(std::isinf(a->costField[grid.indexOf({39, 0, 0})]));  // far behind the start: never reached
    QVERIFY(a->planningMs >= 0.0);
    GridPlanner dijkstra(with(SearchAlgorithm::Dijkstra));
    const auto d = dijkstra.plan(grid, {2, 2, 0}, {{35, 20, 0}});
    QVERIFY(d.ok());
    QVERIFY(d->expandedCells > 3 * a->expandedCells);
    GridPlannerOptions noField;
    noField.keepCostField = false;
    GridPlanner lean(noField);
    QVERIFY(lean.plan(grid, {2, 2, 0}, {{35, 20, 0}})->costField.empty());
  }

  void tieBreaksKeepTheOptimumAndCrossProductFollowsTheLine() {
    // Both rules only order equal f, so A* and Dijkstra stay optimal with either. With
    // 8 neighbours A*'s f rarely ties; greedy search with Chebyshev ties all the time.
    PlanningGrid grid(80, 80);
    const GridCell start{5, 5, 0}, goal{70, 35, 0};
    const double lx = goal.x - start.x, ly = goal.y - start.y, len = std::hypot(lx, ly);
    auto worstDeviation = [&](const GridPlan &p) {
      double worst = 0;
      for (const GridCell &c : p.cells) worst = std::max(worst, std::abs((c.x - start.x) * ly - (c.y - start.y) * lx) / len);
      return worst;
    };
    for (SearchAlgorithm a : {SearchAlgorithm::AStar, SearchAlgorithm::Dijkstra, SearchAlgorithm::GreedyBestFirst}) {
      for (Heuristic h : {Heuristic::Chebyshev, Heuristic::Euclidean}) {
        GridPlanner lowest(with(a, h, TieBreak::LowestH)), cross(with(a, h, TieBreak::CrossProduct));
        const auto l = lowest.plan(grid, start, {goal}), c = cross.plan(grid, start, {goal});
        QVERIFY(l.ok() && c.ok());
        if (a != SearchAlgorithm::GreedyBestFirst) QVERIFY(std::abs(l->cost - c->cost) < 1e-9);
        if (a == SearchAlgorithm::GreedyBestFirst && h == Heuristic::Chebyshev) {
          // f = h = max(|Δx|, |Δy|) ties everywhere: here the rule shows.
          QVERIFY(worstDeviation(c.value()) <= 1.5);
          QVERIFY(worstDeviation(c.value()) < worstDeviation(l.value()));
        }
        qInfo("%s/%s: deviation from the line %.2f (lowest h) vs %.2f (cross product) cells; expanded %zu vs %zu", toString(a),
              toString(h), worstDeviation(l.value()), worstDeviation(c.value()), l->expandedCells, c->expandedCells);
      }
    }
  }

  void octileIsExactOnAnEmptyGridAndExpandsLeast() {
    // On an empty grid the octile distance is the path cost itself, so A* walks straight
    // to the goal; Euclidean and Chebyshev underestimate and expand more.
    for (const GridCell goal : {GridCell{37, 11, 0}, GridCell{3, 29, 0}, GridCell{20, 20, 0}}) {
      PlanningGrid grid(40, 30);
      GridPlanner octile(with(SearchAlgorithm::AStar, Heuristic::Octile)),
          chebyshev(with(SearchAlgorithm::AStar, Heuristic::Chebyshev));
      const auto o = octile.plan(grid, {1, 1, 0}, {goal}), e = chebyshev.plan(grid, {1, 1, 0}, {goal});
      QVERIFY(o.ok() && e.ok());
      const double dx = std::abs(goal.x - 1), dy = std::abs(goal.y - 1);
      QVERIFY(std::abs(o->cost - (std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy))) < 1e-9);
      QCOMPARE(o->expandedCells, o->cells.size());
      QVERIFY(o->expandedCells <= e->expandedCells);
    }
    // 3D: √3 steps first, then √2, then straight.
    PlanningGrid cube(12, 10, 8);
    GridPlanner octile(with(SearchAlgorithm::AStar, Heuristic::Octile));
    const auto r = octile.plan(cube, {0, 0, 0}, {{11, 6, 3}});
    QVERIFY(r.ok());
    QVERIFY(std::abs(r->cost - (3 * std::sqrt(3.0) + 3 * std::sqrt(2.0) + 5)) < 1e-9);
    QCOMPARE(r->expandedCells, r->cells.size());
  }

  void replansReuseTheBuffersWithoutStaleState() {
    // The generation stamps replace clearing: a second plan on another grid, and many
    // plans in a row, must see nothing of the earlier ones.
    std::mt19937 rng(77);
    GridPlanner planner(with(SearchAlgorithm::AStar, Heuristic::Octile));
    for (int trial = 0; trial < 30; ++trial) {
      const PlanningGrid grid = randomGrid(30 + trial % 3, 20, 1, 0.3, rng);
      const GridCell start = randomFreeCell(grid, rng), goal = randomFreeCell(grid, rng);
      const double reference = referenceCosts(grid, start)[grid.indexOf(goal)];
      const auto r = planner.plan(grid, start, {goal});
      QCOMPARE(r.ok(), std::isfinite(reference));
      if (r.ok()) QVERIFY(std::abs(r->cost - reference) < 1e-9);
    }
  }

  void threeDimensionalGridsUse26Neighbours() {
    PlanningGrid grid(10, 10, 10);
    GridPlanner planner;
    const auto r = planner.plan(grid, {0, 0, 0}, {{9, 9, 9}});
    QVERIFY(r.ok());
    QVERIFY(std::abs(r->cost - 9 * std::sqrt(3.0)) < 1e-9);
    QCOMPARE(r->cells.size(), std::size_t(10));
  }

  void errorsAreValuesWithAMessage() {
    PlanningGrid grid(10, 10);
    grid.setBlocked({5, 5, 0}, true);
    for (int i = 0; i < 10; ++i) grid.setBlocked({i, 8, 0}, true);  // row 9 is cut off
    GridPlanner p;
    QVERIFY(p.plan(grid, {5, 5, 0}, {{1, 1, 0}}).error().find("start (5, 5) lies in an obstacle") != std::string::npos);
    QVERIFY(p.plan(grid, {1, 1, 0}, {{2, 2, 0}, {5, 5, 0}}).error().find("goal 2 (5, 5) lies in an obstacle") !=
            std::string::npos);
    QVERIFY(p.plan(grid, {1, 1, 0}, {{12, 2, 0}}).error().find("outside the grid") != std::string::npos);
    QVERIFY(p.plan(grid, {1, 1, 0}, {}).error().find("no goal") != std::string::npos);
    QVERIFY(p.plan(grid, {1, 1, 0}, {{3, 9, 0}}).error().find("no path") != std::string::npos);
    QVERIFY(!p.plan(PlanningGrid(), {0, 0, 0}, {{0, 0, 0}}).ok());
    const auto same = p.plan(grid, {1, 1, 0}, {{1, 1, 0}});
    QVERIFY(same.ok());
    QCOMPARE(same->cost, 0.0);
  }

  void inflationKeepsThePathClearOfWalls() {
    // 10 × 6 m room at 10 cm cells, a wall across it with a 1.0 m and a 0.5 m doorway.
    OccupancyGrid map(100, 60, 0.1, 0.1, {0, 0}, CellState::Free);
    for (int r = 0; r < 60; ++r) {
      if ((r >= 10 && r < 20) || (r >= 40 && r < 45)) continue;
      map.set(50, r, CellState::Occupied);
    }
    for (int c = 0; c < 100; ++c) map.set(c, 0, CellState::Occupied), map.set(c, 59, CellState::Occupied);
    const double radius = 0.3;
    PlanningGridOptions gridOptions;
    gridOptions.robotRadiusMetres = radius;
    WorldPathPlanner planner(map, gridOptions);
    const auto path = planner.plan({2.0, 4.5}, {{8.0, 4.5}});
    QVERIFY2(path.ok(), path.error().c_str());
    QVERIFY(path->lengthMetres > 6.0);
    for (const WorldPoint &p : path->points) {
      for (std::size_t i = 0; i < map.cellCount(); ++i) {
        if (map.cells()[i] != CellState::Occupied) continue;
        const WorldPoint c = map.cellCentre(map.cellOfIndex(i));
        const double dx = std::max(std::abs(p.x - c.x) - 0.05, 0.0), dy = std::max(std::abs(p.y - c.y) - 0.05, 0.0);
        QVERIFY2(std::hypot(dx, dy) >= radius - 1e-9, qPrintable(QString("(%1, %2) too near a wall").arg(p.x).arg(p.y)));
      }
    }
    // It went through the wide door (rows 10–19), not the narrow one.
    bool wideDoor = false;
    for (const GridCell &c : path->plan.cells)
      if (c.x == 50) wideDoor = c.y >= 10 && c.y < 20;
    QVERIFY(wideDoor);
    // Without inflation the narrow door is the shorter way.
    WorldPathPlanner point(map);
    const auto direct = point.plan({2.0, 4.5}, {{8.0, 4.5}});
    QVERIFY(direct.ok());
    QVERIFY(direct->lengthMetres < path->lengthMetres);
  }

  void worldErrorsNameThePointInMetres() {
    OccupancyGrid map(20, 20, 0.1, 0.1, {0, 0}, CellState::Free);
    map.set(10, 10, CellState::Occupied);
    map.set(3, 3, CellState::Unknown);
    PlanningGridOptions o;
    o.robotRadiusMetres = 0.2;
    WorldPathPlanner planner(map, o);
    QVERIFY(planner.plan({1.05, 1.05}, {{0.5, 0.5}}).error().find("start (1.05, 1.05) m lies in an occupied cell") !=
            std::string::npos);
    QVERIFY(planner.plan({0.5, 0.5}, {{1.2, 1.05}}).error().find("goal (1.2, 1.05) m lies within the robot's radius (0.2 m)") !=
            std::string::npos);
    QVERIFY(planner.plan({0.5, 0.5}, {{0.35, 0.35}}).error().find("unknown cell") != std::string::npos);
    QVERIFY(planner.plan({0.5, 0.5}, {{5, 0.5}}).error().find("outside the map") != std::string::npos);
  }

  void tourCheckNamesTheFirstWaypointThatCannotBeDriven() {
    // Two rooms split by a closed wall at x = 5 m: the right room cannot be reached.
    OccupancyGrid map(100, 40, 0.1, 0.1, {0, 0}, CellState::Free);
    for (int r = 0; r < 40; ++r) map.set(50, r, CellState::Occupied);
    PlanningGridOptions o;
    o.robotRadiusMetres = 0.2;
    WorldPathPlanner planner(map, o);
    QVERIFY(!planner.checkTour(WorldPoint{1, 2}, {{2, 2}, {3, 1}, {4, 3}}));
    const auto off = planner.checkTour(WorldPoint{1, 2}, {{2, 2}, {12, 2}});
    QVERIFY(off);
    QCOMPARE(off->waypoint, std::size_t(1));
    QVERIFY2(off->reason.find("waypoint 2 (12, 2) m lies outside the map") != std::string::npos, off->reason.c_str());
    const auto wall = planner.checkTour(WorldPoint{1, 2}, {{5.02, 2}});
    QVERIFY(wall);
    QVERIFY2(wall->reason.find("occupied") != std::string::npos, wall->reason.c_str());
    const auto beyond = planner.checkTour(WorldPoint{1, 2}, {{2, 2}, {7, 2}});
    QVERIFY(beyond);
    QCOMPARE(beyond->waypoint, std::size_t(1));
    QVERIFY2(beyond->reason.find("cannot be reached from waypoint 1") != std::string::npos, beyond->reason.c_str());
    // A door in a second map: the far room is reachable, but not in a straight line through the wall.
    OccupancyGrid door(100, 40, 0.1, 0.1, {0, 0}, CellState::Free);
    for (int r = 0; r < 40; ++r)
      if (r < 30 || r >= 38) door.set(50, r, CellState::Occupied);
    WorldPathPlanner doorPlanner(door, o);
    const auto straight = doorPlanner.checkTour(WorldPoint{1, 1}, {{8, 1}});
    QVERIFY(straight);
    QVERIFY2(straight->reason.find("straight leg from the robot") != std::string::npos, straight->reason.c_str());
    QVERIFY(!doorPlanner.checkTour(WorldPoint{1, 1}, {{4, 3.4}, {6, 3.4}, {8, 1}}));  // through the doorway
    // Without a usable start (unknown, or the robot against the wall) the first leg is not
    // planned, but the point itself still is checked.
    QVERIFY(!planner.checkTour(std::nullopt, {{7, 2}}));
    QVERIFY(!planner.checkTour(WorldPoint{4.95, 2}, {{7, 2}}));
    QVERIFY(planner.checkTour(WorldPoint{4.95, 2}, {{7, 2}, {2, 2}}));
  }
};

QTEST_GUILESS_MAIN(TestGridPlanner)
#include "test_grid_planner.moc"
