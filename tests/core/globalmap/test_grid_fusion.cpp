// The center's fused grid (grid_fusion.h): coordinators' grids placed by rotations and
// shifts land where their cells are, walls win over free space, and sizes are bounded.
#include "globalmap/grid_fusion.h"

#include <QTest>

#include <cmath>

using namespace cairn;
using namespace cairn::globalmap;
using maps::CellState;

class TestGridFusion : public QObject {
  Q_OBJECT
 private slots:
  void aRotatedGridLandsWhereItsCellsAre() {
    // 2 × 1 m free, with an occupied cell at its local (1.55, 0.55).
    maps::OccupancyGrid g(20, 10, 0.1, 0.1, {0.0, 0.0}, CellState::Free);
    g.set(15, 5, CellState::Occupied);
    const Eigen::Vector3d pose(3.0, -1.0, M_PI / 2);  // turned a quarter left, moved
    const auto fused = fuseGrids({{&g, pose}}, 0.1);
    QVERIFY2(fused.ok(), fused.error().c_str());
    // Local (x, y) goes to (3 − y, −1 + x).
    const auto wall = fused->cellAt({3.0 - 0.55, -1.0 + 1.55});
    QVERIFY(wall);
    QCOMPARE(int(fused->at(*wall)), int(CellState::Occupied));
    QCOMPARE(int(fused->at(*fused->cellAt({3.0 - 0.5, -1.0 + 0.3}))), int(CellState::Free));
    QVERIFY(!fused->cellAt({3.5, 0.0}) || fused->at(*fused->cellAt({3.5, 0.0})) == CellState::Unknown);  // right of x = 3
    QCOMPARE(fused->count(CellState::Occupied), std::size_t{1});
    // A quarter turn of a 0.1 m grid onto a 0.1 m grid: every cell lands once.
    QCOMPARE(fused->count(CellState::Free), std::size_t{199});
  }

  void wallsWinOverFreeAndFreeOverUnknown() {
    maps::OccupancyGrid a(10, 10, 0.1, 0.1, {0.0, 0.0}, CellState::Free);
    maps::OccupancyGrid b(10, 10, 0.1, 0.1, {0.0, 0.0}, CellState::Unknown);
    b.set(4, 4, CellState::Occupied);
    const auto fused = fuseGrids({{&a, Eigen::Vector3d::Zero()}, {&b, Eigen::Vector3d::Zero()}}, 0.1);
    QVERIFY(fused.ok());
    QCOMPARE(fused->count(CellState::Occupied), std::size_t{1});
    QCOMPARE(fused->count(CellState::Free), std::size_t{99});
    QCOMPARE(fused->count(CellState::Unknown), std::size_t{0});
  }

  void refusesWhatCannotBeFused() {
    maps::OccupancyGrid g(10, 10, 0.1, 0.1);
    QVERIFY(!fuseGrids({}, 0.1).ok());
    QVERIFY(!fuseGrids({{&g, Eigen::Vector3d::Zero()}}, 0.0).ok());
    maps::OccupancyGrid far(1, 1, 0.1, 0.1, {1e5, 1e5});
    const auto big = fuseGrids({{&g, Eigen::Vector3d::Zero()}, {&far, Eigen::Vector3d::Zero()}}, 0.1);
    QVERIFY(!big.ok());
    QVERIFY(big.error().find("cells") != std::string::npos);
  }
};

QTEST_GUILESS_MAIN(TestGridFusion)
#include "test_grid_fusion.moc"
