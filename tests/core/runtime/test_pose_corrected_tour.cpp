// Navigation on the SLAM-corrected pose, end to end: one real cairn-robot (over a
// pseudo-terminal, its true pose written by --truth) with a large systematic wheel error
// drives down the office corridor and through a door to a waypoint in the room behind
// it. With the team runtime's map→odometry correction the robot must report arriving
// there with its true position within tolerance of the waypoint; driven by dead
// reckoning alone (the same robot, seed and tour) it must end up clearly farther from it.
// Plus the pose-composition helpers the correction is built from.
#include "slam/pose_composition.h"
#include "office_door_scenario.h"
#include "runtime/scenario.h"
#include "runtime/scenario_run.h"

#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using namespace cairn::runtime;

namespace {
// Start in the corridor facing west; the last waypoint is in the room north of the door at x = 2.45.
const QString kName = QStringLiteral("door-drift");
constexpr double kTolerance = 0.25;  // [m] the true position at arrival, a robot's radius-ish

ScenarioRunResult drive(const Scenario &scenario, bool correction, const QString &db) {
  ScenarioRunOptions options;
  options.scenario = scenario;
  options.duration = 80.0;  // real time; the run ends once the tour is done
  options.databaseUri = db;
  options.poseCorrection = correction;
  options.stopWhenToursFinished = true;
  return runScenario(options);
}
}  // namespace

class TestPoseCorrectedTour : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  void composition() {
    using namespace cairn::slam;
    const Eigen::Vector3d a(1.0, 2.0, 0.5), b(-0.3, 0.7, 2.9);
    const Eigen::Vector3d ab = composePoses(a, b);
    QVERIFY((relativePose(a, ab) - b).cwiseAbs().maxCoeff() < 1e-12);       // a⁻¹ ⊕ (a ⊕ b) = b
    QVERIFY(composePoses(a, invertPose(a)).cwiseAbs().maxCoeff() < 1e-12);  // a ⊕ a⁻¹ = 0
    QVERIFY((composePoses(invertPose(a), ab) - b).cwiseAbs().maxCoeff() < 1e-12);
    QVERIFY(std::abs(ab.z() - normaliseAngle(3.4)) < 1e-12);  // angles wrapped
    // The correction C = S ⊕ D⁻¹ maps the odometry pose D onto the SLAM pose S.
    const Eigen::Vector3d s(4.0, 6.1, 3.0), d(3.2, -0.4, -0.2);
    QVERIFY((composePoses(composePoses(s, invertPose(d)), d) - s).cwiseAbs().maxCoeff() < 1e-12);
  }

  void correctedTourReachesTheRoomBehindTheDoor() {
    if (const QString problem = cairn::testing::simulateWithRobotProgram(); !problem.isEmpty()) QSKIP(qPrintable(problem));
    QString error;
    const auto scenario = cairn::testing::officeDoorScenario(kName, 5, 80, &error);
    QVERIFY2(scenario, qPrintable(error));
    QTemporaryDir dir;
    QVERIFY(dir.isValid());

    const ScenarioRunResult with = drive(*scenario, true, dir.filePath(QStringLiteral("with.sqlite")));
    QVERIFY2(with.ok, qPrintable(with.error));
    const cairn::eval::RobotFigures &c = with.report.robots.at(1);
    qInfo("with correction: %d/%d waypoints, arrival errors %s m, end %.3f m from the goal, %d uploads, ATE %.3f m",
          c.waypointsReached, c.waypoints, qPrintable([&] {
            QStringList l;
            for (double e : c.waypointErrors) l << QString::number(e, 'f', 3);
            return l.join(' ');
          }()),
          c.finalGoalDistance, c.uploads, c.ateRmse);
    QVERIFY2(c.tourFinished, "with correction the robot did not finish its tour");
    QCOMPARE(int(c.waypointErrors.size()), 2);
    QVERIFY2(c.waypointErrors.back() < kTolerance, qPrintable(QString::number(c.waypointErrors.back())));
    QVERIFY2(c.uploads > 1, "the correction never changed enough to re-send the tour: no drift to correct?");

    const ScenarioRunResult without = drive(*scenario, false, dir.filePath(QStringLiteral("without.sqlite")));
    QVERIFY2(without.ok, qPrintable(without.error));
    const cairn::eval::RobotFigures &u = without.report.robots.at(1);
    qInfo("without correction: %d/%d waypoints, end %.3f m from the goal, %d uploads, dead-reckoning ATE %.3f m",
          u.waypointsReached, u.waypoints, u.finalGoalDistance, u.uploads, u.deadReckoningAteRmse);
    QCOMPARE(u.uploads, 1);
    // Where it believed it arrived (or stuck, at the end), it is farther from the goal.
    const double uncorrected = u.tourFinished && !u.waypointErrors.empty() ? u.waypointErrors.back() : u.finalGoalDistance;
    QVERIFY2(uncorrected > kTolerance && uncorrected > 2.0 * c.waypointErrors.back(),
             qPrintable(QString("without correction %1 m, with %2 m").arg(uncorrected).arg(c.waypointErrors.back())));
  }
};

QTEST_GUILESS_MAIN(TestPoseCorrectedTour)
#include "test_pose_corrected_tour.moc"
