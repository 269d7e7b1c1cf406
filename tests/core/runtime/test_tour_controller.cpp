// TourController against a scripted robot on a pseudo-terminal (issue 20's fault
// injection, in the spirit of QGroundControl's MockLink): a robot that restarts in the
// middle of its tour, and one that stops talking. The documented safe thing in both
// cases is the same: the tour is reported interrupted at the waypoint the robot had
// reached, nothing of it is sent again, and the robot is told to stop (Mode manual,
// Velocity 0). A restarted robot has lost its waypoint list and its dead-reckoning
// frame, so the rest of the tour in the old frame would send it to the wrong places.
// The restart is played by the scripted robot, and by the real firmware (cairn-robot
// stopped and started again on its EEPROM, so its boot count goes up).
#include "support/report_builder.h"
#include "support/team_harness.h"
#include "protocol/layout_loader.h"
#include "runtime/tour_controller.h"
#include "team/coordinator.h"

#include <QSignalSpy>
#include <QtTest>

using namespace cairn;
using namespace cairn::runtime;
using cairn::testing::bootUp;
using cairn::testing::reportPacket;

class TestTourController : public QObject {
  Q_OBJECT
  ProtocolLayoutPtr layout_ = builtinRobotLayout();
  std::unique_ptr<cairn::testing::ScriptedTeam> team_;
  cairn::testing::FakeRobotPty *pty_ = nullptr;
  Coordinator *coordinator_ = nullptr;
  std::unique_ptr<TourController> tours_;
  static constexpr uint8_t kRobot = 7;

  void send(const char *name, const FieldInputs &values) {
    QVERIFY(pty_->write(buildFrame(reportPacket(layout_, kRobot, name, values))));
  }
  void navigation(int index, int count) {
    send("WaypointNavigationData",
         {{"mode", {2}}, {"phase", {2}}, {"index", {double(index)}}, {"count", {double(count)}}, {"distance", {1}}});
  }
  /// Commands of `type` the robot got so far.
  QList<Packet> commands(uint8_t type) {
    pty_->pollCommands();
    QList<Packet> found;
    for (const Packet &p : pty_->commands())
      if (p.type == type) found.append(p);
    return found;
  }
  uint8_t typeOf(const char *name) const { return layout_->findByName(name)->type; }
  /// Robot 7 heard, its tour of three waypoints sent, acknowledged and driven to waypoint 1.
  void driveToTheFirstWaypoint() {
    send("BootUp", bootUp(1));
    QTRY_VERIFY(coordinator_->robot(kRobot).has_value());
    // Its boot-up names the waypoint module: the tour goes to the robot, not to the coordinator's stand-in.
    QVERIFY(!tours_->coordinatorNavigation().serves(kRobot));
    tours_->setTour(kRobot, {{1, 0, 0}, {2, 0, 0}, {2, 1, 1.57}});
    QTRY_COMPARE(commands(typeOf("Waypoints")).size(), 1);
    QTRY_COMPARE(commands(typeOf("Mode")).size(), 1);
    send("Ack", {{"command", {double(typeOf("Waypoints"))}}, {"module", {0}}, {"status", {0}}});
    navigation(1, 3);
    QTRY_COMPARE(tours_->tourProgress(kRobot).reached, 1);
    QVERIFY(!tours_->tourProgress(kRobot).interrupted);
  }
  /// The robot was told to stop: the last Mode command is manual and a Velocity 0 went out.
  void checkToldToStop(int modesBefore) {
    QTRY_COMPARE(commands(typeOf("Mode")).size(), modesBefore + 1);
    const Packet mode = commands(typeOf("Mode")).back();
    QCOMPARE(int(mode.payload()[0]), int(ControlMode::Manual));
    QTRY_COMPARE(commands(typeOf("Velocity")).size(), 1);
    const auto v = decodePayload(*layout_->findByName("Velocity"), commands(typeOf("Velocity")).back().payload());
    QCOMPARE(v.value("v"), 0.0);
    QCOMPARE(v.value("w"), 0.0);
  }

 private slots:
  void init() {
    CoordinatorOptions o;
    o.silentAfterMs = 600;
    team_ = std::make_unique<cairn::testing::ScriptedTeam>();
    QCOMPARE(team_->start(layout_, o), QString());
    pty_ = &team_->pty;
    coordinator_ = team_->coordinator.get();
    TourControllerOptions t;
    t.poseCorrection = false;
    tours_ = std::make_unique<TourController>(coordinator_, t);
  }
  void cleanup() {
    tours_.reset();
    team_.reset();
  }

  // A BootUp with a new boot count in the middle of the tour: interrupted at waypoint 1 of
  // 3, not re-sent (the robot's list and odometry frame are gone), the robot stopped; the
  // new boot's navigation reports (an empty list) do not move the tour on.
  void aRobotThatRestartsMidTourIsStoppedNotSentTheRestInItsOldFrame() {
    QSignalSpy interrupted(tours_.get(), &TourController::tourInterrupted);
    QSignalSpy resent(tours_.get(), &TourController::tourResent);
    driveToTheFirstWaypoint();
    const int modes = int(commands(typeOf("Mode")).size());
    send("BootUp", bootUp(2));
    QTRY_COMPARE(interrupted.count(), 1);
    QCOMPARE(interrupted.at(0).at(0).toInt(), int(kRobot));
    const QString why = interrupted.at(0).at(2).toString();
    QVERIFY2(why.contains(QLatin1String("restarted")) && why.contains(QLatin1String("boot 2")) &&
                 why.contains(QLatin1String("waypoint 1 of 3")),
             qPrintable(why));
    checkToldToStop(modes);
    navigation(0, 0);
    send("BootUp", bootUp(2));  // the same boot heard again: nothing more
    QTest::qWait(200);
    const TourProgress p = tours_->tourProgress(kRobot);
    QVERIFY(p.interrupted);
    QVERIFY(!p.finished);
    QCOMPARE(p.reached, 1);
    QCOMPARE(p.uploads, 1);
    QCOMPARE(commands(typeOf("Waypoints")).size(), 1);
    QCOMPARE(resent.count(), 0);
    QCOMPARE(interrupted.count(), 1);
    // The operator's new tour is driven as usual.
    QCOMPARE(tours_->sendTour(kRobot, {{3, 0, 0}}), QString());
    QVERIFY(!tours_->tourProgress(kRobot).interrupted);
    QTRY_COMPARE(commands(typeOf("Waypoints")).size(), 2);
  }

  // A robot that stops talking mid-tour is shown silent by the coordinator, and its tour
  // is interrupted and the robot told to stop (the link may still carry commands one way).
  // Heard again, it is no longer silent, but its tour stays interrupted.
  void aRobotThatFallsSilentMidTourIsStoppedAndMarked() {
    QSignalSpy silent(coordinator_, &Coordinator::robotSilent);
    QSignalSpy heard(coordinator_, &Coordinator::robotHeardAgain);
    QSignalSpy interrupted(tours_.get(), &TourController::tourInterrupted);
    driveToTheFirstWaypoint();
    const int modes = int(commands(typeOf("Mode")).size());
    QElapsedTimer quiet;
    quiet.start();
    QTRY_COMPARE_WITH_TIMEOUT(silent.count(), 1, 3000);
    QVERIFY2(quiet.elapsed() >= 500, qPrintable(QString::number(quiet.elapsed())));
    QVERIFY(coordinator_->robot(kRobot)->silent);
    QTRY_COMPARE(interrupted.count(), 1);
    QVERIFY2(interrupted.at(0).at(2).toString().contains(QLatin1String("silent")),
             qPrintable(interrupted.at(0).at(2).toString()));
    checkToldToStop(modes);
    navigation(2, 3);
    QTRY_COMPARE(heard.count(), 1);
    QVERIFY(!coordinator_->robot(kRobot)->silent);
    QVERIFY(tours_->tourProgress(kRobot).interrupted);
    QCOMPARE(tours_->tourProgress(kRobot).reached, 1);  // reports after the stop do not count
    QCOMPARE(commands(typeOf("Waypoints")).size(), 1);
  }

  // The real firmware: cairn-robot holds the tour (its waypoint module reports 3 waypoints
  // in autonomous mode), is stopped and started again mid-tour, and boots with boot count
  // + 1, in manual mode with an empty list. The controller interrupts the tour and sends
  // none of it again; the robot, asked afterwards, holds no tour and drives nowhere.
  void theRealFirmwareRestartedMidTourIsLeftStopped() {
    if (const QString problem = testing::robotProgramProblem(); !problem.isEmpty()) QSKIP(qPrintable(problem));
    testing::TeamHarness team(9, {"--seed", "3"});
    QCOMPARE(team.start(), QString());
    TourControllerOptions t;
    t.poseCorrection = false;
    TourController tours(team.coordinator(), t);
    QSignalSpy interrupted(&tours, &TourController::tourInterrupted);
    int waypointUploads = 0;
    connect(team.coordinator(), &Coordinator::commandSent, this,
            [&](uint8_t, const Packet &p) { waypointUploads += p.type == typeOf("Waypoints"); });
    QHash<quint64, RequestResult> results;
    connect(team.coordinator(), &Coordinator::requestFinished, this, [&](const RequestResult &r) { results.insert(r.id, r); });
    auto navigationData = [&]() -> DecodedPayload {
      const quint64 id = team.coordinator()->requestModuleData(9, uint8_t(layout_->moduleByName("waypoint_navigation")->id));
      if (!QTest::qWaitFor([&] { return results.contains(id); }, 5000) || !results.value(id).ok) return {};
      return results.value(id).settings;
    };
    team.startLink();
    QTRY_VERIFY_WITH_TIMEOUT(team.coordinator()->robot(9) && team.coordinator()->robot(9)->bootCount >= 0, 10000);
    const int boot = team.coordinator()->robot(9)->bootCount;
    tours.setTour(9, {{4, 0, 0}, {4, 4, 1.57}, {0, 4, 3.14}});  // metres away: still driving when it restarts
    QTRY_VERIFY_WITH_TIMEOUT(tours.tourProgress(9).uploads == 1, 5000);
    const DecodedPayload before = navigationData();
    QCOMPARE(before.value("count", -1), 3.0);
    QCOMPARE(before.value("mode", -1), double(ControlMode::Autonomous));

    QVERIFY(team.robot().stop(5000));
    QCOMPARE(team.robot().start(), QString());
    QTRY_VERIFY_WITH_TIMEOUT(team.coordinator()->robot(9)->bootCount == boot + 1, 10000);
    QTRY_COMPARE_WITH_TIMEOUT(interrupted.count(), 1, 5000);
    const QString why = interrupted.at(0).at(2).toString();
    // Quiet for longer than silentAfterMs on a loaded machine, the robot may be stopped for
    // its silence first; either way the tour is interrupted once.
    QVERIFY2(why.contains(QLatin1String("restarted")) || why.contains(QLatin1String("fell silent")), qPrintable(why));
    const DecodedPayload after = navigationData();
    QCOMPARE(after.value("count", -1), 0.0);
    QCOMPARE(after.value("mode", -1), double(ControlMode::Manual));
    QTest::qWait(300);
    QCOMPARE(waypointUploads, 1);
    QVERIFY(tours.tourProgress(9).interrupted);
    QCOMPARE(interrupted.count(), 1);
    QVERIFY(team.stop(3000));
  }

  // A finished tour is not interrupted by a later restart or silence.
  void aFinishedTourIsLeftAlone() {
    QSignalSpy interrupted(tours_.get(), &TourController::tourInterrupted);
    driveToTheFirstWaypoint();
    navigation(3, 3);
    QTRY_VERIFY(tours_->tourProgress(kRobot).finished);
    send("BootUp", bootUp(2));
    QTRY_VERIFY(coordinator_->robot(kRobot)->bootCount == 2);
    QTest::qWait(900);  // silent by now, too
    QCOMPARE(interrupted.count(), 0);
    QCOMPARE(commands(typeOf("Velocity")).size(), 0);
  }

  void aBumperContactOnTheTourBacksOffAndGoesOn() {
    driveToTheFirstWaypoint();
    const int modes = int(commands(typeOf("Mode")).size()), lists = int(commands(typeOf("Waypoints")).size());
    QSignalSpy backing(tours_.get(), &TourController::backingOff);
    send("Error", {{"module", {8}}, {"code", {5}}, {"detail", {1}}});  // the front bumper
    QTRY_COMPARE(backing.size(), 1);
    QTRY_COMPARE(int(commands(typeOf("Velocity")).size()), 1);
    QCOMPARE(int(commands(typeOf("Mode")).back().payload()[0]), int(ControlMode::Manual));
    const auto back = decodePayload(*layout_->findByName("Velocity"), commands(typeOf("Velocity")).back().payload());
    QCOMPARE(back.value("v"), -0.1);
    QCOMPARE(back.value("w"), 0.0);
    // A second contact while backing off starts no second back-off.
    send("Error", {{"module", {8}}, {"code", {5}}, {"detail", {1}}});
    // Then: stopped, the rest of the tour (waypoints 1 and 2) again, autonomous. The robot
    // keeps reporting meanwhile (the test's coordinator calls it silent after 0.6 s).
    for (int i = 0; i < 20 && int(commands(typeOf("Waypoints")).size()) < lists + 1; ++i) {
      navigation(1, 3);
      QTest::qWait(200);
    }
    QCOMPARE(int(commands(typeOf("Waypoints")).size()), lists + 1);
    QTRY_COMPARE(int(commands(typeOf("Mode")).size()), modes + 2);
    QCOMPARE(int(commands(typeOf("Mode")).back().payload()[0]), int(ControlMode::Autonomous));
    QCOMPARE(int(commands(typeOf("Velocity")).size()), 2);
    QCOMPARE(decodePayload(*layout_->findByName("Velocity"), commands(typeOf("Velocity")).back().payload()).value("v"), 0.0);
    QCOMPARE(backing.size(), 1);
    QCOMPARE(tours_->tourProgress(kRobot).backOffs, 1);
    QCOMPARE(tours_->tourProgress(kRobot).listStart, 1);
    // Other errors are not contacts.
    send("Error", {{"module", {8}}, {"code", {4}}, {"detail", {0}}});
    QTest::qWait(200);
    QCOMPARE(backing.size(), 1);
  }
};

QTEST_GUILESS_MAIN(TestTourController)
#include "test_tour_controller.moc"
