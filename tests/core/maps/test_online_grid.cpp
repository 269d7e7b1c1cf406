// OnlineGrid (issue 15): scans cast in a synthetic room with known walls give known
// cells; ring sensors, mounts, re-insertion after a pose correction, hostile numbers,
// frontiers, and the simulator's own laser and ring in a grid world.
#include "maps/mapinfo_format.h"
#include "maps/online_grid.h"
#include "maps/planning_grid.h"
#include "sim/robot.h"
#include "sim/world.h"

#include <QtTest>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

using namespace cairn::maps;

namespace {

constexpr double kRes = 0.05;
constexpr double kDeg = std::numbers::pi / 180.0;

// An axis-aligned room whose walls run through cell centres, so a hit lies mid-cell.
struct Room {
  double x0 = 0.525, y0 = 0.525, x1 = 4.475, y1 = 4.475;
  // Distance from (x, y) inside the room along `a` to the first wall.
  double range(double x, double y, double a) const {
    const double c = std::cos(a), s = std::sin(a);
    double t = std::numeric_limits<double>::infinity();
    if (c > 1e-12) t = std::min(t, (x1 - x) / c);
    if (c < -1e-12) t = std::min(t, (x0 - x) / c);
    if (s > 1e-12) t = std::min(t, (y1 - y) / s);
    if (s < -1e-12) t = std::min(t, (y0 - y) / s);
    return t;
  }
  int col0() const { return int(std::floor(x0 / kRes)); }
  int col1() const { return int(std::floor(x1 / kRes)); }
  int row0() const { return int(std::floor(y0 / kRes)); }
  int row1() const { return int(std::floor(y1 / kRes)); }
  // The true grid on a cols × rows grid at the origin: walls occupied, inside free, outside unknown.
  OccupancyGrid truth(int cols, int rows) const {
    OccupancyGrid g(cols, rows, kRes, kRes);
    for (int r = row0(); r <= row1(); ++r)
      for (int c = col0(); c <= col1(); ++c)
        g.set(c, r, (c == col0() || c == col1() || r == row0() || r == row1()) ? CellState::Occupied : CellState::Free);
    return g;
  }
};

RangeSensor laser(double maxRange = 20.0, SensorMount mount = {}) { return {mount, laserModel(maxRange, 0.01)}; }

// A 360° scan at 0.5° in the sensor frame of `sensorPose` (the sensor's own world pose).
RangeScan roomScan(const Room &room, const RobotPose &sensorPose, double maxRange, std::mt19937 *rng = nullptr,
                   double sigma = 0.01) {
  RangeScan s;
  s.angleMin = -std::numbers::pi;
  s.angleStep = 0.5 * kDeg;
  std::normal_distribution<double> noise(0.0, sigma);
  for (int i = 0; i < 720; ++i) {
    double r = room.range(sensorPose.x, sensorPose.y, sensorPose.theta + s.angleMin + i * s.angleStep);
    if (rng) r += noise(*rng);
    s.ranges.push_back(r >= maxRange ? std::numeric_limits<float>::quiet_NaN() : float(r));
  }
  return s;
}

std::size_t differingCells(const OccupancyGrid &a, const OccupancyGrid &b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.cellCount(); ++i) n += a.cells()[i] != b.cells()[i];
  return n;
}

std::vector<int32_t> evidenceOf(const OnlineGrid &g) {
  std::vector<int32_t> e;
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c) e.push_back(g.evidence({c, r}));
  return e;
}

}  // namespace

class TestOnlineGrid : public QObject {
  Q_OBJECT
 private slots:
  void wallsOccupiedInteriorFreeOutsideUnknown() {
    const Room room;
    OnlineGrid grid(100, 100, kRes);
    for (const RobotPose p : {RobotPose{2.5, 2.5, 0.0}, RobotPose{1.2, 1.3, 0.3}, RobotPose{3.8, 1.2, -1.0},
                              RobotPose{1.1, 3.9, 2.0}, RobotPose{3.7, 3.6, 3.0}})
      QVERIFY(grid.insertScan(1, 0.0, p, laser(), roomScan(room, p, 20.0)));
    const OccupancyGrid g = grid.toOccupancyGrid();
    std::size_t wall = 0, wallOccupied = 0, inside = 0, insideFree = 0, insideOccupied = 0, outsideKnown = 0;
    for (int r = 0; r < g.rows(); ++r) {
      for (int c = 0; c < g.cols(); ++c) {
        const bool in = c > room.col0() && c < room.col1() && r > room.row0() && r < room.row1();
        const bool onWall = !in && c >= room.col0() && c <= room.col1() && r >= room.row0() && r <= room.row1();
        const CellState s = g.at(c, r);
        if (onWall) {
          ++wall;
          wallOccupied += s == CellState::Occupied;
        } else if (in) {
          ++inside;
          insideFree += s == CellState::Free;
          insideOccupied += s == CellState::Occupied;
        } else {
          outsideKnown += s != CellState::Unknown;
        }
      }
    }
    QCOMPARE(wall, std::size_t(4 * 79));
    QCOMPARE(wallOccupied, wall);
    QCOMPARE(insideOccupied, std::size_t(0));
    QVERIFY2(insideFree >= inside * 99 / 100, qPrintable(QString("free %1 of %2").arg(insideFree).arg(inside)));
    QCOMPARE(outsideKnown, std::size_t(0));

    const auto agreement = compareGrids(g, room.truth(100, 100));
    QVERIFY(agreement.ok());
    QVERIFY(agreement->seenShare() > 0.99);
    QCOMPARE(agreement->agreeing, agreement->seen);
  }

  void noReturnClearsWithoutHit() {
    for (const float r : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 0.0f, 2.0f, 7.5f}) {
      OnlineGrid grid(100, 100, kRes);
      RangeScan scan{0.0, 0.0, {r}};
      QVERIFY(grid.insertScan(1, 0.0, {1.025, 1.025, 0.0}, laser(2.0), scan));
      const OccupancyGrid g = grid.toOccupancyGrid();
      QCOMPARE(g.count(CellState::Occupied), std::size_t(0));
      // x from 1.025 to 3.025: columns 20 … 60 of row 20, nothing else.
      for (int c = 20; c <= 60; ++c) QCOMPARE(g.at(c, 20), CellState::Free);
      QCOMPARE(g.count(CellState::Free), std::size_t(41));
    }
    // A sensor told not to trust silence leaves the grid alone.
    OnlineGrid grid(100, 100, kRes);
    RangeSensor quiet = laser(2.0);
    quiet.model.noReturnClears = false;
    QVERIFY(grid.insertScan(1, 0.0, {1.025, 1.025, 0.0}, quiet, RangeScan{0.0, 0.0, {std::nanf("")}}));
    QCOMPARE(grid.toOccupancyGrid().count(CellState::Unknown), grid.cellCount());
  }

  void ultrasonicRingFillsRoom() {
    const Room room;
    const RangeSensorModel sonar = ultrasonicModel();
    OnlineGrid sonarGrid(100, 100, kRes), laserGrid(100, 100, kRes);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, sonar.sigma);
    int k = 0;
    for (double y = 0.9; y < 4.2; y += 0.3) {
      for (double x = 0.9; x < 4.2; x += 0.3, ++k) {
        const RobotPose pose{x, y, 0.37 * k};
        // Each sonar's echo is the nearest wall anywhere in its cone (sampled finely).
        RangeScan ring{0.0, 2.0 * std::numbers::pi / 8, {}};
        for (int i = 0; i < 8; ++i) {
          const double a = pose.theta + i * ring.angleStep;
          const double sx = x + sonar.originOffset * std::cos(a), sy = y + sonar.originOffset * std::sin(a);
          double best = std::numeric_limits<double>::infinity();
          for (int j = -10; j <= 10; ++j) best = std::min(best, room.range(sx, sy, a + j * sonar.halfAngle / 10));
          best += noise(rng);
          ring.ranges.push_back(best >= sonar.maxRange ? 0.0f : float(best));
        }
        QVERIFY(sonarGrid.insertScan(1, k, pose, {{}, sonar}, ring));
        if (k % 10 == 0) QVERIFY(laserGrid.insertScan(1, k, pose, laser(), roomScan(room, pose, 20.0, &rng)));
      }
    }
    const OccupancyGrid truth = room.truth(100, 100);
    const auto s = compareGrids(sonarGrid.toOccupancyGrid(), truth);
    const auto l = compareGrids(laserGrid.toOccupancyGrid(), truth);
    QVERIFY(s.ok() && l.ok());
    qInfo("ultrasonic: seen %.1f %%, agreement %.1f %%; laser: seen %.1f %%, agreement %.1f %%", 100 * s->seenShare(),
          100 * s->agreement(), 100 * l->seenShare(), 100 * l->agreement());
    QVERIFY(s->seenShare() > 0.8);
    QVERIFY(s->agreement() > 0.9);
    QVERIFY(l->agreement() >= s->agreement());
    // The walls come out of the arcs, though each arc's evidence per cell is weak.
    std::size_t wallsFound = 0;
    const OccupancyGrid g = sonarGrid.toOccupancyGrid();
    for (int c = room.col0(); c <= room.col1(); ++c) wallsFound += g.at(c, room.row0()) == CellState::Occupied;
    QVERIFY2(wallsFound > 40, qPrintable(QString::number(wallsFound)));
  }

  void infraredRayIsAShortBeam() {
    const Room room;
    OnlineGrid grid(100, 100, kRes);
    const RangeSensorModel ir = infraredModel();
    // Four rays from (1.2, 2.5): the left wall 0.495 m out (past the 0.18 m ring), the others beyond 1.5 m.
    RangeScan ring{0.0, std::numbers::pi / 2, {}};
    for (int i = 0; i < 4; ++i) {
      const double a = i * ring.angleStep;
      const double r = room.range(1.2 + ir.originOffset * std::cos(a), 2.5 + ir.originOffset * std::sin(a), a);
      ring.ranges.push_back(r >= ir.maxRange ? 0.0f : float(r));
    }
    QVERIFY(grid.insertScan(1, 0.0, {1.2, 2.5, 0.0}, {{}, ir}, ring));
    const OccupancyGrid g = grid.toOccupancyGrid();
    QCOMPARE(g.count(CellState::Occupied), std::size_t(1));
    QCOMPARE(g.at(room.col0(), 50), CellState::Occupied);
    QCOMPARE(g.at(room.col0() + 1, 50), CellState::Free);
    // +x: from x = 1.38 to 2.88 free; the ring's inside (the robot) is not swept.
    auto at = [&g](double x) { return g.at(*g.cellAt({x, 2.52})); };
    QCOMPARE(at(1.43), CellState::Free);
    QCOMPARE(at(2.87), CellState::Free);
    QCOMPARE(at(2.93), CellState::Unknown);
    QCOMPARE(at(1.27), CellState::Unknown);
  }

  void mountPoseHonoured() {
    const Room room;
    const SensorMount mount{0.20, 0.0, 5.0 * kDeg};
    OnlineGrid mounted(100, 100, kRes), atSensor(100, 100, kRes), ignored(100, 100, kRes);
    const RobotPose poses[] = {{1.5, 1.5, 0.2}, {3.0, 2.0, 1.9}, {2.0, 3.5, -2.5}};
    for (const RobotPose &p : poses) {
      const RobotPose sensor{p.x + mount.x * std::cos(p.theta), p.y + mount.x * std::sin(p.theta), p.theta + mount.yaw};
      const RangeScan scan = roomScan(room, sensor, 20.0);
      QVERIFY(mounted.insertScan(1, 0.0, p, laser(20.0, mount), scan));
      QVERIFY(atSensor.insertScan(1, 0.0, sensor, laser(), scan));
      QVERIFY(ignored.insertScan(1, 0.0, p, laser(), scan));
    }
    const OccupancyGrid a = mounted.toOccupancyGrid(), b = atSensor.toOccupancyGrid(), c = ignored.toOccupancyGrid();
    // The same up to rounding at cell boundaries (the two compose the pose differently).
    QVERIFY2(differingCells(a, b) <= 5, qPrintable(QString::number(differingCells(a, b))));
    QVERIFY2(differingCells(a, c) > 300, qPrintable(QString::number(differingCells(a, c))));
    const auto agreement = compareGrids(a, room.truth(100, 100));
    QVERIFY(agreement.ok());
    QCOMPARE(agreement->agreeing, agreement->seen);
  }

  void reinsertionFollowsCorrectedTrajectory() {
    const Room room;
    std::mt19937 rng(3);
    OnlineGrid truth(100, 100, kRes), corrected(100, 100, kRes), drifted(100, 100, kRes);
    std::vector<TimedPose> trajectory;
    const int n = 24;
    for (int k = 0; k < n; ++k) {
      const double t = 0.2 * k;
      const RobotPose p{1.0 + 0.12 * k, 1.2 + 0.1 * k, 0.8 + 0.05 * k};
      // Dead reckoning drifts: 0.51 m and 11.5° by the end.
      const RobotPose wrong{p.x - 0.01 * k, p.y + 0.02 * k, p.theta + 0.5 * kDeg * k};
      const RangeScan scan = roomScan(room, p, 20.0, &rng);
      QVERIFY(truth.insertScan(1, t, p, laser(), scan));
      QVERIFY(corrected.insertScan(1, t, wrong, laser(), scan));
      QVERIFY(drifted.insertScan(1, t, wrong, laser(), scan));
      // Another robot's scan, which robot 1's correction must leave alone.
      QVERIFY(truth.insertScan(2, t, {2.5, 2.5, 0.0}, laser(), roomScan(room, {2.5, 2.5, 0.0}, 20.0)));
      QVERIFY(corrected.insertScan(2, t, {2.5, 2.5, 0.0}, laser(), roomScan(room, {2.5, 2.5, 0.0}, 20.0)));
      QVERIFY(drifted.insertScan(2, t, {2.5, 2.5, 0.0}, laser(), roomScan(room, {2.5, 2.5, 0.0}, 20.0)));
      trajectory.push_back({t, p});
    }
    std::reverse(trajectory.begin(), trajectory.end());  // any order
    const ReinsertStats stats = corrected.reinsert(1, trajectory);
    QCOMPARE(stats.checked, std::size_t(n));
    QCOMPARE(stats.moved, std::size_t(n - 1));  // the first scan had no drift yet
    QCOMPARE(stats.outsideTrajectory, std::size_t(0));
    // Exact: the fixed-point sums subtract what they added.
    QVERIFY(evidenceOf(corrected) == evidenceOf(truth));
    for (std::size_t i = 0; i < corrected.keptScans().size(); ++i)
      if (corrected.keptScans()[i]->robot == 1) QCOMPARE(corrected.keptScans()[i]->pose.x, truth.keptScans()[i]->pose.x);

    const OccupancyGrid ref = room.truth(100, 100);
    const auto good = compareGrids(corrected.toOccupancyGrid(), ref), bad = compareGrids(drifted.toOccupancyGrid(), ref);
    QVERIFY(good.ok() && bad.ok());
    const std::size_t offCorrected = differingCells(corrected.toOccupancyGrid(), truth.toOccupancyGrid());
    const std::size_t offDrifted = differingCells(drifted.toOccupancyGrid(), truth.toOccupancyGrid());
    qInfo(
        "agreement corrected %.2f %% (walls %.1f %%), uncorrected %.2f %% (walls %.1f %%); cells off the true-pose grid: %zu, "
        "%zu",
        100 * good->agreement(), 100 * good->wallsFound(), 100 * bad->agreement(), 100 * bad->wallsFound(), offCorrected,
        offDrifted);
    QCOMPARE(offCorrected, std::size_t(0));
    QVERIFY(offDrifted > 200);
    QCOMPARE(good->agreeing, good->seen);
    QVERIFY(good->wallsFound() > 0.99);
    // Uncorrected, the drifted scans put walls where there are none (inside and beyond the room).
    auto phantomWalls = [&ref](const OccupancyGrid &g) {
      std::size_t n = 0;
      for (std::size_t i = 0; i < g.cellCount(); ++i)
        n += g.cells()[i] == CellState::Occupied && ref.cells()[i] != CellState::Occupied;
      return n;
    };
    // (Even at the true poses an echo 2.5 σ past a wall now and then marks the cell behind it.)
    const std::size_t phantomTrue = phantomWalls(truth.toOccupancyGrid()),
                      phantomDrifted = phantomWalls(drifted.toOccupancyGrid());
    qInfo("phantom walls: %zu at the true poses, %zu uncorrected", phantomTrue, phantomDrifted);
    QVERIFY(phantomTrue <= 20);
    QVERIFY(phantomDrifted > 100 && phantomDrifted > 10 * phantomTrue);

    // A second correction within the tolerances moves nothing.
    for (auto &p : trajectory) p.pose.x += 0.005;
    QCOMPARE(corrected.reinsert(1, trajectory).moved, std::size_t(0));
    // Interpolated poses: a trajectory sampled at half-steps, shifted by 5 cm, moves every scan by 5 cm.
    std::vector<TimedPose> halfSteps;
    for (int k = 0; k < 2 * n; ++k) halfSteps.push_back({0.1 * k, {1.0 + 0.06 * k + 0.05, 1.2 + 0.05 * k, 0.8 + 0.025 * k}});
    QCOMPARE(corrected.reinsert(1, halfSteps).moved, std::size_t(n));
    QVERIFY(std::abs(corrected.keptScans()[2 * 5]->pose.x - (1.0 + 0.12 * 5 + 0.05)) < 1e-9);
  }

  void hostileInputChangesNothingInvalid() {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const double dinf = std::numeric_limits<double>::infinity(), dnan = std::nan("");
    OnlineGrid grid(60, 60, kRes);
    const std::vector<int32_t> empty = evidenceOf(grid);
    // Unusable poses, scans and sensors are refused whole.
    for (const RobotPose &p : {RobotPose{dnan, 1, 0}, RobotPose{1, dinf, 0}, RobotPose{1, 1, dnan}, RobotPose{-dinf, 1, 0}})
      QVERIFY(!grid.insertScan(1, 0.0, p, laser(), RangeScan{0, 0.01, {1.0f, 2.0f}}));
    QVERIFY(!grid.insertScan(1, 0.0, {1, 1, 0}, laser(), RangeScan{dnan, 0.01, {1.0f}}));
    QVERIFY(!grid.insertScan(1, 0.0, {1, 1, 0}, laser(), RangeScan{0, dinf, {1.0f}}));
    QVERIFY(!grid.insertScan(1, dnan, {1, 1, 0}, laser(), RangeScan{0, 0.01, {1.0f}}));
    for (const double maxRange : {dinf, dnan, 1e300, -1.0, 0.0}) {
      RangeSensor s = laser();
      s.model.maxRange = maxRange;
      QVERIFY(!grid.insertScan(1, 0.0, {1, 1, 0}, s, RangeScan{0, 0.01, {1.0f}}));
    }
    RangeSensor badMount = laser(20.0, {dnan, 0, 0});
    QVERIFY(!grid.insertScan(1, 0.0, {1, 1, 0}, badMount, RangeScan{0, 0.01, {1.0f}}));
    RangeSensor badCone{{}, ultrasonicModel()};
    badCone.model.halfAngle = std::numbers::pi;
    QVERIFY(!grid.insertScan(1, 0.0, {1, 1, 0}, badCone, RangeScan{0, 0.01, {1.0f}}));
    QCOMPARE(grid.stats().scansRejected, std::size_t(14));
    QVERIFY(evidenceOf(grid) == empty);
    QVERIFY(grid.keptScans().empty());

    // Poses far off the grid are accepted and change nothing (no ray reaches the grid).
    for (const double far : {1e300, -1e300, 1e6, std::numeric_limits<double>::max()})
      QVERIFY(grid.insertScan(1, 0.0, {far, far, 1e300}, laser(), RangeScan{-1.0, 0.01, {1.0f, 5.0f, inf, nan}}));
    QVERIFY(evidenceOf(grid) == empty);
    // Cones from far away too.
    QVERIFY(grid.insertScan(1, 0.0, {1e300, 0, 0}, {{}, ultrasonicModel()}, RangeScan{0, 0.7, {1.0f, 0.0f}}));
    QVERIFY(evidenceOf(grid) == empty);

    // Absurd ranges: huge is no return (clears to maxRange), negative, tiny and −∞ are ignored.
    const float hostile[] = {1e30f, std::numeric_limits<float>::max(), -inf, -1e30f, 1e-30f, -0.0f, inf, nan};
    RangeScan scan{0.0, 2.0 * std::numbers::pi / 8, {std::begin(hostile), std::end(hostile)}};
    QVERIFY(grid.insertScan(1, 0.0, {1.5, 1.5, 0.0}, laser(1.0), scan));
    QCOMPARE(grid.stats().beamsIgnored, std::size_t(3));  // −∞, −1e30, 1e-30 (−0 counts as 0: no return)
    const OccupancyGrid g = grid.toOccupancyGrid();
    QCOMPARE(g.count(CellState::Occupied), std::size_t(0));
    for (int r = 0; r < g.rows(); ++r)
      for (int c = 0; c < g.cols(); ++c)
        if (g.at(c, r) != CellState::Unknown) {
          const WorldPoint p = g.cellCentre({c, r});
          QVERIFY(std::hypot(p.x - 1.5, p.y - 1.5) < 1.0 + kRes);
        }
    QVERIFY(g.count(CellState::Free) > 4 * 19);

    // A scan across the whole grid's edge and corners, at shallow and exact diagonal angles.
    OnlineGrid tiny(3, 3, kRes);
    for (double a = -4.0; a < 4.0; a += 0.01)
      QVERIFY(tiny.insertScan(1, 0.0, {0.075, 0.075, a}, laser(), RangeScan{0, 0, {nan}}));
    QVERIFY(tiny.insertScan(1, 0.0, {0.0, 0.0, std::numbers::pi / 4}, laser(), RangeScan{0, 0, {0.1f}}));
    QVERIFY(tiny.toOccupancyGrid().count(CellState::Unknown) == 0);
    // Absurd cell sizes: a 3 m cone over nanometre or megametre cells stays bounded by the grid.
    for (const double res : {1e-9, 1e6}) {
      OnlineGrid odd(50, 50, res);
      QVERIFY(odd.insertScan(1, 0.0, {0.0, 0.0, 0.3}, {{}, ultrasonicModel()}, RangeScan{0, 0.7, {1.0f, 0.0f, 2.0f}}));
      QVERIFY(odd.insertScan(1, 0.0, {0.0, 0.0, 0.3}, laser(), RangeScan{0, 0.7, {1.0f, 0.0f, 2.0f}}));
      QVERIFY(odd.toOccupancyGrid().count(CellState::Unknown) < odd.cellCount());
    }
    // Reinsertion with an unusable corrected pose does nothing.
    const std::vector<int32_t> before = evidenceOf(tiny);
    QVERIFY(!tiny.reinsertScan(0, {dnan, 0, 0}));
    QVERIFY(!tiny.reinsertScan(99999, {0, 0, 0}));
    QCOMPARE(tiny.reinsert(1, {{dnan, {0, 0, 0}}, {0.0, {dinf, 0, 0}}}).moved, std::size_t(0));
    QVERIFY(evidenceOf(tiny) == before);
  }

  void frontiersAtTheEdgeOfWhatWasSeen() {
    // A long room (walls through cell centres at x 0.525 … 8.475, y 0.525 … 2.475) seen
    // only from its left end with a 3 m laser: the frontier is the arc 3 m from the last pose.
    const Room room{0.525, 0.525, 8.475, 2.475};
    OnlineGrid grid(180, 60, kRes);
    for (const double x : {1.0, 1.5, 2.0, 2.5}) {
      const RobotPose p{x, 1.5, 0.0};
      QVERIFY(grid.insertScan(1, 0.0, p, laser(3.0), roomScan(room, p, 3.0)));
    }
    const std::vector<FrontierRegion> regions = grid.frontiers(5);
    QCOMPARE(regions.size(), std::size_t(1));
    const FrontierRegion &f = regions.front();
    double expectedX = 0;
    int n = 0;
    for (int r = room.row0() + 1; r < room.row1(); ++r, ++n) {
      const double dy = (r + 0.5) * kRes - 1.5;
      expectedX += 2.5 + std::sqrt(9.0 - dy * dy);
    }
    expectedX /= n;
    qInfo("frontier: %zu cells, centre (%.3f, %.3f), expected (%.3f, 1.5)", f.size(), f.centre.x, f.centre.y, expectedX);
    QVERIFY(std::abs(f.centre.x - expectedX) < 0.1);
    QVERIFY(std::abs(f.centre.y - 1.5) < 0.05);
    QVERIFY(f.size() >= std::size_t(n) && f.size() <= std::size_t(3 * n));
    for (const CellIndex &c : f.cells) QVERIFY(grid.cellCentre(c).x > 5.2 && grid.cellCentre(c).x < 5.55);
    QVERIFY(std::find(f.cells.begin(), f.cells.end(), f.nearestCell) != f.cells.end());
    QVERIFY(grid.frontiers(1000).empty());
  }

  // The read-out is the ordinary grid: it saves as MAPINFO and feeds the planner.
  void readOutSavesAndPlans() {
    const Room room;
    OnlineGrid grid(100, 100, kRes);
    QVERIFY(grid.insertScan(1, 0.0, {2.5, 2.5, 0.0}, laser(), roomScan(room, {2.5, 2.5, 0.0}, 20.0)));
    const OccupancyGrid g = grid.toOccupancyGrid();
    const auto back = parseMapInfoXml(mapInfoXml(g));
    QVERIFY2(back.ok(), back.error().c_str());
    QVERIFY(back->sameAs(g, 1e-6));
    const PlanningGrid plan = planningGridFromOccupancy(g, {0.2, false});
    QCOMPARE(plan.sizeX(), 100);
    QVERIFY(!plan.isBlocked({50, 50, 0}));
    QVERIFY(plan.isBlocked({room.col0(), 50, 0}));
    QVERIFY(plan.isBlocked({5, 5, 0}));  // unknown
    // Forgotten scans keep their evidence but can no longer move.
    const std::vector<int32_t> before = evidenceOf(grid);
    grid.forgetScansBefore(1, 1.0);
    QCOMPARE(grid.reinsert(1, {{0.0, {2.6, 2.5, 0.0}}}).checked, std::size_t(0));
    QVERIFY(evidenceOf(grid) == before);
  }

  void compareGridsNeedsAlignedGrids() {
    const OccupancyGrid a(10, 10, 0.05, 0.05, {0, 0}, CellState::Free);
    QVERIFY(!compareGrids(a, OccupancyGrid(10, 10, 0.1, 0.1)).ok());
    QVERIFY(!compareGrids(a, OccupancyGrid(10, 10, 0.05, 0.05, {0.02, 0})).ok());
    // Shifted by two cells: the reference's two rightmost columns lie off the estimate.
    const auto r = compareGrids(a, OccupancyGrid(10, 10, 0.05, 0.05, {0.1, 0}, CellState::Free));
    QVERIFY(r.ok());
    QCOMPARE(r->referenceCells, std::size_t(100));
    QCOMPARE(r->seen, std::size_t(80));
    QCOMPARE(r->agreeing, std::size_t(80));
  }

  // The simulator's own laser and ultrasonic ring (noise, cone sampling, no-return as 0)
  // in a grid world, against that world's grid.
  void simulatorScansAgreeWithTheWorld() {
    OccupancyGrid world(120, 80, kRes, kRes, {}, CellState::Free);
    for (int r = 0; r < 80; ++r)
      for (int c = 0; c < 120; ++c)
        if (c < 2 || c >= 118 || r < 2 || r >= 78 || (c >= 50 && c < 54 && r < 50) || (c >= 80 && c < 90 && r >= 30 && r < 40))
          world.set(c, r, CellState::Occupied);
    const cairn::sim::World simWorld = cairn::sim::World::fromGrid(world);
    cairn::sim::RobotOptions options;
    options.sensors.laser.maxRange = 8.0;
    cairn::sim::Robot robot(simWorld, options);
    const auto &lo = options.sensors.laser;
    const auto &uo = options.sensors.ultrasonic;
    const RangeSensor simLaser{{lo.mount.x, 0, 0}, laserModel(lo.maxRange, lo.sigma, lo.minRange)};
    const RangeSensor simSonar{{}, ultrasonicModel(0.5 * uo.beamWidthDeg, uo.maxRange, uo.sigma, uo.ringRadius)};
    OnlineGrid laserGrid(120, 80, kRes), sonarGrid(120, 80, kRes);
    int k = 0;
    for (double y = 0.4; y < 3.7; y += 0.5) {
      for (double x = 0.4; x < 5.7; x += 0.5, ++k) {
        if (!simWorld.isFree(x, y, 0.2)) continue;
        robot.teleport({x, y, 0.4 * k});
        const RobotPose pose{x, y, 0.4 * k};
        const cairn::sim::LaserScan s = robot.laserScan();
        QVERIFY(laserGrid.insertScan(1, k, pose, simLaser, RangeScan{s.angleMin, s.angleStep, s.ranges}));
        const cairn::sim::RingReading ring = robot.ring(cairn::sim::RingKind::Ultrasonic);
        QVERIFY(sonarGrid.insertScan(1, k, pose, simSonar, RangeScan{0.0, 2.0 * std::numbers::pi / uo.count, ring.ranges}));
      }
    }
    // Only the cells a robot inside can see: free space and the walls' faces.
    OccupancyGrid visible(120, 80, kRes, kRes);
    for (int r = 0; r < 80; ++r)
      for (int c = 0; c < 120; ++c) {
        if (world.at(c, r) == CellState::Free) {
          visible.set(c, r, CellState::Free);
          continue;
        }
        bool face = false;
        for (const auto &[dc, dr] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}})
          face |= world.contains({c + dc, r + dr}) && world.at(c + dc, r + dr) == CellState::Free;
        if (face) visible.set(c, r, CellState::Occupied);
      }
    const auto l = compareGrids(laserGrid.toOccupancyGrid(), visible);
    const auto u = compareGrids(sonarGrid.toOccupancyGrid(), visible);
    QVERIFY(l.ok() && u.ok());
    qInfo(
        "simulator laser: seen %.1f %%, agreement %.1f %%, walls %.1f %%; ultrasonic: seen %.1f %%, agreement %.1f %%, walls "
        "%.1f %%",
        100 * l->seenShare(), 100 * l->agreement(), 100 * l->wallsFound(), 100 * u->seenShare(), 100 * u->agreement(),
        100 * u->wallsFound());
    QVERIFY(l->seenShare() > 0.9);
    // The simulator's walls lie on cell boundaries, so range noise puts half the echoes in
    // the free cell in front of a wall: those cells come out unknown or occupied.
    QVERIFY(l->agreement() > 0.95);
    QVERIFY(l->wallsFound() > 0.95);
    QVERIFY(u->seenShare() > 0.5);
    QVERIFY(u->agreement() > 0.85);
  }
};

QTEST_APPLESS_MAIN(TestOnlineGrid)
#include "test_online_grid.moc"
