// The console's map tabs (offscreen, so the 3D view must say why it is off and never
// create a GL widget): the world map loads, dead-reckoning reports and laser scans place
// the team, a SLAM snapshot overrides the poses, a click on a robot picks it, the editor
// starts on the world's plan and its "Send to robot" reaches the window's waypoint list.
#include "console/console_options.h"
#include "console/main_window.h"
#include "console/map_tabs.h"

#include "protocol/layout_loader.h"
#include "widgets/maps/grid_editor_widget.h"
#include "widgets/maps/team_map_view.h"
#include "widgets/waypoint_list_widget.h"
#include "widgets/view3d/vtk_view_host.h"

#include "support/screenshots.h"

#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTest>
#include <QUndoStack>

#include <cmath>

using namespace cairn;
using namespace cairn::console;

namespace {
// CAIRN_TEST_SCREENSHOTS=DIR saves the window as the user sees it (docs/ pictures); the 3D
// view is a native window, grabbed with the rest by VtkViewHost.
void saveLook(QWidget &widget, const QString &view) { testing::saveLook(widget, view, 250, view3d::VtkViewHost::grabWithViews); }

DecodedReport deadReckoning(const ProtocolLayoutPtr &layout, uint8_t robot, double x, double y, double theta) {
  DecodedReport r;
  r.robot = robot;
  r.layout = layout;
  r.packetLayout = layout->findByName("DeadReckoningData");
  const EncodedPayload payload = encodePayload(*r.packetLayout, {{"time", {1.0}},
                                                                 {"x", {x}},
                                                                 {"y", {y}},
                                                                 {"theta", {theta}},
                                                                 {"v", {0}},
                                                                 {"w", {0}},
                                                                 {"left_ticks", {0}},
                                                                 {"right_ticks", {0}}});
  if (!payload.ok()) qFatal("%s", payload.error.c_str());
  r.values = decodePayload(*r.packetLayout, payload.bytes);
  return r;
}
// A console window without simulated robots, shown.
struct ShownWindow {
  ConsoleOptions options = [] {
    ConsoleOptions o;
    o.simulate = false;
    return o;
  }();
  MainWindow window{options};
  ShownWindow() {
    window.resize(1400, 900);
    window.show();
  }
};
}  // namespace

class TestMapTabs : public QObject {
  Q_OBJECT
 private slots:
  void tabNamesParse() {
    for (const char *name : {"map", "3d", "editor", "fusion"}) {
      const ConsoleOptionsParse p = parseConsoleOptions({QStringLiteral("--tab"), QLatin1String(name)});
      QVERIFY2(p.ok(), qPrintable(p.error));
    }
    QVERIFY(!parseConsoleOptions({QStringLiteral("--tab"), QStringLiteral("4d")}).ok());
    // SLAM's motion input: wheels unless asked.
    QCOMPARE(parseConsoleOptions({}).options.motion, runtime::MotionSource::Wheels);
    QCOMPARE(parseConsoleOptions({QStringLiteral("--motion"), QStringLiteral("fused")}).options.motion,
             runtime::MotionSource::Fused);
    QVERIFY(!parseConsoleOptions({QStringLiteral("--motion"), QStringLiteral("gyro")}).ok());
  }

  void viewSessionParses() {
    const QString db = QStringLiteral("--db=x.db");
    ConsoleOptionsParse p = parseConsoleOptions({db, QStringLiteral("--view-session"), QStringLiteral("3@0.25")});
    QVERIFY2(p.ok(), qPrintable(p.error));
    QCOMPARE(p.options.viewSession, qint64{3});
    QCOMPARE(p.options.viewSessionAt, 0.25);
    p = parseConsoleOptions({db, QStringLiteral("--view-session=12")});
    QVERIFY2(p.ok(), qPrintable(p.error));
    QCOMPARE(p.options.viewSession, qint64{12});
    QCOMPARE(p.options.viewSessionAt, 1.0);
    for (const char *bad : {"0", "x", "3@1.5", "3@-0.1", "3@nan", "3@0.5@1"}) {
      p = parseConsoleOptions({db, QStringLiteral("--view-session"), QLatin1String(bad)});
      QVERIFY2(p.error.contains(QLatin1String("--view-session")), bad);
    }
    p = parseConsoleOptions({QStringLiteral("--view-session"), QStringLiteral("3")});
    QVERIFY2(p.error.contains(QLatin1String("needs --db")), qPrintable(p.error));
  }

  void offscreenSaysWhyThe3dViewIsOff() {
    QWidget host;
    MapTabs tabs(&host);
    QVERIFY(!tabs.view3d());
    auto *label = tabs.view3dPage()->findChild<QLabel *>(QStringLiteral("view3dProblem"));
    QVERIFY(label);
    QVERIFY2(label->text().startsWith(QStringLiteral("The 3D view is off: ")) && label->text().size() > 25,
             qPrintable(label->text()));
  }

  void teamIsPlacedOnTheWorld() {
    QWidget host;
    host.resize(900, 600);
    MapTabs tabs(&host);
    QVERIFY2(!tabs.worldPath().isEmpty(), "resources/maps/office.xml not found");
    QCOMPARE(tabs.teamMap()->grid().cols(), 200);
    QCOMPARE(tabs.teamMap()->grid().rows(), 120);
    tabs.mapPage()->resize(900, 600);
    tabs.mapPage()->raise();
    host.show();  // the pages are its children: the map page is visible once the host is shown
    QVERIFY(QTest::qWaitForWindowExposed(&host));

    const ProtocolLayoutPtr layout = builtinRobotLayout();
    LaserScan scan;
    scan.robot = 2;
    scan.angleMin = 0.0;
    scan.angleStep = 0.1;
    scan.ranges = {1.0, std::nan(""), 2.0};
    tabs.onLaserScan(scan);  // no pose yet: nowhere to put it
    QVERIFY(tabs.teamMap()->scanPoints(2).empty());

    tabs.onReport(deadReckoning(layout, 2, 3.0, 4.0, 0.5));
    QVERIFY(tabs.latestPose(2).has_value());
    QVERIFY((*tabs.latestPose(2) - Eigen::Vector3d(3.0, 4.0, 0.5)).norm() < 1e-3);
    tabs.onLaserScan(scan);
    const std::vector<QPointF> points = tabs.teamMap()->scanPoints(2);
    QCOMPARE(points.size(), std::size_t(2));  // the NaN beam is no return
    QVERIFY(std::abs(points[0].x() - (3.0 + std::cos(0.5))) < 1e-3 && std::abs(points[0].y() - (4.0 + std::sin(0.5))) < 1e-3);

    slam::SlamSnapshot snapshot;
    slam::SlamSnapshot::Robot robot;
    robot.id = 2;
    robot.pose = Eigen::Vector3d(10.0, 6.0, 0.0);
    robot.covariance = Eigen::Matrix3d::Identity() * 0.04;
    snapshot.robots.push_back(robot);
    tabs.showSlamSnapshot(snapshot);
    QVERIFY((*tabs.latestPose(2) - robot.pose).norm() < 1e-9);
    QVERIFY((*tabs.teamMap()->drawnPose(2) - robot.pose).norm() < 1e-9);

    const long before = tabs.teamMap()->paints();
    tabs.redraw();
    QTRY_VERIFY(tabs.teamMap()->paints() > before);
    tabs.redraw();  // nothing new: no repaint asked for
    QVERIFY(!tabs.teamMap()->refresh());

    QSignalSpy picked(&tabs, &MapTabs::robotPicked);
    const QPointF at = tabs.teamMap()->worldToWidget(QPointF(10.0, 6.0));
    QTest::mouseClick(tabs.teamMap(), Qt::LeftButton, Qt::NoModifier, at.toPoint());
    QCOMPARE(picked.size(), 1);
    QCOMPARE(picked.at(0).at(0).toInt(), 2);
    QCOMPARE(tabs.teamMap()->selectedRobot(), 2);
  }

  void editorPathBecomesTheRobotsTour() {
    ShownWindow shown;
    MainWindow &window = shown.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    for (const char *name : {"map", "3d", "editor"}) QVERIFY(window.showTab(QLatin1String(name)));
    QCOMPARE(window.tabs()->currentWidget(), window.mapTabs()->editorPage());
    widgets::GridEditorWidget *editor = window.mapTabs()->editor();
    QCOMPARE(editor->grid().cols(), 200);  // generated from office.png at 10 cm
    QVERIFY(editor->undoStack()->count() == 0);
    editor->setAlgorithm(maps::SearchAlgorithm::AStar, maps::Heuristic::Euclidean);
    editor->setRobotRadius(0.2);
    editor->setStart({1.0, 6.0});  // the office's corridor runs east-west at y 5…7 m
    editor->addGoal({16.5, 3.0});  // in the south-east lab
    QVERIFY2(editor->planText().contains(QStringLiteral("expanded")), qPrintable(editor->planText()));
    saveLook(window, QStringLiteral("editor"));
    QVERIFY(!editor->pathTour().isEmpty());
    QSignalSpy sent(window.mapTabs(), &MapTabs::pathSendRequested);
    editor->setRobots({4});
    QTest::mouseClick(editor->findChild<QPushButton *>(QStringLiteral("sendPath")), Qt::LeftButton);
    QCOMPARE(sent.size(), 1);
    QCOMPARE(sent.at(0).at(0).toInt(), 4);
    // Robot 4 was never heard from: the window says so instead of sending into the void.
    QVERIFY(window.waypoints()->robot() != 4);
    const QString problem = window.findChild<QLabel *>(QStringLiteral("problemLabel"))->text();
    QVERIFY2(problem.contains(QStringLiteral("robot 4")), qPrintable(problem));
  }

  // Edit online grid (issue 15): what the team has seen becomes the editor's document,
  // one undo step, and the planner plans on it — through the seen free space, not the
  // unknown rest.
  void onlineGridIntoTheEditor() {
    ShownWindow shown;
    MainWindow &window = shown.window;
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.showTab(QStringLiteral("map")));
    QSignalSpy problems(window.mapTabs(), &MapTabs::problem);
    QVERIFY(!window.mapTabs()->editOnlineGrid());  // nothing seen yet
    QCOMPARE(problems.size(), 1);
    // Seen: an L of free corridor (x 0–4 m at y 0–1, then x 3–4 m up to y 4), walls around.
    maps::OccupancyGrid seen(60, 60, 0.1, 0.1, {-1.0, -1.0}, maps::CellState::Unknown);
    for (int c = 0; c < 60; ++c)
      for (int r = 0; r < 60; ++r) {
        const maps::WorldPoint p = seen.cellCentre({c, r});
        const bool corridor = (p.x > 0 && p.x < 4 && p.y > 0 && p.y < 1) || (p.x > 3 && p.x < 4 && p.y > 0 && p.y < 4);
        const bool wall =
            !corridor && p.x > -0.2 && p.x < 4.2 && p.y > -0.2 && p.y < 4.2 && ((p.y < 1.2 && p.x < 4.2) || (p.x > 2.8));
        if (corridor)
          seen.set(c, r, maps::CellState::Free);
        else if (wall)
          seen.set(c, r, maps::CellState::Occupied);
      }
    window.mapTabs()->setOnlineGrid(seen, {});
    widgets::GridEditorWidget *editor = window.mapTabs()->editor();
    const int undoBefore = editor->undoStack()->count();
    QVERIFY(window.mapTabs()->editOnlineGrid());
    QCOMPARE(window.tabs()->currentWidget(), window.mapTabs()->editorPage());
    QVERIFY(editor->grid() == seen);
    QCOMPARE(editor->undoStack()->count(), undoBefore + 1);
    editor->setAlgorithm(maps::SearchAlgorithm::AStar, maps::Heuristic::Euclidean);
    editor->setRobotRadius(0.1);
    editor->setStart({0.5, 0.5});
    editor->addGoal({3.5, 3.5});
    QVERIFY2(editor->planText().contains(QStringLiteral("expanded")), qPrintable(editor->planText()));
    const QList<widgets::Waypoint> tour = editor->pathTour();
    QVERIFY(!tour.isEmpty());
    for (const widgets::Waypoint &w : tour)  // along the corridor: never through the unknown
      QVERIFY2((w.y < 1.0 + 1e-6) || (w.x > 3.0 - 1e-6), qPrintable(QStringLiteral("%1, %2").arg(w.x).arg(w.y)));
    // … so it turns in the corner of the L.
    QVERIFY(std::any_of(tour.begin(), tour.end(), [](const widgets::Waypoint &w) { return w.x > 3.0 && w.y < 1.0; }));
    editor->undoStack()->undo();
    QVERIFY(!(editor->grid() == seen));
  }
};

QTEST_MAIN(TestMapTabs)
#include "test_map_tabs.moc"
