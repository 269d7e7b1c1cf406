// The control-center window with a real ControlCenter and coordinators played by the test
// over loopback UDP (support/fake_coordinator.h), with the building's real local maps: the
// coordinator table shows link, placement and reason; a tour clicked on the global map
// reaches the coordinator as Waypoints in its own frame; Stop needs a second click; two
// walls picked on the two maps anchor an unplaced coordinator by hand.
#include "console/center_window.h"

#include "slam/pose_composition.h"
#include "support/fake_coordinator.h"
#include "widgets/center/command_table_widget.h"
#include "widgets/center/coordinator_table_widget.h"
#include "widgets/center/map_pair_table_widget.h"
#include "widgets/maps/team_map_view.h"

#include "globalmap/map_transform.h"

#include <QComboBox>
#include <QPushButton>
#include <QTabWidget>
#include <QTest>

#include <algorithm>
#include <memory>

using namespace cairn;
using namespace cairn::testing;
using Column = widgets::CoordinatorTableWidget::Column;

namespace {

center::ControlCenterOptions centerOptions(bool framesKnown) {
  center::ControlCenterOptions o;
  o.deployment.name = QStringLiteral("test");
  o.deployment.centerPort = 0;  // any free port
  o.deployment.framesKnown = framesKnown;
  o.deployment.coordinators = {{1, {}, {}, kWestFrame}, {2, {}, {}, kSouthFrame}, {3, {}, {}, kEastFrame}};
  o.key = testKey(1);
  o.updateInterval = 0.1;
  return o;
}

std::unique_ptr<console::CenterWindow> shownWindow(bool framesKnown) {
  auto w = std::make_unique<console::CenterWindow>(centerOptions(framesKnown));
  w->resize(1400, 900);
  w->show();
  if (!QTest::qWaitForWindowExposed(w.get())) qFatal("window not exposed");
  if (!w->start().isEmpty()) qFatal("center did not start");
  return w;
}

void clickAt(widgets::TeamMapView *view, QPointF world) {
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, view->worldToWidget(world).toPoint());
}

/// The south coordinator joined with robots 3 and 4, robot 3 at `pose` (its frame), its map held.
std::unique_ptr<FakeCoordinator> joinedSouth(console::CenterWindow &w, const Eigen::Vector3d &pose) {
  auto south = std::make_unique<FakeCoordinator>(2, 1000, w.center().port(), testKey(1));
  if (!south->join({3, 4})) qFatal("south did not join");
  south->sendPose(3, pose);
  if (!south->sendMap(buildingLocalMap(QStringLiteral("south"), kSouthFrame))) qFatal("south map not taken");
  if (!waitFor([&] { return w.center().globalMap().placement(2).placed() && w.center().coordinatorOf(3) == 2; }))
    qFatal("south not placed");
  w.refresh();
  return south;
}

}  // namespace

class TestCenterWindow : public QObject {
  Q_OBJECT
 private slots:
  void tablesShowLinkPlacementAndReason();
  void tourClickedOnTheMapReachesTheCoordinatorInItsFrame();
  void stopNeedsASecondClick();
  void anchorByHandPlacesAnUnplacedMap();
  void exploreShowsTheFusedGridAndSendsTours();
};

void TestCenterWindow::tablesShowLinkPlacementAndReason() {
  auto w = shownWindow(false);
  FakeCoordinator west(1, 1000, w->center().port(), testKey(1)), south(2, 1000, w->center().port(), testKey(1)),
      east(3, 1000, w->center().port(), testKey(1));
  QVERIFY(west.join({1, 2}));
  QVERIFY(south.join({3, 4}));
  QVERIFY(east.join({5, 6}));
  east.sendPose(5, {1, 1, 0});
  QVERIFY(west.sendMap(buildingLocalMap(QStringLiteral("west"), kWestFrame)));
  QVERIFY(south.sendMap(buildingLocalMap(QStringLiteral("south"), kSouthFrame)));
  // Three of east's walls: too little to place it, and the window must say so.
  slam::SlamSnapshot eastStub = buildingLocalMap(QStringLiteral("east"), kEastFrame);
  eastStub.lines.resize(3);
  eastStub.points.clear();
  QVERIFY(east.sendMap(eastStub));
  QVERIFY(waitFor([&] { return w->center().globalMap().coordinators().size() == 3; }));
  w->center().updateGlobalMap();
  w->refresh();

  // Every row says what the center holds: link, placement, transform while placed, reason.
  const auto *table = w->coordinatorTable();
  const auto &global = w->center().globalMap();
  for (int c : {1, 2, 3}) {
    const globalmap::Placement p = global.placement(c);
    QCOMPARE(table->text(c, Column::Link), QStringLiteral("joined"));
    QCOMPARE(table->text(c, Column::Placement), QString::fromLatin1(globalmap::placementName(p.kind)));
    QCOMPARE(table->text(c, Column::Reason), QString::fromStdString(p.reason));
    QCOMPARE(table->text(c, Column::Transform).contains(QStringLiteral("±")), p.placed());
  }
  QCOMPARE(table->text(1, Column::Placement), QStringLiteral("reference"));
  QCOMPARE(table->text(3, Column::Placement), QStringLiteral("unplaced"));
  QVERIFY(!table->text(3, Column::Reason).isEmpty());
  QVERIFY(table->robotItem(5));
  QVERIFY2(table->robotItem(5)->text(Column::Transform).contains(QStringLiteral("own frame")),
           "an unplaced robot has no global pose");

  // One pair row per alignment tried, its reason in words.
  const auto *pairs = w->pairTable();
  QCOMPARE(pairs->rowCount(), int(global.pairStates().size()));
  int row = 0;
  for (const auto &[key, state] : global.pairStates()) {
    QCOMPARE(pairs->cell(row, 1), QString::fromLatin1(globalmap::statusName(state.alignment.status)));
    QCOMPARE(pairs->cell(row, 5), QString::fromStdString(state.alignment.reason));
    ++row;
  }
  QVERIFY(std::any_of(global.pairStates().begin(), global.pairStates().end(),
                      [](const auto &p) { return p.second.other == 3 && !p.second.alignment.reason.empty(); }));
  QVERIFY(w->datagramText().contains(QStringLiteral("%1 accepted").arg(w->center().datagramCounters().accepted)));

  // A tour for an unplaced coordinator's robot is refused in plain words.
  w->selectRobot(5);
  w->editTourButton()->click();
  clickAt(w->globalView(), {12.0, 9.0});
  QCOMPARE(w->draft().size(), 1);
  w->sendTourButton()->click();
  QVERIFY2(w->missionMessage().contains(QStringLiteral("not placed")), qPrintable(w->missionMessage()));
  QCOMPARE(east.count<center::Waypoints>(), 0);
}

void TestCenterWindow::tourClickedOnTheMapReachesTheCoordinatorInItsFrame() {
  auto w = shownWindow(true);
  const Eigen::Vector3d own(2.0, 1.0, 0.0);  // robot 3 in south's frame
  auto south = joinedSouth(*w, own);
  // Pick robot 3 by clicking it where the map draws it: south's frame ⊕ its pose.
  const Eigen::Vector3d global = slam::composePoses(kSouthFrame, own);
  QVERIFY(w->globalView()->drawnPose(3));
  QVERIFY((w->globalView()->drawnPose(3)->head<2>() - global.head<2>()).norm() < 1e-6);
  clickAt(w->globalView(), {global.x(), global.y()});
  QCOMPARE(w->selectedRobot(), 3);
  QCOMPARE(w->coordinatorTable()->selectedRobot(), 3);

  w->editTourButton()->click();
  QVERIFY(w->globalView()->tourEditing());
  clickAt(w->globalView(), {global.x() + 3.0, global.y()});
  clickAt(w->globalView(), {global.x() + 3.0, global.y() + 2.0});
  const QList<QPointF> draft = w->draft();
  QCOMPARE(draft.size(), 2);
  w->sendTourButton()->click();
  QVERIFY2(w->missionMessage().contains(QStringLiteral("sent")), qPrintable(w->missionMessage()));
  QVERIFY(waitFor([&] { return south->count<center::Waypoints>() >= 1; }));
  const center::Waypoints *sent = south->last<center::Waypoints>();
  QCOMPARE(int(sent->robot), 3);
  QCOMPARE(int(sent->waypoints.size()), 2);
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d expected = slam::relativePose(kSouthFrame, Eigen::Vector3d(draft[i].x(), draft[i].y(), 0.0));
    QVERIFY2((sent->waypoints[std::size_t(i)].head<2>() - expected.head<2>()).norm() < 0.002,
             "waypoint not in the coordinator's frame");
  }
  QVERIFY(w->draft().isEmpty());  // sent: the draft becomes the robot's tour
  QVERIFY(waitFor([&] {
    w->refresh();
    return w->commandTable()->cell(0, 5) == QLatin1String("acknowledged");
  }));
  QCOMPARE(w->commandTable()->cell(0, 3), QStringLiteral("tour of 2 waypoints"));
}

void TestCenterWindow::stopNeedsASecondClick() {
  auto w = shownWindow(true);
  auto south = joinedSouth(*w, {0.0, 0.0, 0.0});
  w->selectRobot(3);
  const QString label = w->stopRobotButton()->text();
  w->stopRobotButton()->click();
  QTest::qWait(300);
  QCOMPARE(south->count<center::Stop>(), 0);
  QVERIFY(w->stopRobotButton()->text() != label);  // says what a second click does
  w->stopRobotButton()->click();
  QVERIFY(waitFor([&] { return south->count<center::Stop>() == 1; }));
  QCOMPARE(int(south->last<center::Stop>()->robot), 3);
  QCOMPARE(w->stopRobotButton()->text(), label);

  w->stopAllButton()->click();
  QTest::qWait(300);
  QCOMPARE(south->count<center::Stop>(), 1);
  w->stopAllButton()->click();
  QVERIFY(waitFor([&] { return south->count<center::Stop>() == 2; }));
  QCOMPARE(int(south->last<center::Stop>()->robot), 0);
}

void TestCenterWindow::anchorByHandPlacesAnUnplacedMap() {
  auto w = shownWindow(false);
  FakeCoordinator west(1, 1000, w->center().port(), testKey(1)), other(3, 1000, w->center().port(), testKey(1));
  QVERIFY(west.join({1}));
  QVERIFY(other.join({5}));
  const slam::SlamSnapshot westMap = buildingLocalMap(QStringLiteral("west"), kWestFrame);
  // Coordinator 3 saw four of west's walls, in a frame of its own: too few to align, so it
  // stays unplaced until the operator anchors it.
  std::vector<slam::SlamSnapshot::Line> byLength = westMap.lines;
  std::sort(byLength.begin(), byLength.end(),
            [](const auto &l, const auto &m) { return l.segment.length() > m.segment.length(); });
  const auto first = byLength.front();
  const auto second = *std::find_if(byLength.begin(), byLength.end(), [&](const auto &l) {
    return std::abs(std::sin(l.params.y() - first.params.y())) > std::sin(60.0 * M_PI / 180.0);
  });
  slam::SlamSnapshot seen;
  seen.lines = {first, second};
  for (const auto &l : byLength)
    if (seen.lines.size() < 4 && l.id != first.id && l.id != second.id) seen.lines.push_back(l);
  const Eigen::Vector3d frame(3.0, -2.0, 0.7);  // coordinator 3's frame in west's (= the global frame)
  QVERIFY(west.sendMap(westMap));
  QVERIFY(other.sendMap(globalmap::transformSnapshot(seen, slam::invertPose(frame))));
  QVERIFY(waitFor([&] { return w->center().globalMap().coordinators().size() == 2; }));
  w->center().updateGlobalMap();
  QVERIFY(!w->center().globalMap().placement(3).placed());

  // Show coordinator 3 in its own frame and pick: its wall, the same wall on the global map, twice.
  auto *choice = w->findChild<QComboBox *>();
  choice->setCurrentIndex(choice->findData(3));
  w->findChild<QTabWidget *>()->setCurrentIndex(1);
  w->refresh();
  QTest::qWait(50);
  w->anchorButton()->click();
  QVERIFY(w->anchorMessage().startsWith(QLatin1String("1/4")));
  auto middle = [](const slam::SlamSnapshot::Line &l) -> Eigen::Vector2d { return 0.5 * (l.segment.a + l.segment.b); };
  auto inFrame = [&](const Eigen::Vector2d &p) -> Eigen::Vector2d {
    return slam::relativePose(frame, Eigen::Vector3d(p.x(), p.y(), 0)).head<2>();
  };
  for (const auto &line : {first, second}) {
    const Eigen::Vector2d own = inFrame(middle(line)), global = middle(line);
    clickAt(w->localView(), {own.x(), own.y()});
    QVERIFY2(w->anchorMessage().contains(QLatin1String("global map")), qPrintable(w->anchorMessage()));
    w->findChild<QTabWidget *>()->setCurrentIndex(0);
    QTest::qWait(50);
    clickAt(w->globalView(), {global.x(), global.y()});
    w->findChild<QTabWidget *>()->setCurrentIndex(1);
    QTest::qWait(50);
  }
  QVERIFY2(w->anchorMessage().contains(QLatin1String("anchored")), qPrintable(w->anchorMessage()));
  // The anchor is taken at once; the global map's update runs on the center's worker.
  QTRY_VERIFY_WITH_TIMEOUT(!w->center().updating() && w->center().globalMap().placement(3).placed(), 10000);
  const globalmap::Placement p = w->center().globalMap().placement(3);
  QCOMPARE(QString::fromLatin1(globalmap::placementName(p.kind)), QStringLiteral("manual"));
  QVERIFY2((p.pose.head<2>() - frame.head<2>()).norm() < 0.05,
           qPrintable(QStringLiteral("off by %1 m").arg((p.pose.head<2>() - frame.head<2>()).norm())));
  QVERIFY(std::abs(slam::normaliseAngle(p.pose.z() - frame.z())) < 0.5 * M_PI / 180.0);
  QTRY_COMPARE_WITH_TIMEOUT(w->coordinatorTable()->text(3, Column::Placement), QStringLiteral("manual"), 5000);
}

void TestCenterWindow::exploreShowsTheFusedGridAndSendsTours() {
  auto w = shownWindow(true);
  auto south = joinedSouth(*w, {1.0, 0.5, 0.0});
  QVERIFY(south->sendGrid(halfSeenRoom()));
  QVERIFY(waitFor([&] {
    w->refresh();
    return !w->globalView()->onlineGrid().empty();
  }));
  QVERIFY(w->globalView()->onlineGridShown());
  const maps::OccupancyGrid &shown = w->globalView()->onlineGrid();
  const Eigen::Vector3d wall = slam::composePoses(kSouthFrame, {-0.95, 0.0, 0.0});
  QCOMPARE(int(shown.at(*shown.cellAt({wall.x(), wall.y()}))), int(maps::CellState::Occupied));

  w->exploreButton()->click();
  QVERIFY(w->exploreButton()->isChecked());
  QVERIFY(waitFor([&] { return south->count<center::Waypoints>() >= 1; }));
  QCOMPARE(int(south->last<center::Waypoints>()->robot), 3);
  QVERIFY2(w->missionMessage().contains(QStringLiteral("Exploring")), qPrintable(w->missionMessage()));
  QVERIFY(waitFor([&] {
    w->refresh();
    return w->exploreText().contains(QStringLiteral("tours sent")) && w->exploreText().contains(QStringLiteral("frontiers"));
  }));
  QVERIFY(w->globalView()->frontierCount() >= 1);  // the plan's frontier, at the room's unseen half
  w->exploreButton()->click();
  QVERIFY(!w->exploreButton()->isChecked());
  QVERIFY(!w->center().exploration().active);
  QVERIFY(waitFor([&] { return south->count<center::Stop>() >= 1; }));
}

QTEST_MAIN(TestCenterWindow)
#include "test_center_window.moc"
