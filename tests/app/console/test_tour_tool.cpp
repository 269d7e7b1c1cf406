// Tours per robot, placed on the 2D Map (issue 21): two robots on a real serial link (a
// pseudo-terminal), the Map tab's tour tool clicked, dragged and right-clicked, waypoints
// off the map or in a wall refused with the reason, typed off-map numbers refused at Send,
// and robot 1 never sent robot 2's draft — checked in the Waypoints packets on the wire.
#include "console/console_options.h"
#include "console/main_window.h"
#include "console/map_tabs.h"

#include "protocol/layout_loader.h"
#include "widgets/maps/team_map_view.h"
#include "widgets/robot_list_widget.h"
#include "widgets/waypoint_list_widget.h"

#include "support/fake_robot_pty.h"
#include "support/report_builder.h"
#include "support/screenshots.h"

#include <QAction>
#include <QPushButton>
#include <QTabWidget>
#include <QTest>

#include <cmath>

using namespace cairn;
using namespace cairn::console;

namespace {
// Read once the application exists (the layout is a Qt resource).
const ProtocolLayoutPtr &robotLayout() {
  static const ProtocolLayoutPtr layout = builtinRobotLayout();
  return layout;
}

std::vector<uint8_t> frameOf(uint8_t robot, const char *name, const FieldInputs &inputs) {
  return buildFrame(testing::reportPacket(robotLayout(), robot, name, inputs));
}

FieldInputs odometry(double x, double y, double theta) {
  return {{"time", {1.0}}, {"x", {x}}, {"y", {y}}, {"theta", {theta}}, {"v", {0}}, {"w", {0}}, {"left_ticks", {0}}, {"right_ticks", {0}}};
}

/// The Waypoints commands the console sent to `robot` so far: each one's waypoint count.
QList<int> waypointUploads(testing::FakeRobotPty &pty, uint8_t robot) {
  pty.pollCommands();
  const PacketLayout *waypoints = robotLayout()->findByName("Waypoints");
  QList<int> counts;
  for (const Packet &p : pty.commands()) {
    if (p.dst != robot || p.type != waypoints->type) continue;
    const DecodedPayload d = decodePayload(*waypoints, p.payload());
    counts << (d.ok() ? int(d.value("count")) : -1);
  }
  return counts;
}

void click(widgets::TeamMapView *map, QPointF world, Qt::MouseButton button = Qt::LeftButton) {
  QTest::mouseClick(map, button, Qt::NoModifier, map->worldToWidget(world).toPoint());
}
}  // namespace

class TestTourTool : public QObject {
  Q_OBJECT
 private slots:
  void toursArePlacedCheckedAndKeptPerRobot();
};

void TestTourTool::toursArePlacedCheckedAndKeptPerRobot() {
  testing::FakeRobotPty pty;
  QVERIFY2(pty.isOpen(), qPrintable(pty.error()));
  ConsoleOptions options;
  options.simulate = false;
  options.linkUris = {QStringLiteral("serial:%1@57600").arg(pty.slavePath())};
  MainWindow window(options);
  window.resize(1400, 900);
  window.show();
  window.start();
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  QTRY_VERIFY_WITH_TIMEOUT(window.links().first()->state() == LinkState::Up, 5000);
  // Two robots in the office's east-west corridor (y 5…7 m).
  for (uint8_t robot : {1, 2}) QVERIFY(pty.write(frameOf(robot, "BootUp", testing::bootUp(1))));
  QVERIFY(pty.write(frameOf(1, "DeadReckoningData", odometry(2.0, 6.0, 0.0))));
  QVERIFY(pty.write(frameOf(2, "DeadReckoningData", odometry(3.0, 6.5, 0.0))));
  QTRY_COMPARE_WITH_TIMEOUT(window.robotList()->rowCount(), 2, 5000);
  QTRY_VERIFY_WITH_TIMEOUT(window.mapTabs()->latestPose(2).has_value(), 3000);

  QVERIFY(window.showTab(QStringLiteral("map")));
  MapTabs *tabs = window.mapTabs();
  QVERIFY(!tabs->worldIsTeams());  // the built-in office is a backdrop until the operator opens the team's world
  QVERIFY(tabs->loadWorld(MapTabs::defaultWorldPath()));
  QVERIFY(tabs->worldIsTeams());
  widgets::TeamMapView *map = tabs->teamMap();
  widgets::WaypointListWidget *waypoints = window.waypoints();
  map->fitAll();
  QAction *tool = window.findChild<QAction *>(QStringLiteral("mapTourTool"));
  QVERIFY(tool);
  tool->setChecked(true);

  window.robotList()->selectRobot(2);
  QTRY_COMPARE(waypoints->robot(), 2);
  QVERIFY2(tabs->tourMessage().contains(QStringLiteral("robot 2 in the map frame")), qPrintable(tabs->tourMessage()));
  click(map, {6.0, 6.0});
  click(map, {9.0, 6.0});
  QCOMPARE(waypoints->waypoints().size(), qsizetype(2));
  QCOMPARE(map->draft(2).size(), qsizetype(2));  // drawn on the map as it is drafted
  QVERIFY(std::abs(waypoints->waypoints()[1].x - 9.0) < 0.05);

  // Off the map: refused, with the reason on the Map tab; the draft is unchanged.
  click(map, {1.5, -1.0});
  QCOMPARE(waypoints->waypoints().size(), qsizetype(2));
  QVERIFY2(tabs->tourMessage().contains(QStringLiteral("outside the map")), qPrintable(tabs->tourMessage()));
  // In a wall: the first occupied cell north of the corridor at x = 6 m.
  const maps::OccupancyGrid &world = tabs->world();
  std::optional<maps::WorldPoint> wall;
  for (double y = 6.0; y < 12.0 && !wall; y += 0.05)
    if (const auto cell = world.cellAt({6.0, y}); cell && world.at(*cell) == maps::CellState::Occupied) wall = world.cellCentre(*cell);
  QVERIFY2(wall.has_value(), "no wall north of the corridor in office.xml");
  click(map, {wall->x, wall->y});
  QCOMPARE(waypoints->waypoints().size(), qsizetype(2));
  QVERIFY2(tabs->tourMessage().contains(QStringLiteral("occupied")) || tabs->tourMessage().contains(QStringLiteral("radius")),
           qPrintable(tabs->tourMessage()));

  // Drag waypoint 2 along the corridor; right-click deletes waypoint 1.
  const QPoint from = map->worldToWidget({9.0, 6.0}).toPoint(), to = map->worldToWidget({11.0, 6.0}).toPoint();
  QTest::mousePress(map, Qt::LeftButton, Qt::NoModifier, from);
  QMouseEvent move(QEvent::MouseMove, QPointF(to), map->mapToGlobal(QPointF(to)), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
  QCoreApplication::sendEvent(map, &move);
  QTest::mouseRelease(map, Qt::LeftButton, Qt::NoModifier, to);
  QCOMPARE(waypoints->waypoints().size(), qsizetype(2));
  QVERIFY2(std::abs(waypoints->waypoints()[1].x - 11.0) < 0.05, qPrintable(QString::number(waypoints->waypoints()[1].x)));
  click(map, {6.0, 6.0}, Qt::RightButton);
  QCOMPARE(waypoints->waypoints().size(), qsizetype(1));
  click(map, {14.0, 6.0});
  QCOMPARE(waypoints->waypoints().size(), qsizetype(2));

  // Robot 1 has a draft of its own: selecting it shows an empty list, and its one clicked
  // waypoint is all it is sent.
  window.robotList()->selectRobot(1);
  QTRY_COMPARE(waypoints->robot(), 1);
  QVERIFY(waypoints->waypoints().isEmpty());
  click(map, {4.0, 5.8});
  QCOMPARE(waypoints->waypoints().size(), qsizetype(1));
  QVERIFY(window.showTab(QStringLiteral("waypoints")));
  QTest::mouseClick(waypoints->findChild<QPushButton *>(QStringLiteral("waypointSend")), Qt::LeftButton);
  QTRY_COMPARE_WITH_TIMEOUT(waypointUploads(pty, 1), QList<int>{1}, 3000);
  QVERIFY(waypointUploads(pty, 2).isEmpty());

  // Typed numbers outside the building are refused at Send, and nothing goes out.
  waypoints->setWaypoints({{1.5, -1.0, 0.0}, {3.0, -1.0, 0.0}});
  QTest::mouseClick(waypoints->findChild<QPushButton *>(QStringLiteral("waypointSend")), Qt::LeftButton);
  QVERIFY2(waypoints->statusText().contains(QStringLiteral("tour not sent: waypoint 1 (1.5, -1) m lies outside the map")),
           qPrintable(waypoints->statusText()));
  QTest::qWait(300);
  QCOMPARE(waypointUploads(pty, 1), QList<int>{1});
  waypoints->setWaypoints({{4.0, 5.8, 0.0}});

  // Robot 2's draft is still its own; sent, it is drawn solid beside robot 1's.
  window.robotList()->selectRobot(2);
  QTRY_COMPARE(waypoints->robot(), 2);
  QCOMPARE(waypoints->waypoints().size(), qsizetype(2));
  QTest::mouseClick(waypoints->findChild<QPushButton *>(QStringLiteral("waypointSend")), Qt::LeftButton);
  QTRY_COMPARE_WITH_TIMEOUT(waypointUploads(pty, 2), QList<int>{2}, 3000);
  QCOMPARE(waypointUploads(pty, 1), QList<int>{1});
  window.robotList()->selectRobot(1);
  QTRY_COMPARE(waypoints->robot(), 1);
  // Into the room north of the corridor in a straight line: through its wall, refused.
  click(map, {2.0, 9.0});
  QVERIFY2(tabs->tourMessage().contains(QStringLiteral("runs into an obstacle")), qPrintable(tabs->tourMessage()));
  QCOMPARE(waypoints->waypoints().size(), qsizetype(1));
  click(map, {9.0, 5.6});  // a longer draft for robot 1 along the corridor: drawn dashed
  click(map, {12.5, 5.6});
  QCOMPARE(waypoints->waypoints().size(), qsizetype(3));
  QVERIFY(window.showTab(QStringLiteral("map")));
  // The legend names what is drawn; a hidden layer leaves it.
  QVERIFY(map->legendEntries().contains(QStringLiteral("tour draft, not sent")));
  QVERIFY(map->legendEntries().contains(QStringLiteral("SLAM wall (line feature)")));
  testing::saveLook(window, QStringLiteral("map-tours"));
  QAction *lines = window.findChild<QAction *>(QStringLiteral("mapLayer%1").arg(int(widgets::MapLayer::Lines)));
  QVERIFY(lines);
  lines->setChecked(false);
  QVERIFY(!map->layerVisible(widgets::MapLayer::Lines));
  QVERIFY(!map->legendEntries().contains(QStringLiteral("SLAM wall (line feature)")));
}

QTEST_MAIN(TestTourTool)
#include "test_tour_tool.moc"
