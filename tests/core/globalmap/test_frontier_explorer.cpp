// The frontier explorer (issue 17, "explore area"): frontiers and their targets on small
// hand-made grids (a corridor, a room with a door and a gap narrower than the robot, a
// fully explored room, a frontier behind a wall), both assignment methods with two robots,
// the market's spreading, the hysteresis on a kept goal, bad input, and a short
// exploration of the office world in the simulator (explore_sim).
#include "core/globalmap/explore_sim.h"
#include "globalmap/frontier_explorer.h"
#include "maps/world_path_planner.h"

#include <QtTest>

using namespace cairn;
using namespace cairn::globalmap;
using maps::CellState;
using maps::OccupancyGrid;
using maps::WorldPoint;

namespace {

constexpr double kCell = 0.1;

/// Cells [c0, c1] × [r0, r1] set to s.
void rect(OccupancyGrid &g, int c0, int r0, int c1, int r1, CellState s) {
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) g.set(c, r, s);
}

WorldPoint at(int col, int row) { return {(col + 0.5) * kCell, (row + 0.5) * kCell}; }

/// A corridor of 12 free rows between two walls, known in
/// columns knownFrom … knownTo; the rest unknown (knownFrom 1: walled at the west end).
OccupancyGrid corridor(int cols, int knownFrom, int knownTo) {
  OccupancyGrid g(cols, 14, kCell, kCell);
  rect(g, 0, 0, cols - 1, 0, CellState::Occupied);
  rect(g, 0, 13, cols - 1, 13, CellState::Occupied);
  rect(g, knownFrom, 1, knownTo, 12, CellState::Free);
  if (knownFrom == 1) rect(g, 0, 1, 0, 12, CellState::Occupied);
  return g;
}

AreaBox whole(const OccupancyGrid &g) { return {g.origin(), {g.cols() * g.cellWidth(), g.rows() * g.cellHeight()}}; }

/// Every assigned tour can be driven on the grid the robot was planned on.
void verifyTours(const OccupancyGrid &g, const std::vector<ExplorerRobot> &robots, const ExplorationPlan &plan,
                 double radius = ExplorerOptions{}.robotRadius) {
  maps::WorldPathPlanner planner(g, {radius, false});
  for (std::size_t i = 0; i < plan.robots.size(); ++i) {
    const RobotAssignment &a = plan.robots[i];
    if (!a.goal) continue;
    QVERIFY(!a.tour.empty());
    QCOMPARE(a.tour.back(), *a.goal);
    const auto problem = planner.checkTour(robots[i].position, a.tour);
    QVERIFY2(!problem, problem ? problem->reason.c_str() : "");
  }
}

}  // namespace

class TestFrontierExplorer : public QObject {
  Q_OBJECT

 private slots:
  void corridorHasOneFrontierAtItsOpenEnd() {
    const OccupancyGrid g = corridor(60, 1, 30);
    FrontierExplorer ex;
    const std::vector<ExplorerRobot> robots{{1, at(5, 6), std::nullopt}};
    const auto plan = ex.plan(g, whole(g), robots);
    QVERIFY2(plan.ok(), plan.error().c_str());
    QCOMPARE(plan->frontiers.size(), std::size_t(1));
    const Frontier &f = plan->frontiers[0];
    QCOMPARE(f.cells.size(), std::size_t(12));  // column 30, the corridor's width
    for (const auto &c : f.cells) QCOMPARE(c.col, 30);
    QVERIFY(f.target && f.reachable);
    // The target stands clear of the unknown (from x = 3.1 m) by the robot's radius, and near the frontier.
    const double unknownFrom = 31 * kCell;
    QVERIFY2(f.target->x <= unknownFrom - 0.2 && f.target->x > unknownFrom - 0.6, qPrintable(QString::number(f.target->x)));
    QVERIFY(!plan->done);
    QVERIFY(plan->robots[0].goal);
    QCOMPARE(*plan->robots[0].goal, *f.target);
    // A straight corridor is one straight leg.
    QCOMPARE(plan->robots[0].tour.size(), std::size_t(1));
    QVERIFY(std::abs(plan->robots[0].pathMetres - (f.target->x - at(5, 6).x)) < 0.3);
    verifyTours(g, robots, plan.value());
  }

  void roomDoorIsAFrontierAndANarrowGapIsNot() {
    // A 3 m room (walls 1 cell thick); an 8-cell door in the east wall and a 2-cell gap in
    // the north wall, unknown beyond both.
    OccupancyGrid g(50, 50, kCell, kCell);
    rect(g, 0, 0, 31, 31, CellState::Occupied);
    rect(g, 1, 1, 30, 30, CellState::Free);
    rect(g, 31, 10, 31, 17, CellState::Free);  // the door
    rect(g, 10, 31, 11, 31, CellState::Free);  // the gap
    FrontierExplorer ex;
    const std::vector<ExplorerRobot> robots{{1, at(8, 8), std::nullopt}};
    const auto plan = ex.plan(g, whole(g), robots);
    QVERIFY2(plan.ok(), plan.error().c_str());
    QCOMPARE(plan->frontiers.size(), std::size_t(1));
    QCOMPARE(plan->narrowFrontiers, std::size_t(1));
    const Frontier &f = plan->frontiers[0];
    for (const auto &c : f.cells) QCOMPARE(c.col, 31);
    QVERIFY(f.reachable);
    QVERIFY(plan->robots[0].goal);
    QVERIFY(plan->robots[0].goal->x < 31 * kCell);  // inside the room, before the door
    verifyTours(g, robots, plan.value());
  }

  void fullyExploredMapIsDone() {
    OccupancyGrid g(30, 30, kCell, kCell);
    rect(g, 0, 0, 29, 29, CellState::Occupied);
    rect(g, 1, 1, 28, 28, CellState::Free);
    FrontierExplorer ex;
    const auto plan = ex.plan(g, whole(g), {{1, at(10, 10), std::nullopt}, {2, at(20, 20), WorldPoint{1.0, 1.0}}});
    QVERIFY2(plan.ok(), plan.error().c_str());
    QVERIFY(plan->done);
    QVERIFY2(plan->doneReason.find("no frontier left") != std::string::npos, plan->doneReason.c_str());
    for (const RobotAssignment &a : plan->robots) QVERIFY(!a.goal);
    // The previous goal is dropped with its reason.
    QVERIFY2(plan->robots[1].reason.find("no longer at a frontier") != std::string::npos, plan->robots[1].reason.c_str());
  }

  void frontierBehindAWallIsNotAssigned() {
    // Room A (known, closed) and room B beyond a full wall, half unknown; the robot in A.
    OccupancyGrid g(60, 30, kCell, kCell);
    rect(g, 0, 0, 59, 29, CellState::Occupied);
    rect(g, 1, 1, 28, 28, CellState::Free);
    rect(g, 30, 1, 44, 28, CellState::Free);  // room B's known half; 45…58 unknown
    rect(g, 45, 1, 58, 28, CellState::Unknown);
    FrontierExplorer ex;
    const auto plan = ex.plan(g, whole(g), {{1, at(10, 10), std::nullopt}});
    QVERIFY2(plan.ok(), plan.error().c_str());
    QCOMPARE(plan->frontiers.size(), std::size_t(1));
    QVERIFY(plan->frontiers[0].target);
    QVERIFY(!plan->frontiers[0].reachable);
    QVERIFY(!plan->robots[0].goal);
    QVERIFY(plan->done);
    QVERIFY2(plan->doneReason.find("none reachable") != std::string::npos, plan->doneReason.c_str());
    // Only the area matters: an area around room A alone has no frontier at all.
    const auto inA = ex.plan(g, {{0, 0}, {2.9, 3.0}}, {{1, at(10, 10), std::nullopt}});
    QVERIFY(inA.ok() && inA->done && inA->frontiers.empty());
  }

  void targetIsNotBehindTheWallItsFrontierLiesAgainst() {
    // A corridor (rows 1…12) under a 1-cell wall (row 13); beyond it one known row (14)
    // of a room, unknown above. The frontier (row 14) is 0.4 m from clear corridor cells,
    // but those lie behind the wall: no target, so nothing is assigned.
    OccupancyGrid g(50, 30, kCell, kCell);
    rect(g, 0, 0, 49, 0, CellState::Occupied);
    rect(g, 0, 1, 49, 12, CellState::Free);
    rect(g, 0, 13, 49, 13, CellState::Occupied);
    rect(g, 0, 14, 49, 14, CellState::Free);
    FrontierExplorer ex;
    const auto plan = ex.plan(g, whole(g), {{1, at(25, 6), std::nullopt}});
    QVERIFY2(plan.ok(), plan.error().c_str());
    QCOMPARE(plan->frontiers.size(), std::size_t(1));
    QVERIFY(!plan->frontiers[0].target);
    QVERIFY(!plan->robots[0].goal);
    QVERIFY(plan->done);
    QVERIFY2(plan->doneReason.find("1 with no clear cell") != std::string::npos, plan->doneReason.c_str());
  }

  void twoRobotsTakeTwoFrontiers_data() {
    QTest::addColumn<int>("method");
    QTest::newRow("nearest-frontier") << int(AssignmentMethod::NearestFrontier);
    QTest::newRow("market") << int(AssignmentMethod::Market);
  }
  void twoRobotsTakeTwoFrontiers() {
    QFETCH(int, method);
    // Open at both ends; both robots nearer the west end.
    const OccupancyGrid g = corridor(100, 10, 89);
    ExplorerOptions o;
    o.method = AssignmentMethod(method);
    FrontierExplorer ex(o);
    const std::vector<ExplorerRobot> robots{{1, at(30, 6), std::nullopt}, {2, at(35, 6), std::nullopt}};
    const auto plan = ex.plan(g, whole(g), robots);
    QVERIFY2(plan.ok(), plan.error().c_str());
    QCOMPARE(plan->frontiers.size(), std::size_t(2));
    const auto &a = plan->robots;
    QVERIFY(a[0].goal && a[1].goal && a[0].frontier && a[1].frontier);
    QVERIFY(*a[0].frontier != *a[1].frontier);
    // The lowest total: robot 1 (the western one) west, robot 2 east.
    QVERIFY(a[0].goal->x < 3.0 && a[1].goal->x > 6.0);
    verifyTours(g, robots, plan.value());
  }

  void marketSpreadsRobotsOverDistantFrontiers() {
    // A 4 m room: two doors 1.2 m apart in the west wall, one in the east wall; two robots
    // west of the middle. Nearest-frontier sends both west; the market discounts the second
    // west door (near the first one sold) and sends one robot east.
    OccupancyGrid g(80, 60, kCell, kCell);
    rect(g, 10, 5, 51, 46, CellState::Occupied);
    rect(g, 11, 6, 50, 45, CellState::Free);
    rect(g, 10, 14, 10, 21, CellState::Free);  // west door 1
    rect(g, 10, 30, 10, 37, CellState::Free);  // west door 2
    rect(g, 51, 22, 51, 29, CellState::Free);  // east door
    const std::vector<ExplorerRobot> robots{{1, at(22, 18), std::nullopt}, {2, at(28, 33), std::nullopt}};
    ExplorerOptions o;
    o.method = AssignmentMethod::NearestFrontier;
    const auto nearest = FrontierExplorer(o).plan(g, whole(g), robots);
    QVERIFY2(nearest.ok(), nearest.error().c_str());
    QCOMPARE(nearest->frontiers.size(), std::size_t(3));
    QVERIFY(nearest->robots[0].goal->x < 2.0 && nearest->robots[1].goal->x < 2.0);
    o.method = AssignmentMethod::Market;
    const auto market = FrontierExplorer(o).plan(g, whole(g), robots);
    QVERIFY2(market.ok(), market.error().c_str());
    const double x0 = market->robots[0].goal->x, x1 = market->robots[1].goal->x;
    QVERIFY2(std::min(x0, x1) < 2.0 && std::max(x0, x1) > 4.0, qPrintable(QStringLiteral("%1 %2").arg(x0).arg(x1)));
    verifyTours(g, robots, market.value());
  }

  void hysteresisKeepsAGoalUnlessClearlyBetter() {
    // Open at both ends; the robot 1 m nearer the west frontier, driving east.
    const OccupancyGrid g = corridor(100, 10, 89);
    ExplorerOptions o;
    o.method = AssignmentMethod::NearestFrontier;
    const WorldPoint pos = at(45, 6);
    const auto first = FrontierExplorer(o).plan(g, whole(g), {{1, pos, std::nullopt}});
    QVERIFY(first.ok() && first->robots[0].goal);
    QVERIFY(first->robots[0].goal->x < 3.0);  // free choice: west
    const WorldPoint east = *std::find_if(first->frontiers.begin(), first->frontiers.end(), [](const Frontier &f) {
                               return f.target->x > 6.0;
                             })->target;
    // Driving east with a margin of 2 m: kept (west is only ~1 m nearer).
    o.switchMargin = 2.0;
    const auto kept = FrontierExplorer(o).plan(g, whole(g), {{1, pos, east}});
    QVERIFY(kept.ok() && kept->robots[0].goal);
    QVERIFY(kept->robots[0].kept);
    QCOMPARE(*kept->robots[0].goal, east);
    // Without the margin it switches to the nearer one.
    o.switchMargin = 0.0;
    const auto switched = FrontierExplorer(o).plan(g, whole(g), {{1, pos, east}});
    QVERIFY(switched.ok() && switched->robots[0].goal);
    QVERIFY(!switched->robots[0].kept);
    QVERIFY(switched->robots[0].goal->x < 3.0);
    // A goal reached is not kept, whatever the margin.
    o.switchMargin = 100.0;
    const auto reached = FrontierExplorer(o).plan(g, whole(g), {{1, east, east}});
    QVERIFY(reached.ok() && reached->robots[0].goal);
    QVERIFY(!reached->robots[0].kept);
    QVERIFY2(reached->robots[0].reason.find("reached") != std::string::npos, reached->robots[0].reason.c_str());
  }

  void badInputIsRefusedWithAReason() {
    FrontierExplorer ex;
    const OccupancyGrid g = corridor(60, 1, 30);
    auto expectError = [](const maps::MapResult<ExplorationPlan> &r, const char *needle) {
      QVERIFY(!r.ok());
      QVERIFY2(r.error().find(needle) != std::string::npos, r.error().c_str());
    };
    expectError(ex.plan(OccupancyGrid(), {{0, 0}, {1, 1}}, {{1, {0.5, 0.5}, std::nullopt}}), "empty");
    expectError(ex.plan(g, whole(g), {}), "no robot");
    expectError(ex.plan(g, whole(g), {{7, {20.0, 0.5}, std::nullopt}}), "robot 7");
    expectError(ex.plan(g, whole(g), {{7, {20.0, 0.5}, std::nullopt}}), "off the grid");
    expectError(ex.plan(g, {{10, 10}, {12, 12}}, {{1, at(5, 6), std::nullopt}}), "off the grid");
    expectError(ex.plan(g, {{2, 2}, {1, 1}}, {{1, at(5, 6), std::nullopt}}), "empty");
    expectError(ex.plan(g, whole(g), {{1, at(5, 6), std::nullopt}, {1, at(6, 6), std::nullopt}}), "twice");
    ExplorerOptions bad;
    bad.robotRadius = 0.0;
    expectError(FrontierExplorer(bad).plan(g, whole(g), {{1, at(5, 6), std::nullopt}}), "radius");
    // A robot in the unknown, far from any free cell, gets no goal and says why; the other
    // is still planned.
    const auto plan = ex.plan(g, whole(g), {{1, at(50, 6), std::nullopt}, {2, at(5, 6), std::nullopt}});
    QVERIFY2(plan.ok(), plan.error().c_str());
    QVERIFY(!plan->robots[0].goal);
    QVERIFY2(plan->robots[0].reason.find("unknown") != std::string::npos, plan->robots[0].reason.c_str());
    QVERIFY(plan->robots[1].goal);
  }

  void officeIsExploredInTheSimulator() {
    explore_sim::Options o;
    o.linesPath = CAIRN_SOURCE_DIR "/resources/maps/office_lines.xml";
    const auto starts = explore_sim::scenarioStarts({CAIRN_SOURCE_DIR "/resources/scenarios/thesis-office.json"});
    QVERIFY2(starts.ok(), starts.error().c_str());
    QCOMPARE(starts->size(), std::size_t(2));
    o.robots = starts.value();
    o.maxTime = 400.0;
    o.seed = 1;
    const auto r = explore_sim::run(o);
    QVERIFY2(r.ok(), r.error().c_str());
    qInfo("office, 2 robots: %.0f %% at %.0f s (90 %% at %.0f s), %s; %zu plans, %.1f ms mean, %.1f s wall",
          100 * r->finalShare(), r->endTime, r->timeTo(0.9), r->done ? r->doneReason.c_str() : "not done", r->plans,
          r->planMsMean, r->wallSeconds);
    QVERIFY(r->reachableCells > 1000);
    QVERIFY2(r->timeTo(0.9) >= 0.0, qPrintable(QStringLiteral("%1 % after %2 s").arg(100 * r->finalShare()).arg(r->endTime)));
    // The share grows: more seen at the end than after the first seconds.
    QVERIFY(r->share.size() > 10 && r->share[2].second < r->finalShare());
  }
};

QTEST_GUILESS_MAIN(TestFrontierExplorer)
#include "test_frontier_explorer.moc"
