// Localization against a prior line map (issue 7): the office's line map
// (resources/maps/office_lines.xml) loaded through core/maps' reader into a PriorMap, a
// simulated robot (core/sim) with strongly drifting odometry driving a tour through a door and
// along the corridor, and three estimates compared with the ground truth: dead reckoning,
// EKF-SLAM without the prior, and localization against the prior (map fixed, pose estimated).
// The localized pose must stay within a bound all the way while the map's lines do not move
// and never enter the filter's state. Also: the frame shift of the file, and broken files.
#include "slam/ekf_slam.h"
#include "slam/laser_line_extractor.h"
#include "slam/prior_map.h"
#include "runtime/prior_map_file.h"
#include "eval/trajectory_metrics.h"

#include "maps/line_map_format.h"
#include "sim/simulator.h"

#include <QTemporaryDir>
#include <QTest>

#include <cmath>
#include <fstream>
#include <numbers>

using namespace cairn;

namespace {

const std::string kOfficeLines = std::string(CAIRN_SOURCE_DIR) + "/resources/maps/office_lines.xml";

struct RunFigures {
  eval::TrajectoryErrors deadReckoning, slamOnly, localized;
  double worstLocalizedError = 0.0;  ///< [m] largest position error of the localized pose
  double finalDeadReckoningError = 0.0;
  int scans = 0, scansWithMatches = 0;
  int featuresInLocalizer = -1;
  long failedUpdates = 0, consistencyFailures = 0;
};

RunFigures driveTheOffice(const slam::PriorMap &prior) {
  RunFigures fig;
  auto lineMap = maps::readLineMapFile(kOfficeLines);
  if (!lineMap) return fig;
  sim::Simulator simulator(sim::World::fromLineMap(lineMap.value()));
  sim::RobotOptions ro;
  ro.start = {1.0, 6.0, 0.0};
  ro.seed = 21;
  // Far worse wheels than the scenario's: dead reckoning drifts by metres over the tour.
  ro.body.leftWheelError = 0.012;
  ro.body.rightWheelError = -0.012;
  ro.body.wheelBaseError = 0.02;
  sim::Robot &robot = simulator.addRobot(ro);
  robot.setScheduledReadings(false);

  slam::EkfSlamOptions fo;
  fo.motion.distanceVariancePerMetre = 0.004;
  fo.motion.headingVariancePerMetre = 0.01;
  fo.motion.headingVariancePerRadian = 0.01;
  slam::EkfSlam slamOnly(fo), localizer(fo);
  const Eigen::Vector3d start(ro.start.x, ro.start.y, ro.start.theta);
  const Eigen::Matrix3d P0 = Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal();
  slamOnly.addRobot(1, start, P0);
  localizer.addRobot(1, start, P0);
  slam::LaserLineExtractor extractor;

  const std::vector<Eigen::Vector2d> tour{{2.45, 6.0}, {2.45, 9.3}, {2.45, 6.0}, {10.0, 6.0}, {18.0, 6.0}, {8.0, 6.0}};
  std::size_t next = 0;
  // The simulator's odometry starts at the start pose: it is the dead-reckoning estimate.
  const sim::OdometryReading o0 = robot.odometry();
  Eigen::Vector3d lastOdometry(o0.x, o0.y, o0.theta);
  double lastTime = 0.0;
  std::vector<eval::PoseSample> dr, so, lo;
  const double scanPeriod = 0.2;
  double nextScan = scanPeriod;
  while (next < tour.size() && simulator.time() < 400.0) {
    const sim::Pose2D &truth = robot.pose();
    const Eigen::Vector2d d = tour[next] - Eigen::Vector2d(truth.x, truth.y);
    if (d.norm() < 0.15) {
      ++next;
      continue;
    }
    // Steered by the true pose: the test is about the estimate, not the controller.
    const double err = std::remainder(std::atan2(d.y(), d.x()) - truth.theta, 2 * std::numbers::pi);
    robot.setVelocity(std::abs(err) < 0.3 ? std::min(0.5, d.norm()) : 0.0, std::clamp(2.0 * err, -1.0, 1.0));
    simulator.step();
    if (simulator.time() + 1e-9 < nextScan) continue;
    nextScan += scanPeriod;
    const sim::OdometryReading o = robot.odometry();
    const Eigen::Vector3d odo(o.x, o.y, o.theta);
    for (const auto &u : slam::incrementsBetween(lastOdometry, odo, simulator.time() - lastTime)) {
      slamOnly.predict(1, u, simulator.time());
      localizer.predict(1, u, simulator.time());
    }
    lastOdometry = odo;
    lastTime = simulator.time();
    const sim::LaserScan scan = robot.laserScan();
    const std::vector<double> ranges(scan.ranges.begin(), scan.ranges.end());
    std::vector<slam::LineObservation> obs;
    for (const auto &l : extractor.extract(ranges, scan.angleMin, scan.angleStep))
      obs.push_back(slam::toLineObservation(l, 0.05, 0.03));
    if (!obs.empty()) {
      slamOnly.observeLines(1, simulator.time(), obs);
      const slam::PriorMapOutcome out = prior.localize(localizer, 1, obs);
      fig.scansWithMatches += out.matched > 0;
    }
    ++fig.scans;
    const Eigen::Vector3d t(truth.x, truth.y, truth.theta);
    const Eigen::Vector3d drPose = odo;
    dr.push_back({simulator.time(), drPose, t, Eigen::Matrix3d::Zero()});
    so.push_back({simulator.time(), slamOnly.robotPose(1), t, slamOnly.robotCovariance(1)});
    lo.push_back({simulator.time(), localizer.robotPose(1), t, localizer.robotCovariance(1)});
    fig.worstLocalizedError = std::max(fig.worstLocalizedError, (localizer.robotPose(1).head<2>() - t.head<2>()).norm());
    fig.finalDeadReckoningError = (drPose.head<2>() - t.head<2>()).norm();
  }
  fig.deadReckoning = eval::evaluateTrajectory(dr, 5.0);
  fig.slamOnly = eval::evaluateTrajectory(so, 5.0);
  fig.localized = eval::evaluateTrajectory(lo, 5.0);
  fig.featuresInLocalizer = localizer.featureCount();
  fig.failedUpdates = localizer.statistics().failedUpdates;
  fig.consistencyFailures = localizer.statistics().consistencyFailures;
  return fig;
}

}  // namespace

class TestSlamPriorMap : public QObject {
  Q_OBJECT
 private slots:
  void fileFrameIsThePlansBottomLeftCorner() {
    std::string error;
    const auto prior = slam::loadPriorMap(kOfficeLines, &error);
    QVERIFY2(prior, error.c_str());
    QVERIFY(prior->lines().size() > 10);
    // The first LINE of the file: y = -5.79 in the centre frame of a 20 × 12 m plan → y = 0.21.
    const slam::PriorLine &first = prior->lines().front();
    QVERIFY(std::abs(first.line(0) - 0.21) < 1e-9);
    QVERIFY(std::abs(first.line(1) - std::numbers::pi / 2) < 1e-9);
    QVERIFY(std::abs(first.segment.a.y() - 0.21) < 1e-9 && std::abs(first.segment.a.x() - 10.11) < 1e-9);
    // Every end point lies on its line after the shift.
    for (const auto &l : prior->lines())
      for (const Eigen::Vector2d &p : {l.segment.a, l.segment.b})
        QVERIFY(std::abs(p.x() * std::cos(l.line(1)) + p.y() * std::sin(l.line(1)) - l.line(0)) < 0.011);
    const auto centred = slam::loadPriorMap(kOfficeLines, &error, true);
    QVERIFY(centred && std::abs(centred->lines().front().line(0) - 5.79) < 1e-9);
  }

  void brokenFilesSayWhatIsWrong() {
    QTemporaryDir dir;
    std::string error;
    QVERIFY(!slam::loadPriorMap(dir.filePath("missing.xml").toStdString(), &error));
    QVERIFY2(error.find("missing.xml") != std::string::npos, error.c_str());
    const std::string empty = dir.filePath("empty.xml").toStdString();
    std::ofstream(empty)
        << "<?xml version=\"1.0\"?>\n<LINEMAP version=\"1\">\n"
           "  <FRAME origin=\"image-centre\" units=\"m\" imageWidth=\"10\" imageHeight=\"10\" cmPerPixel=\"1\"/>\n"
           "</LINEMAP>\n";
    QVERIFY(!slam::loadPriorMap(empty, &error));
    QVERIFY2(error.find("no LINE") != std::string::npos, error.c_str());
    const std::string broken = dir.filePath("broken.xml").toStdString();
    std::ofstream(broken)
        << "<?xml version=\"1.0\"?>\n<LINEMAP version=\"1\">\n"
           "  <FRAME origin=\"image-centre\" units=\"m\" imageWidth=\"10\" imageHeight=\"10\" cmPerPixel=\"1\"/>\n"
           "  <LINE rho=\"x\" theta=\"0\" x1=\"0\" y1=\"0\" x2=\"0\" y2=\"1\"/>\n</LINEMAP>\n";
    QVERIFY(!slam::loadPriorMap(broken, &error));
    QVERIFY2(error.find("line 4") != std::string::npos, error.c_str());
  }

  void localizationKeepsADriftingRobotOnTheMap() {
    std::string error;
    const auto prior = slam::loadPriorMap(kOfficeLines, &error);
    QVERIFY2(prior, error.c_str());
    const std::vector<slam::PriorLine> before = prior->lines();
    const RunFigures f = driveTheOffice(*prior);
    qInfo(
        "office tour, %d scans (%d with prior matches): ATE unaligned / aligned [m]: dead reckoning %.3f / %.3f, "
        "SLAM without prior %.3f / %.3f, localized against the prior %.3f / %.3f (worst %.3f m, NEES %.2f); "
        "dead reckoning ends %.2f m off",
        f.scans, f.scansWithMatches, f.deadReckoning.ateUnaligned, f.deadReckoning.ateAligned, f.slamOnly.ateUnaligned,
        f.slamOnly.ateAligned, f.localized.ateUnaligned, f.localized.ateAligned, f.worstLocalizedError, f.localized.neesMean,
        f.finalDeadReckoningError);
    QVERIFY2(f.scans > 300, "the tour was not driven");
    // The drift is real: without corrections the robot ends far off.
    QVERIFY2(f.finalDeadReckoningError > 0.5, "dead reckoning did not drift: the test would prove nothing");
    QVERIFY(f.scansWithMatches > f.scans * 8 / 10);
    QVERIFY2(f.worstLocalizedError < 0.25, "the localized pose left the bound");
    QVERIFY(f.localized.ateUnaligned < 0.1);
    QVERIFY(f.localized.ateUnaligned < f.deadReckoning.ateUnaligned / 3);
    // The map is fixed: nothing entered the filter's state and the prior lines did not move.
    QCOMPARE(f.featuresInLocalizer, 0);
    QCOMPARE(f.failedUpdates, 0L);
    QCOMPARE(f.consistencyFailures, 0L);
    QCOMPARE(prior->lines().size(), before.size());
    for (std::size_t i = 0; i < before.size(); ++i) {
      QCOMPARE(prior->lines()[i].line, before[i].line);
      QCOMPARE(prior->lines()[i].segment.a, before[i].segment.a);
    }
  }
};

QTEST_APPLESS_MAIN(TestSlamPriorMap)
#include "test_slam_prior_map.moc"
