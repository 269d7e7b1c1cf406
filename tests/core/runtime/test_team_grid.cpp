// The team's online grid follows SLAM's corrections (issue 15): a robot drives 4 m along a
// wall while its dead reckoning drifts sideways (5 cm per metre), so every scan puts the
// wall a little further off; then SLAM's correction jumps back to the truth. With
// re-insertion, the scans since the last jump move by their share of the jump and the
// wall lies where it is along its whole length; without, it stays smeared. A correction
// that moves the robot less than the tolerances moves nothing, and scans older than the
// window stay where they were put.

#include "protocol/layout_loader.h"
#include "runtime/team_grid.h"
#include "team/coordinator.h"

#include <QtTest>

#include <cmath>

using namespace cairn;
using namespace cairn::runtime;

namespace {

constexpr double kWallY = 2.0;
constexpr double kDrift = 0.05;  // metres sideways per metre driven

// A robot on y = 0 facing +x sees the wall y = kWallY: 181 beams over ±90°, to 8 m.
LaserScan scanAt(double timeS) {
  LaserScan s;
  s.robot = 1;
  s.angleMin = -M_PI / 2;
  s.angleStep = M_PI / 180;
  s.receivedAt = timeS;
  for (int b = 0; b <= 180; ++b) {
    const double a = s.angleMin + b * s.angleStep;
    const double r = std::sin(a) > 0.05 ? kWallY / std::sin(a) : NAN;
    s.ranges.push_back(r < 8.0 ? r : NAN);
  }
  return s;
}

struct Drive {
  Coordinator coordinator{builtinRobotLayout()};
  GridPose now;  // what the pose source gives
  TeamGrid grid;

  explicit Drive(TeamGridOptions options)
      : grid(
            &coordinator, [this](int) { return std::optional<GridPose>(now); },
            [&] {
              options.min = {-1.0, -1.0};
              options.max = {6.0, 3.0};
              return options;
            }()) {}

  // Drives from x0 to x1 in 5 cm steps, a scan each, the correction left as it is; dead
  // reckoning drifts by kDrift per metre from x = 0.
  void drive(double x0, double x1, double *timeS) {
    for (double x = x0; x <= x1 + 1e-9; x += 0.05) {
      now.odometry = {x, kDrift * x, 0.0};
      emit coordinator.laserScanReceived(scanAt(*timeS));
      *timeS += 0.1;
    }
  }

  // How far the wall's occupied cells lie from the true wall, on average over the columns
  // x0…x1 (each scan sees the whole wall, so a drifted one thickens it rather than moves it).
  double wallError(double x0, double x1) const {
    const maps::OccupancyGrid g = grid.occupancy();
    double sum = 0;
    int columns = 0;
    for (double x = x0; x <= x1; x += 0.05) {
      double offsets = 0;
      int cells = 0;
      for (double y = 1.0; y <= 3.0; y += 0.05) {
        const auto c = g.cellAt({x, y});
        if (!c || g.at(*c) != maps::CellState::Occupied) continue;
        offsets += std::abs(g.cellCentre(*c).y - kWallY);
        ++cells;
      }
      if (cells) {
        sum += offsets / cells;
        ++columns;
      }
    }
    return columns ? sum / columns : INFINITY;
  }
};

}  // namespace

class TestTeamGrid : public QObject {
  Q_OBJECT
 private slots:
  void aJumpMovesTheScansSinceTheLastOne() {
    double error[2] = {0, 0};
    long reinserted[2] = {0, 0};
    for (const bool reinsert : {true, false}) {
      TeamGridOptions options;
      options.reinsertOnJump = reinsert;
      Drive d(options);
      double t = 100.0;
      d.drive(0.0, 4.0, &t);
      // SLAM finds the robot 0.2 m off: the correction takes the drift back out.
      d.now.correction = {0.0, -kDrift * 4.0, 0.0};
      emit d.coordinator.laserScanReceived(scanAt(t));
      error[reinsert] = d.wallError(0.5, 4.0);
      reinserted[reinsert] = d.grid.counters().scansReinserted;
      QCOMPARE(d.grid.counters().jumps, 1L);  // seen either way
    }
    qInfo("wall cells off the true wall: %.4f m with re-insertion (%ld scans moved), %.4f m without", error[1], reinserted[1],
          error[0]);
    // The wall is where it is (within a cell) with re-insertion; 5 cm per metre off without.
    QVERIFY2(error[1] < 0.03, qPrintable(QString::number(error[1])));
    QVERIFY2(error[0] > 0.06, qPrintable(QString::number(error[0])));
    QVERIFY(reinserted[1] > 50);
    QCOMPARE(reinserted[0], 0L);
  }

  void aSmallCorrectionMovesNothing() {
    TeamGridOptions options;
    options.reinsertOnJump = true;
    Drive d(options);
    double t = 0.0;
    d.drive(0.0, 1.0, &t);
    d.now.correction = {0.005, -0.01, 0.002};  // 1.1 cm, 0.11°: within the tolerances
    emit d.coordinator.laserScanReceived(scanAt(t));
    QCOMPARE(d.grid.counters().jumps, 0L);
    QCOMPARE(d.grid.counters().scansReinserted, 0L);
  }

  void scansBeforeTheWindowStay() {
    TeamGridOptions options;
    options.reinsertOnJump = true;
    options.reinsertWindowS = 5.0;  // 50 scans at 10 Hz
    Drive d(options);
    double t = 0.0;
    d.drive(0.0, 4.0, &t);  // 81 scans
    d.now.correction = {0.0, -kDrift * 4.0, 0.0};
    emit d.coordinator.laserScanReceived(scanAt(t));
    QCOMPARE(d.grid.counters().jumps, 1L);
    // Only the last 5 s of scans may move, and not the first of them (its share is 0).
    QVERIFY2(d.grid.counters().scansReinserted > 20 && d.grid.counters().scansReinserted <= 51,
             qPrintable(QString::number(d.grid.counters().scansReinserted)));
  }
};

QTEST_GUILESS_MAIN(TestTeamGrid)
#include "test_team_grid.moc"
