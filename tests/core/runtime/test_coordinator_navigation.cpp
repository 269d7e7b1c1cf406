// Tours for robots without a waypoint module (issue 18): a robot behind a `usarsim:` link to
// the built-in Gamebots server — its boot-up names no waypoint module — is steered by the
// coordinator with the firmware's own three-phase controller. A tour through the tour
// controller is driven to its end (the arrival error against the server's true pose is
// printed), manual mode stops it, the operator's velocity holds it off in semi-autonomous
// mode, and a list longer than the module holds is refused. (A
// robot that has the module is left to it: test_tour_controller.)
#include <QtTest>

#include <cmath>

#include "gamebots/server.h"
#include "links/link.h"
#include "protocol/layout_loader.h"
#include "runtime/coordinator_navigation.h"
#include "runtime/tour_controller.h"
#include "team/coordinator.h"

using namespace cairn;
using namespace cairn::runtime;

namespace {
sim::World officeWorld() {
  auto loaded = sim::World::load(CAIRN_SOURCE_DIR "/resources/maps/office.xml");
  if (!loaded) qFatal("%s", loaded.error().c_str());
  return std::move(loaded).value();
}

/// The server, a usarsim link spawning robot 3 at (3, 6) facing +x, and a coordinator on it.
struct UsarsimTeam {
  gamebots::Server server{officeWorld(), gamebots::defaultRobotClasses(),
                          gamebots::ServerOptions{QHostAddress::LocalHost, 0, 10, 2.0, 1.0, 9}};
  Coordinator coordinator{builtinRobotLayout()};
  std::unique_ptr<Link> link;

  QString start() {
    QString error;
    if (!server.listen(&error)) return error;
    auto settings = LinkSettings::fromUri(QStringLiteral("usarsim:127.0.0.1:%1?robots=3@3,6,0").arg(server.port()), &error);
    if (!settings) return error;
    link = std::make_unique<Link>(*settings);
    coordinator.addLink(link.get());
    link->start();
    return {};
  }
  Eigen::Vector2d truePosition() const {
    const sim::Robot *r = server.robotNamed("Cairn3");
    return r ? Eigen::Vector2d(r->pose().x, r->pose().y) : Eigen::Vector2d(NAN, NAN);
  }
};
}  // namespace

class TestCoordinatorNavigation : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    qRegisterMetaType<DecodedReport>();
    qRegisterMetaType<cairn::LaserScan>();
  }

  void aUsarsimRobotDrivesATourToItsEnd() {
    UsarsimTeam team;
    QCOMPARE(team.start(), QString());
    TourController tours(&team.coordinator, TourControllerOptions{});
    tours.setTimeOrigin(QDateTime::currentMSecsSinceEpoch());
    tours.setStartPose(3, {3.0, 6.0, 0.0});  // the spawn pose: its odometry frame in the world
    QSignalSpy reached(&tours, &TourController::waypointReached);
    QSignalSpy refused(&tours, &TourController::commandRefused);
    // Along the corridor and back a little: turns on the spot and straight legs.
    const QList<ScenarioWaypoint> tour{{4.5, 6.0, 0.0}, {4.5, 6.6, M_PI / 2}, {3.5, 6.6, M_PI}};
    tours.setTour(3, tour);
    QTRY_VERIFY_WITH_TIMEOUT(team.coordinator.robot(3) && team.coordinator.robot(3)->bootCount >= 0, 5000);
    QVERIFY(tours.coordinatorNavigation().serves(3));
    QTRY_VERIFY_WITH_TIMEOUT(tours.tourProgress(3).finished, 60000);
    QCOMPARE(refused.count(), 0);
    QCOMPARE(reached.count(), 3);
    QCOMPARE(tours.tourProgress(3).uploads, 1);  // no SLAM here: no correction to re-send for
    const CoordinatorNavigationState s = tours.coordinatorNavigation().state(3);
    QCOMPARE(s.index, 3);
    QCOMPARE(s.count, 3);
    QCOMPARE(s.phase, 0);
    QVERIFY(s.velocityCommands > 20);
    // Where the simulated robot truly stands, against the last waypoint: its odometry drifts
    // little over 3 m, and the module stops within its 5 cm position tolerance.
    QTest::qWait(500);  // the zero velocity has reached the server
    const double error = (team.truePosition() - Eigen::Vector2d(tour.back().x, tour.back().y)).norm();
    qInfo("arrival error of the usarsim robot at the tour's end: %.3f m after %ld velocity commands", error, s.velocityCommands);
    QVERIFY2(error < 0.15, qPrintable(QString::number(error)));
    const Eigen::Vector2d here = team.truePosition();
    QTest::qWait(700);
    QVERIFY((team.truePosition() - here).norm() < 0.01);  // and it stays there
  }

  void manualModeStopsTheTourAndLongListsAreRefused() {
    UsarsimTeam team;
    QCOMPARE(team.start(), QString());
    TourController tours(&team.coordinator, TourControllerOptions{});
    tours.setTimeOrigin(QDateTime::currentMSecsSinceEpoch());
    tours.setStartPose(3, {3.0, 6.0, 0.0});
    QTRY_VERIFY_WITH_TIMEOUT(team.coordinator.robot(3) && team.coordinator.robot(3)->bootCount >= 0, 5000);
    QCOMPARE(tours.sendTour(3, {{6.0, 6.0, 0.0}}), QString());
    QCOMPARE(tours.sendMode(3, ControlMode::Autonomous), QString());
    QTRY_VERIFY_WITH_TIMEOUT((team.truePosition() - Eigen::Vector2d(3.0, 6.0)).norm() > 0.3, 20000);
    QCOMPARE(tours.sendMode(3, ControlMode::Manual), QString());
    const long commands = tours.coordinatorNavigation().state(3).velocityCommands;
    QTest::qWait(500);
    const Eigen::Vector2d stopped = team.truePosition();
    QTest::qWait(800);
    QVERIFY2((team.truePosition() - stopped).norm() < 0.01, "the robot kept driving in manual mode");
    QCOMPARE(tours.coordinatorNavigation().state(3).velocityCommands, commands);
    QVERIFY(!tours.tourProgress(3).finished);

    // Semi-autonomous: the operator's fresh velocity holds the controller off, as on the
    // firmware; once it is older than the velocity timeout the tour goes on.
    QCOMPARE(tours.sendMode(3, ControlMode::SemiAutonomous), QString());
    QTRY_VERIFY_WITH_TIMEOUT(tours.coordinatorNavigation().state(3).velocityCommands > commands, 3000);
    QTimer teleop;
    connect(&teleop, &QTimer::timeout, this, [&] { team.coordinator.sendVelocity(3, 0.0, 0.0); });
    teleop.start(100);
    QTest::qWait(300);
    const long heldAt = tours.coordinatorNavigation().state(3).velocityCommands;
    QTest::qWait(800);
    QCOMPARE(tours.coordinatorNavigation().state(3).velocityCommands, heldAt);
    teleop.stop();
    QTRY_VERIFY_WITH_TIMEOUT(tours.coordinatorNavigation().state(3).velocityCommands > heldAt, 3000);

    // A list longer than the module's is refused whole, with the reason.
    QList<ScenarioWaypoint> tooMany;
    for (int i = 0; i <= CoordinatorNavigation::maxWaypoints(); ++i) tooMany.append({3.0 + 0.01 * i, 6.0, 0.0});
    const QString why = tours.sendTour(3, tooMany);
    QVERIFY2(why.contains(QStringLiteral("more than the 64")), qPrintable(why));
  }
};

QTEST_MAIN(TestCoordinatorNavigation)
#include "test_coordinator_navigation.moc"
