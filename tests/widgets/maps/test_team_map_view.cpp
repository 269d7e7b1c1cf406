// The Map tab's view drawing the online grid's frontiers (offscreen): the frontier cells of a
// grid half seen, found by maps::findFrontiers, are drawn magenta where the seen free space
// meets the unseen, the legend names them, and hiding the layer takes them away.
#include "widgets/maps/team_map_view.h"

#include "maps/online_grid.h"

#include <QApplication>
#include <QImage>
#include <QTest>

using namespace cairn;
using namespace cairn::widgets;

namespace {

// 4 m × 4 m at 10 cm: the left half seen free, the right half unseen.
maps::OccupancyGrid halfSeen() {
  maps::OccupancyGrid grid(40, 40, 0.1, 0.1, {0.0, 0.0}, maps::CellState::Unknown);
  for (int row = 0; row < 40; ++row)
    for (int col = 0; col < 20; ++col) grid.set(col, row, maps::CellState::Free);
  return grid;
}

bool magenta(QRgb c) { return qRed(c) > 180 && qGreen(c) < 90 && qBlue(c) > 150; }

}  // namespace

class TestTeamMapView : public QObject {
  Q_OBJECT
 private slots:
  void frontiersAreDrawnWhereSeenFreeMeetsUnseen() {
    TeamMapView view;
    view.resize(400, 400);
    view.show();
    const maps::OccupancyGrid grid = halfSeen();
    view.setGrid(grid);
    view.setOnlineGrid(grid);
    const std::vector<maps::FrontierRegion> frontiers = maps::findFrontiers(grid, 5);
    QCOMPARE(frontiers.size(), std::size_t(1));  // column 19, all 40 rows
    QCOMPARE(frontiers.front().size(), std::size_t(40));
    view.setFrontiers(frontiers);
    QCOMPARE(view.frontierCount(), std::size_t(1));
    view.fitAll();
    view.setLayerVisible(MapLayer::Legend, false);  // the legend box would cover the grid's corner
    QVERIFY(view.refresh());
    // A frontier cell's centre (column 19) and a free cell's (column 10), away from the goal ring.
    const QPoint onFrontier = view.worldToWidget(QPointF(1.95, 0.55)).toPoint();
    const QPoint inside = view.worldToWidget(QPointF(1.05, 0.55)).toPoint();
    QImage shot = view.grab().toImage();
    QVERIFY2(magenta(shot.pixel(onFrontier)), qPrintable(QColor(shot.pixel(onFrontier)).name()));
    QVERIFY(!magenta(shot.pixel(inside)));
    view.setLayerVisible(MapLayer::Legend, true);
    QVERIFY(view.legendEntries().contains(QStringLiteral("frontier: seen free beside unseen; ring = its goal")));

    view.setLayerVisible(MapLayer::Frontiers, false);
    view.setLayerVisible(MapLayer::Legend, false);
    view.refresh();
    shot = view.grab().toImage();
    QVERIFY(!magenta(shot.pixel(onFrontier)));
    QVERIFY(!view.legendEntries().contains(QStringLiteral("frontier: seen free beside unseen; ring = its goal")));
  }

  // A grid of another size drops the frontiers of the old one (their cells are elsewhere).
  void anotherGridDropsTheOldFrontiers() {
    TeamMapView view;
    const maps::OccupancyGrid grid = halfSeen();
    view.setOnlineGrid(grid);
    view.setFrontiers(maps::findFrontiers(grid, 5));
    QCOMPARE(view.frontierCount(), std::size_t(1));
    view.setOnlineGrid(maps::OccupancyGrid(10, 10, 0.1, 0.1, {0.0, 0.0}, maps::CellState::Unknown));
    QCOMPARE(view.frontierCount(), std::size_t(0));
    view.setFrontiers({});  // and an empty grid takes none
    QCOMPARE(view.frontierCount(), std::size_t(0));
  }
};

QTEST_MAIN(TestTeamMapView)
#include "test_team_map_view.moc"
