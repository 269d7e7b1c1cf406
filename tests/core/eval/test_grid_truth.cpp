// The true grid of a wall world (eval/grid_truth.h), what an online grid is judged against:
// a closed room with a door into a second room and a third room no robot can reach.
#include "eval/grid_truth.h"

#include <QtTest>

using namespace cairn;
using maps::CellState;

namespace {
// Two rooms 0–4 × 0–2 and 4–6 × 0–2 joined by a door at y 0.8–1.2 in the wall x = 4, and a
// closed room 8–10 × 0–2 beside them.
eval::WallList rooms() {
  using V = Eigen::Vector2d;
  return {{V(0, 0), V(6, 0)},   {V(6, 0), V(6, 2)},  {V(6, 2), V(0, 2)},   {V(0, 2), V(0, 0)},  {V(4, 0), V(4, 0.8)},
          {V(4, 1.2), V(4, 2)}, {V(8, 0), V(10, 0)}, {V(10, 0), V(10, 2)}, {V(10, 2), V(8, 2)}, {V(8, 2), V(8, 0)}};
}
}  // namespace

class TestGridTruth : public QObject {
  Q_OBJECT
 private slots:
  void wallsOccupiedReachableFreeRestUnknown() {
    const auto [min, max] = eval::boundsOfWalls(rooms(), 0.5);
    QCOMPARE(min.x, -0.5);
    QCOMPARE(max.x, 10.5);
    const maps::OccupancyGrid g = eval::trueGridOfWalls(rooms(), {Eigen::Vector2d(1, 1)}, 0.1, min, max);
    QCOMPARE(g.cols(), 110);
    QCOMPARE(g.rows(), 30);
    auto at = [&](double x, double y) { return g.at(*g.cellAt({x, y})); };
    QCOMPARE(at(1.0, 1.0), CellState::Free);
    QCOMPARE(at(5.0, 1.0), CellState::Free);      // through the door
    QCOMPARE(at(4.02, 1.0), CellState::Free);     // the door itself
    QCOMPARE(at(9.0, 1.0), CellState::Unknown);   // the closed room: nobody gets there
    QCOMPARE(at(-0.3, 1.0), CellState::Unknown);  // outside
    QCOMPARE(at(4.0, 0.4), CellState::Occupied);
    // A wall on a cell boundary (x = 4.0 between cells 44 and 45) marks both cells beside it.
    QCOMPARE(at(3.95, 0.4), CellState::Occupied);
    QCOMPARE(at(4.05, 0.4), CellState::Occupied);
    QCOMPARE(at(3.85, 0.4), CellState::Free);
    QCOMPARE(at(9.0, 0.0), CellState::Occupied);  // walls count even where nobody goes
  }

  void aStartOnAWallOrOffTheGridFillsNothing() {
    const auto [min, max] = eval::boundsOfWalls(rooms(), 0.5);
    const maps::OccupancyGrid g = eval::trueGridOfWalls(rooms(), {Eigen::Vector2d(0, 1), Eigen::Vector2d(50, 50)}, 0.1, min, max);
    QCOMPARE(g.count(CellState::Free), std::size_t{0});
    QVERIFY(g.count(CellState::Occupied) > 0);
  }
};

QTEST_APPLESS_MAIN(TestGridTruth)
#include "test_grid_truth.moc"
