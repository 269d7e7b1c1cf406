// The control center against coordinators played by the test on real UDP sockets of this
// machine: joining, local maps in unknown frames fused into one global map, forged and
// replayed datagrams, a coordinator that starts again, and tours sent in a coordinator's
// frame with a lost acknowledgement. The local maps are real: the final SLAM maps (world
// frame) of `cairn run --scenario building-west|building-south|building-east`, in data/.
#include "center/control_center.h"
#include "globalmap/map_alignment.h"
#include "center/secure_datagram.h"
#include "slam/pose_composition.h"
#include "support/fake_coordinator.h"

#include <QJsonArray>
#include <QSignalSpy>
#include <QTest>
#include <QUdpSocket>

#include <memory>

using namespace cairn;
using namespace cairn::center;
using cairn::testing::FakeCoordinator;
using cairn::testing::kEastFrame;
using cairn::testing::kSouthFrame;
using cairn::testing::kWestFrame;
using cairn::testing::testKey;
using cairn::testing::waitFor;

namespace {

slam::SlamSnapshot localMap(const QString &name, const Eigen::Vector3d &frame) { return testing::buildingLocalMap(name, frame); }

Deployment twoCoordinators(bool framesKnown) {
  Deployment d;
  d.name = QStringLiteral("test");
  d.centerPort = 0;  // any free port
  d.framesKnown = framesKnown;
  d.coordinators = {{1, {}, {}, kWestFrame}, {2, {}, {}, kSouthFrame}, {3, {}, {}, kEastFrame}};
  return d;
}

std::unique_ptr<ControlCenter> startCenter(bool framesKnown, double stuckAfter = 10.0) {
  ControlCenterOptions o;
  o.stuckAfter = stuckAfter;
  o.deployment = twoCoordinators(framesKnown);
  o.key = testKey(1);
  o.updateInterval = 0.1;
  auto c = std::make_unique<ControlCenter>(o);
  if (!c->start().isEmpty()) qFatal("center did not start");
  return c;
}

}  // namespace

class TestControlCenter : public QObject {
  Q_OBJECT
 private slots:
  void fusesMapsOfUnknownFrames();
  void laterLowerIdBecomesTheOnlyReference();
  void knownFramesNeedNoOverlap();
  void refusesForgedReplayedAndStrangers();
  void restartedCoordinatorReplacesItsMap();
  void toursGoInTheCoordinatorsFrameAndAreResent();
  void anUpdateOnAWorkerKeepsWhatArrivesMeanwhile();
  void fusesGridTilesAndExploresOnThem();
};

void TestControlCenter::fusesMapsOfUnknownFrames() {
  auto center = startCenter(false);
  FakeCoordinator west(1, 1000, center->port(), testKey(1)), south(2, 1000, center->port(), testKey(1));
  QVERIFY(west.join({1, 2}));
  QVERIFY(south.join({3, 4}));
  QVERIFY(west.sendMap(localMap("west", kWestFrame)));
  QVERIFY(south.sendMap(localMap("south", kSouthFrame)));
  QVERIFY(waitFor([&] { return center->globalMap().coordinators().size() == 2; }));
  center->updateGlobalMap();
  const auto &g = center->globalMap();
  QCOMPARE(g.referenceCoordinator(), 1);
  const globalmap::Placement p = g.placement(2);
  const Eigen::Vector3d truth = slam::relativePose(kWestFrame, kSouthFrame);
  if (!p.placed()) {
    for (const auto &[k, s] : g.pairStates())
      qInfo() << s.reference << s.other << globalmap::statusName(s.alignment.status) << QString::fromStdString(s.alignment.reason)
              << s.alignment.transform.x() << s.alignment.transform.y() << s.alignment.transform.z() << "truth" << truth.x()
              << truth.y() << truth.z();
    const auto r =
        globalmap::refineAlignment(center->coordinators().at(1).receiver.map(), center->coordinators().at(2).receiver.map(),
                                   truth, Eigen::Matrix3d::Identity() * 1e-4);
    qInfo() << "at the truth:" << globalmap::statusName(r.status) << QString::fromStdString(r.reason) << r.best.walls
            << r.best.conflicts;
    QFAIL(qPrintable("south not placed: " + QString::fromStdString(p.reason)));
  }
  QVERIFY2((p.pose.head<2>() - truth.head<2>()).norm() < 0.05,
           qPrintable(QString("off by %1 m").arg((p.pose.head<2>() - truth.head<2>()).norm())));
  QVERIFY(std::abs(slam::normaliseAngle(p.pose.z() - truth.z())) < 0.5 * M_PI / 180);
  // Fewer lines than the two maps together: the walls both saw are one feature.
  const std::size_t both =
      center->coordinators().at(1).receiver.map().lines.size() + center->coordinators().at(2).receiver.map().lines.size();
  QVERIFY(g.fused().lines.size() < both);
  const QJsonObject report = center->report();
  QCOMPARE(report.value("reference").toInt(), 1);
  QVERIFY(report.value("global_map").toArray().size() > 0);
}

// The periodic update runs on a worker on a copy of the global map: the center keeps taking
// datagrams meanwhile, and a local map that arrives while it runs is not lost when the
// worker's copy becomes the global map.
void TestControlCenter::anUpdateOnAWorkerKeepsWhatArrivesMeanwhile() {
  auto center = startCenter(false);
  FakeCoordinator west(1, 1000, center->port(), testKey(1)), south(2, 1000, center->port(), testKey(1)),
      east(3, 1000, center->port(), testKey(1));
  QVERIFY(west.join({1, 2}));
  QVERIFY(south.join({3, 4}));
  QVERIFY(east.join({5, 6}));
  QVERIFY(west.sendMap(localMap("west", kWestFrame)));
  QVERIFY(south.sendMap(localMap("south", kSouthFrame)));
  QVERIFY(waitFor([&] { return center->globalMap().coordinators().size() == 2; }));
  QSignalSpy updated(center.get(), &ControlCenter::globalMapUpdated);
  center->startGlobalMapUpdate();
  QVERIFY(center->updating());
  QVERIFY(east.sendMap(localMap("east", kEastFrame)));  // acknowledged by the center's thread
  QVERIFY(waitFor([&] { return center->globalMap().coordinators().size() == 3; }));
  qInfo("east's map arrived %s the worker's result was taken", center->updating() ? "before" : "after");
  QVERIFY(waitFor([&] { return !center->updating() && updated.count() >= 1; }));
  QCOMPARE(center->globalMap().coordinators().size(), std::size_t(3));  // the worker's copy had two
  QVERIFY(center->globalMap().placement(2).placed());
  // The next periodic update tries east's map too.
  auto triedEast = [&] {
    for (const auto &[key, state] : center->globalMap().pairStates())
      if (state.other == 3) return true;
    return false;
  };
  QVERIFY(waitFor([&] { return triedEast() && !center->updating(); }, 20000));
  QVERIFY(updated.count() >= 2);
}

void TestControlCenter::laterLowerIdBecomesTheOnlyReference() {
  // Coordinator 2's map arrives first and is the global frame for a while; once 1's arrives
  // the frame is 1's, and 2 must be placed again in it, never left a second "reference".
  auto center = startCenter(false);
  FakeCoordinator west(1, 1000, center->port(), testKey(1)), south(2, 1000, center->port(), testKey(1));
  QVERIFY(south.join({3, 4}));
  QVERIFY(south.sendMap(localMap("south", kSouthFrame)));
  QVERIFY(waitFor([&] { return center->globalMap().coordinators().size() == 1; }));
  center->updateGlobalMap();
  QCOMPARE(center->globalMap().referenceCoordinator(), 2);
  QVERIFY(west.join({1, 2}));
  QVERIFY(west.sendMap(localMap("west", kWestFrame)));
  QVERIFY(waitFor([&] { return center->globalMap().coordinators().size() == 2; }));
  center->updateGlobalMap();
  QCOMPARE(center->globalMap().referenceCoordinator(), 1);
  const globalmap::Placement p = center->globalMap().placement(2);
  QVERIFY(p.kind != globalmap::PlacementKind::Reference);
  if (p.placed()) QVERIFY((p.pose.head<2>() - slam::relativePose(kWestFrame, kSouthFrame).head<2>()).norm() < 0.05);
}

void TestControlCenter::knownFramesNeedNoOverlap() {
  auto center = startCenter(true);
  FakeCoordinator west(1, 1000, center->port(), testKey(1)), east(3, 1000, center->port(), testKey(1));
  QVERIFY(west.join({1, 2}));
  QVERIFY(east.join({5, 6}));
  QVERIFY(east.sendMap(localMap("east", kEastFrame)));
  QVERIFY(waitFor([&] { return center->globalMap().placement(3).placed(); }));
  const auto p = center->globalMap().placement(3);
  QCOMPARE(globalmap::placementName(p.kind), globalmap::placementName(globalmap::PlacementKind::Known));
  QVERIFY((p.pose - kEastFrame).norm() < 1e-9);
}

void TestControlCenter::refusesForgedReplayedAndStrangers() {
  auto center = startCenter(false);
  FakeCoordinator west(1, 1000, center->port(), testKey(1));
  QVERIFY(west.join({1}));
  west.sendPose(1, {1, 2, 0.3});
  QVERIFY(waitFor([&] { return center->coordinators().at(1).poses.count(1) == 1; }));

  // Forged: the right ID, the wrong key. A stranger: the right key, an ID not in the deployment.
  FakeCoordinator forger(1, 2000, center->port(), testKey(99)), stranger(7, 1000, center->port(), testKey(1));
  forger.session = west.session;
  forger.sendPose(1, {40, 40, 0});
  stranger.hello({9});
  // Replayed: the same sealed datagram twice (an attacker's recording of a real one).
  DatagramSealer sealer(testKey(1), 1, 1000);
  // Its counter starts below the real coordinator's, so even the first copy is old news
  // unless it is newer: use a counter far ahead by sealing many.
  for (int i = 0; i < 100; ++i) sealer.seal({}, kCenterId, west.session);
  RobotPoses moved;
  moved.robots.push_back({1, Eigen::Vector3d(5, 5, 0), {}});
  const std::vector<uint8_t> frame = buildFrame(encodeMessage(moved, 1, kCenterId).packet);
  const std::vector<uint8_t> datagram = sealer.seal(frame, kCenterId, west.session);
  QUdpSocket raw;
  for (int i = 0; i < 3; ++i)
    raw.writeDatagram(reinterpret_cast<const char *>(datagram.data()), qint64(datagram.size()), QHostAddress::LocalHost,
                      center->port());
  QVERIFY(waitFor([&] {
    const auto &d = center->datagramCounters();
    return d.badTag >= 1 && d.unknownSender >= 1 && d.replayed >= 2;
  }));
  const auto &pose = center->coordinators().at(1).poses.at(1).pose;
  QVERIFY((pose - Eigen::Vector3d(5, 5, 0)).norm() < 1e-3);  // the one fresh copy was taken
  QCOMPARE(center->coordinatorOf(9), 0);                     // nothing of the stranger's
}

void TestControlCenter::restartedCoordinatorReplacesItsMap() {
  auto center = startCenter(false);
  FakeCoordinator west(1, 1000, center->port(), testKey(1));
  QVERIFY(west.join({1, 2}));
  const slam::SlamSnapshot map = localMap("west", kWestFrame);
  // Alone in the global map: its lines, its own duplicate walls merged (the recorded map has one).
  const std::size_t alone = globalmap::mergeOwnLines(map, globalmap::GlobalMapOptions{}.mergeProbability).lines.size();
  QVERIFY(alone < map.lines.size());
  QVERIFY(west.sendMap(map));
  QVERIFY(waitFor([&] { return center->globalMap().fused().lines.size() == alone; }));
  {
    // The same coordinator, started again: a newer epoch, its map from the start.
    FakeCoordinator again(1, 1001, center->port(), testKey(1));
    QVERIFY(again.join({1, 2}));
    QCOMPARE(center->coordinators().at(1).restarts, 1);
    QCOMPARE(int(center->coordinators().at(1).receiver.version()), 0);
    QVERIFY(again.sendMap(map));
    QVERIFY(waitFor([&] { return center->coordinators().at(1).receiver.version() > 0; }));
    center->updateGlobalMap();
    // Replaced, not doubled (the receiver's map too: the global map would merge a doubled one).
    QCOMPARE(center->coordinators().at(1).receiver.map().lines.size(), map.lines.size());
    QCOMPARE(center->globalMap().fused().lines.size(), alone);
  }
  // The old start's datagrams are refused now.
  const auto before = center->datagramCounters().replayed + center->datagramCounters().staleSession;
  west.sendPose(1, {3, 3, 0});
  QVERIFY(waitFor([&] { return center->datagramCounters().replayed + center->datagramCounters().staleSession > before; }));
}

void TestControlCenter::toursGoInTheCoordinatorsFrameAndAreResent() {
  auto center = startCenter(true);
  FakeCoordinator south(2, 1000, center->port(), testKey(1));
  QVERIFY(south.join({3, 4}));
  south.sendPose(3, {0, 0, 0});
  QVERIFY(waitFor([&] { return center->coordinatorOf(3) == 2; }));
  QVERIFY(south.sendMap(localMap("south", kSouthFrame)));
  QVERIFY(waitFor([&] { return center->globalMap().placement(2).placed(); }));
  QVERIFY(!center->sendTour(99, {{1, 1, 0}}).isEmpty());  // no such robot: says so
  south.ackCommands = false;                              // the first copy's ack is "lost"
  const Eigen::Vector3d goal(20.0, 7.2, 0.0);             // the global frame = the world with known frames
  QVERIFY2(center->sendTour(3, {goal}).isEmpty(), "tour refused");
  QVERIFY(waitFor([&] { return south.count<Waypoints>() >= 1; }));
  south.ackCommands = true;
  QVERIFY(waitFor([&] { return south.count<Waypoints>() >= 2; }, 4000));  // resent
  QVERIFY(waitFor([&] { return center->commands().begin()->second.status.has_value(); }));
  const Waypoints *w = nullptr;
  for (const auto &m : south.received)
    if (const auto *x = std::get_if<Waypoints>(&m)) w = x;
  QVERIFY(w);
  const Eigen::Vector3d expected = slam::relativePose(kSouthFrame, goal);
  QVERIFY((w->waypoints.front().head<2>() - expected.head<2>()).norm() < 0.002);
}

void TestControlCenter::fusesGridTilesAndExploresOnThem() {
  auto center = startCenter(true, 1.5);
  FakeCoordinator south(2, 1000, center->port(), testKey(1));
  QVERIFY(south.join({3}));
  south.sendPose(3, {1.0, 0.5, 0.0});
  QVERIFY(south.sendMap(localMap("south", kSouthFrame)));
  QVERIFY(waitFor([&] { return center->globalMap().placement(2).placed(); }));
  QVERIFY(center->startExplore({}, std::nullopt).isEmpty());
  QCOMPARE(center->exploration().reason, std::string("no grid from a placed coordinator yet"));
  // A room in the coordinator's frame, seen up to x = 3 m: the rest is a frontier.
  QVERIFY(south.sendGrid(testing::halfSeenRoom()));
  QVERIFY(south.count<GridAck>() >= 1);
  QVERIFY(waitFor([&] { return !center->globalGrid().empty(); }, 4000));
  // The room's corner wall and a free cell, at the coordinator's known frame.
  const maps::OccupancyGrid &g = center->globalGrid();
  const Eigen::Vector3d wall = slam::composePoses(kSouthFrame, {-0.95, 0.0, 0.0});
  const Eigen::Vector3d free = slam::composePoses(kSouthFrame, {1.0, 0.0, 0.0});
  QCOMPARE(int(g.at(*g.cellAt({wall.x(), wall.y()}))), int(maps::CellState::Occupied));
  QCOMPARE(int(g.at(*g.cellAt({free.x(), free.y()}))), int(maps::CellState::Free));
  // The explorer sends robot 3 toward the unseen half, in the coordinator's frame.
  QVERIFY(waitFor([&] { return south.count<Waypoints>() >= 1; }, 8000));
  const Waypoints *w = south.last<Waypoints>();
  QCOMPARE(w->robot, uint8_t{3});
  QVERIFY(!w->waypoints.empty());
  QVERIFY2(w->waypoints.back().x() > 2.0 && w->waypoints.back().x() < 3.2, qPrintable(QString::number(w->waypoints.back().x())));
  QVERIFY(center->exploration().active);
  QVERIFY(center->exploration().toursSent >= 1);
  // The robot does not move (nobody drives it): after stuckAfter its goal is dropped and it
  // gets a tour again.
  QVERIFY(waitFor([&] { return center->exploration().stuck >= 1 && south.count<Waypoints>() >= 2; }, 8000));
  center->stopExplore();
  QVERIFY(!center->exploration().active);
  QVERIFY(waitFor([&] { return south.count<Stop>() >= 1; }));
}

QTEST_GUILESS_MAIN(TestControlCenter)
#include "test_control_center.moc"
