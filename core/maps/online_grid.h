#pragma once
// OnlineGrid (issue 15): a team's log-odds occupancy grid, built while the robots drive,
// from range scans (laser, ultrasonic ring, infrared) inserted at SLAM-corrected poses.
// Fixed square cells over a given extent (rays are clipped to it). Each cell holds the
// exact sum of the evidence of the scans kept so far, in fixed point (1/1000 log-odds),
// so removing a scan (re-insertion at a corrected pose) subtracts exactly what it added,
// in any order (float sums would not: rounding depends on the order). Reads clamp to
// ±clampLogOdds; the sum itself is not clamped (a clamped store cannot be undone), so the
// clamp bounds the reported belief, not the memory: a cell seen free by N scans needs
// about N contrary scans to turn. Sums saturate only at ±2.1·10⁶ log-odds.
// One scan is one observation per cell: a cell crossed by several beams of a scan gets
// one update (an occupied one wins), so the 361 beams of a laser near the robot do not
// count as 361 observations. Not thread-safe: one owner (the team's mapping thread).

#include "maps/map_result.h"
#include "maps/occupancy_grid.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace cairn::maps {

/// A robot's pose in the world frame of the grid: metres, radians CCW from +x.
struct RobotPose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

struct TimedPose {
  double time = 0.0;  ///< seconds, the clock of the kept scans
  RobotPose pose;
};

/// Where a sensor sits on the robot: robot frame (x forward, y left), yaw CCW.
struct SensorMount {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

enum class BeamShape : uint8_t {
  Ray,   ///< laser, infrared: the echo lies on the beam's axis
  Cone,  ///< ultrasonic: the echo lies somewhere on the arc of half-angle halfAngle
};

/// The inverse sensor model of one range sensor, from its noise (see online_grid.cpp):
/// the echo lies in N(r, sigma²) along the beam and, for a cone, anywhere on the arc; the
/// cells in front of r − 2·sigma are free.
struct RangeSensorModel {
  BeamShape shape = BeamShape::Ray;
  double minRange = 0.02;  ///< metres; shorter readings are ignored (too close to tell)
  double maxRange = 20.0;  ///< metres; readings at or beyond it are "no return"
  double sigma = 0.01;     ///< range noise (1 σ), metres
  double halfAngle = 0.0;  ///< cone half-angle, radians (Cone only), < π/2
  /// Beams start this far out along their own direction (a ring's radius), metres.
  double originOffset = 0.0;
  double occupiedProbability = 0.7;  ///< p(occupied | the echo came from this cell)
  double freeProbability = 0.3;      ///< p(occupied | the beam passed through this cell)
  bool noReturnClears = true;        ///< no echo: free up to maxRange, no hit
};

/// The simulator's sensors (core/sim/sensors.h, which core/maps cannot include: cairn_sim
/// depends on cairn_maps): laser σ 1 cm to 20 m; ultrasonic ring 8 × 15° cones (half-angle
/// 7.5°) to 3 m, σ 1 cm, radius 0.18 m; infrared ring 4 narrow rays 0.1–1.5 m, σ 5 mm.
RangeSensorModel laserModel(double maxRange = 20.0, double sigma = 0.01, double minRange = 0.02);
RangeSensorModel ultrasonicModel(double halfAngleDeg = 7.5, double maxRange = 3.0, double sigma = 0.01, double ringRadius = 0.18);
RangeSensorModel infraredModel(double maxRange = 1.5, double sigma = 0.005, double minRange = 0.1, double ringRadius = 0.18);

struct RangeSensor {
  SensorMount mount;
  RangeSensorModel model;
};

/// Beam i looks along angleMin + i · angleStep in the sensor frame (a ring: angleMin 0,
/// angleStep 2π / n). Ranges in metres; NaN, +∞, 0 (the simulator's "no return") or
/// ≥ maxRange are no return; negative or below minRange are ignored.
struct RangeScan {
  double angleMin = 0.0;
  double angleStep = 0.0;
  std::vector<float> ranges;
};

/// A scan as inserted, kept so it can be moved when SLAM corrects its pose.
struct KeptScan {
  int robot = 0;
  double time = 0.0;
  RobotPose pose;  ///< the pose it was inserted with
  RangeSensor sensor;
  RangeScan scan;
};

struct ReinsertOptions {
  double translationTolerance = 0.02;   ///< metres: a scan moved less stays where it is
  double rotationTolerance = 0.008727;  ///< radians (0.5°)
};

struct ReinsertStats {
  std::size_t checked = 0;            ///< the robot's kept scans inside the trajectory's time span
  std::size_t moved = 0;              ///< removed and inserted again
  std::size_t outsideTrajectory = 0;  ///< the robot's scans before or after the trajectory, left alone
};

struct OnlineGridStats {
  std::size_t scansInserted = 0;
  std::size_t scansRejected = 0;  ///< invalid pose, sensor or scan: nothing changed
  std::size_t beamsIgnored = 0;   ///< negative, too short or non-number readings
};

struct FrontierRegion {
  std::vector<CellIndex> cells;
  WorldPoint centre;      ///< mean of the cells' centres (may lie off the frontier on a bend)
  CellIndex nearestCell;  ///< the region's cell nearest the centre: a goal on the frontier
  std::size_t size() const { return cells.size(); }
};

struct GridAgreement {
  std::size_t referenceCells = 0;     ///< known (free or occupied) in the reference
  std::size_t seen = 0;               ///< of those, known in the estimate
  std::size_t agreeing = 0;           ///< of those seen, the same state in both
  std::size_t referenceOccupied = 0;  ///< occupied in the reference
  std::size_t occupiedFound = 0;      ///< of those, occupied in the estimate (walls found)
  double seenShare() const { return referenceCells ? double(seen) / double(referenceCells) : 0.0; }
  double agreement() const { return seen ? double(agreeing) / double(seen) : 0.0; }
  double wallsFound() const { return referenceOccupied ? double(occupiedFound) / double(referenceOccupied) : 0.0; }
};

class OnlineGrid {
 public:
  static constexpr double kDefaultClamp = 4.0;  ///< log-odds; p ≈ 0.982
  static constexpr int kMaxSide = 1 << 15;      ///< cells per side (1.6 km at 5 cm); indices fit 32 bits

  OnlineGrid() = default;
  /// Sides are clamped into [0, kMaxSide]; a non-positive or non-finite resolution is a
  /// programmer error (asserted).
  OnlineGrid(int cols, int rows, double resolution, WorldPoint origin = {});
  /// The cells covering [min, max] (whole cells, origin on min).
  static OnlineGrid covering(WorldPoint min, WorldPoint max, double resolution);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double resolution() const { return resolution_; }
  WorldPoint origin() const { return origin_; }
  std::size_t cellCount() const { return cells_.size(); }
  bool contains(CellIndex c) const { return c.col >= 0 && c.row >= 0 && c.col < cols_ && c.row < rows_; }
  std::optional<CellIndex> cellAt(WorldPoint p) const;
  WorldPoint cellCentre(CellIndex c) const;

  double clampLogOdds() const { return clamp_; }
  void setClampLogOdds(double limit) { clamp_ = limit > 0.0 ? limit : kDefaultClamp; }
  /// Precondition: contains(c). Clamped to ±clampLogOdds.
  double logOdds(CellIndex c) const;
  double probability(CellIndex c) const;
  /// The unclamped sum, in 1/1000 log-odds; 0 is the prior (never seen, or evidence cancelled).
  int32_t evidence(CellIndex c) const { return cells_[index(c)].evidence; }

  /// Inserts and keeps one scan taken at `pose` (the robot's, before the mount). Returns
  /// the kept scan's index, or nothing when the pose, sensor or scan is unusable
  /// (non-finite, a range model out of bounds) — then the grid is unchanged.
  std::optional<std::size_t> insertScan(int robot, double time, const RobotPose &pose, const RangeSensor &sensor,
                                        const RangeScan &scan);
  /// Moves kept scan `index` to `corrected` if it moved beyond the tolerances: subtracts
  /// its evidence, inserts it again. False when it stayed, or `corrected` is unusable.
  bool reinsertScan(std::size_t index, const RobotPose &corrected, const ReinsertOptions &options = {});
  /// The robot's corrected trajectory (any order; interpolated linearly at each kept scan's
  /// time, angles along the shorter arc): every scan of the robot inside its time span is
  /// moved if its pose changed beyond the tolerances.
  ReinsertStats reinsert(int robot, std::vector<TimedPose> corrected, const ReinsertOptions &options = {});
  /// Drops kept scans older than `time` (their evidence stays; they can no longer move).
  void forgetScansBefore(int robot, double time);
  const std::vector<std::optional<KeptScan>> &keptScans() const { return kept_; }
  const OnlineGridStats &stats() const { return stats_; }

  /// Free where p ≤ freeThreshold, occupied where p ≥ occupiedThreshold, unknown otherwise
  /// and wherever there is no evidence (p = 0.5 stays unknown whatever the thresholds).
  OccupancyGrid toOccupancyGrid(double freeThreshold = 0.35, double occupiedThreshold = 0.65) const;
  std::vector<FrontierRegion> frontiers(std::size_t minCells, double freeThreshold = 0.35, double occupiedThreshold = 0.65) const;

 private:
  struct Cell {
    int32_t evidence = 0;  ///< the kept scans' sum, 1/1000 log-odds
    int32_t scan = 0;      ///< the update of the scan being applied; 0 = not touched by it
  };
  std::size_t index(CellIndex c) const {
    return static_cast<std::size_t>(c.row) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c.col);
  }
  /// Adds (sign +1) or subtracts (−1) a scan's evidence. False when it is unusable.
  bool apply(const KeptScan &scan, int sign, std::size_t *ignoredBeams);
  // (u, v): the beam's origin in cells; range in metres.
  void castRay(double u, double v, double cosA, double sinA, double range, const RangeSensorModel &m, bool hit);
  void castCone(double u, double v, double angle, double range, const RangeSensorModel &m, bool hit);
  static int32_t hitEvidence(double a, double b, double range, double sigma, double arcShare, const RangeSensorModel &m);
  void touch(std::size_t cell, int32_t value);
  void commit(int sign);

  int cols_ = 0;
  int rows_ = 0;
  double resolution_ = 0.05;
  WorldPoint origin_;
  double clamp_ = kDefaultClamp;
  std::vector<Cell> cells_;
  std::vector<uint32_t> touched_;  ///< cells touched by the scan being applied
  struct Stretch {
    std::size_t cell;
    double a, b;  ///< metres along the beam
  };
  std::vector<Stretch> window_;                ///< a ray's cells around its echo
  std::vector<std::optional<KeptScan>> kept_;  ///< forgotten scans leave an empty slot, so indices stay
  OnlineGridStats stats_;
};

/// Free cells with an unknown 4-neighbour, grouped 8-connected; regions smaller than
/// minCells are dropped. Largest first.
std::vector<FrontierRegion> findFrontiers(const OccupancyGrid &grid, std::size_t minCells);

/// How well `estimate` matches `reference` on the reference's known cells. Needs equal
/// cell sizes and origins a whole number of cells apart; extents may differ (reference
/// cells off the estimate count as unseen).
MapResult<GridAgreement> compareGrids(const OccupancyGrid &estimate, const OccupancyGrid &reference);

}  // namespace cairn::maps
