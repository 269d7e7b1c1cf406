#pragma once
// The team's online occupancy grid (issue 15): every laser scan and every ultrasonic and
// infrared ring report of the coordinator goes into one log-odds grid (maps::OnlineGrid)
// at the robot's SLAM-corrected pose at that moment (its dead reckoning composed with the
// map→odometry correction; dead reckoning from the start pose before the first
// correction). Each sensor is placed by its mount on the robot (setMount). The grid's
// extent and cells are fixed when it is made: the scenario's world, or a square around
// the start. Read out as an OccupancyGrid (free / occupied / unknown) for the Map tab, the
// planner, the MAPINFO and map_server writers and the run's agreement figures.
//
// Re-insertion: when a robot's correction jumps between two of its scans by more than the
// tolerances (SLAM closed a loop or re-found an old wall), the robot's scans since its
// previous jump are moved and inserted again, each by a share of the jump that grows
// linearly with the distance the robot drove since then — odometry drift grows with the
// distance driven, so that is how the error the jump removes built up. The newest scan
// moves by the whole jump, the one just after the previous jump not at all. So the grid
// follows the corrected trajectory instead of keeping the walls where the drifted poses
// put them (smearing).
//
// Thread affinity: the Coordinator's; insertion is well under a millisecond per scan
// (bench_online_grid), so it runs where the scans arrive.

#include "maps/online_grid.h"

#include <QHash>
#include <QObject>

#include <Eigen/Core>

#include <functional>
#include <optional>

namespace cairn {
class Coordinator;
struct DecodedReport;
struct LaserScan;
}  // namespace cairn

namespace cairn::runtime {

struct TeamGridOptions {
  double resolution = 0.05;  ///< metres per cell
  maps::WorldPoint min{-25.0, -25.0};
  maps::WorldPoint max{25.0, 25.0};
  double speedOfSound = 343.0;      ///< m/s: ultrasonic echo times become ranges (SPEC §3)
  double freeThreshold = 0.35;      ///< read-out: p(occupied) at or below is free …
  double occupiedThreshold = 0.65;  ///< … at or above is occupied, between is unknown
  /// Move past scans when the correction jumps (above). Off by default: on the shipped
  /// scenarios SLAM holds the robots to about a centimetre, and the corrections that move a
  /// robot by more than a cell are the correction's own jitter (the snapshot's pose against
  /// a dead-reckoning pose of another instant), not a past trajectory corrected — moving
  /// scans for them cost agreement (12 seeds: −0.06 to −0.09 points, median). For robots
  /// whose SLAM closes loops on drifted odometry, where the jump is real (test_team_grid).
  bool reinsertOnJump = false;
  /// What counts as a jump of the robot's pose, and how far a scan must move to be moved:
  /// a cell, and the turn that moves a return 4 m away (a laser's typical range) by a
  /// cell; finer moves change no cell's state.
  maps::ReinsertOptions jump{0.05, 0.05 / 4.0};
  double reinsertWindowS = 30.0;  ///< scans older than this are never moved (bounds a jump's cost)
};

struct TeamGridCounters {
  long laserScans = 0;
  long ultrasonicReports = 0;
  long infraredReports = 0;
  long withoutPose = 0;  ///< reports of a robot whose pose is not known yet: left out
  long jumps = 0;        ///< corrections that moved a robot beyond the tolerances (re-inserting or not)
  long scansReinserted = 0;
};

/// Where a robot is: its dead reckoning in its odometry frame, and the map→odometry
/// correction that puts it into the world (world pose = correction ∘ odometry).
struct GridPose {
  Eigen::Vector3d odometry = Eigen::Vector3d::Zero();
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();
};

enum class RangeSensorKind { Laser, Ultrasonic, Infrared };

class TeamGrid : public QObject {
  Q_OBJECT
 public:
  /// `poseOf(robot)` gives where the robot is now, or nothing.
  using PoseSource = std::function<std::optional<GridPose>(int robot)>;
  TeamGrid(Coordinator *coordinator, PoseSource poseOf, TeamGridOptions options = {}, QObject *parent = nullptr);

  /// Where the robot carries a sensor kind (robot frame); the centre until set.
  void setMount(int robot, RangeSensorKind kind, const maps::SensorMount &mount);
  maps::SensorMount mount(int robot, RangeSensorKind kind) const { return mounts_.value(robot).value(int(kind)); }
  /// A new, empty grid over [min, max] (a scenario's world, before the robots drive).
  void setExtent(maps::WorldPoint min, maps::WorldPoint max);
  /// Seconds of the scans' clock (the coordinator's report times, epoch seconds) at time 0.
  void setTimeOrigin(double epochSeconds) { originS_ = epochSeconds; }

  const maps::OnlineGrid &grid() const { return grid_; }
  maps::OccupancyGrid occupancy() const;
  std::vector<maps::FrontierRegion> frontiers(std::size_t minCells = 10) const;
  const TeamGridCounters &counters() const { return counters_; }
  const TeamGridOptions &options() const { return options_; }

 signals:
  /// After each insertion (the Map tab redraws on its own timer, not on every signal).
  void updated();

 private:
  void onLaserScan(const LaserScan &scan);
  void onReport(const DecodedReport &report);
  void insert(int robot, double time, RangeSensorKind kind, const maps::RangeScan &scan);

  /// A scan of the robot kept since its last jump: when, how far it had driven, where it
  /// was put.
  struct Placement {
    double time = 0.0;
    double distance = 0.0;
    Eigen::Vector3d world = Eigen::Vector3d::Zero();
  };
  struct Track {
    std::optional<GridPose> last;  ///< at the robot's previous scan
    double distance = 0.0;         ///< driven, by its dead reckoning
    std::vector<Placement> sinceJump;
  };
  /// Moves the track's scans since its last jump by their shares of `jump` (world frame).
  void followJump(int robot, Track &track, const Eigen::Vector3d &jump);

  Coordinator *coordinator_;
  PoseSource poseOf_;
  TeamGridOptions options_;
  maps::OnlineGrid grid_;
  QHash<int, QHash<int, maps::SensorMount>> mounts_;  ///< robot → kind → mount
  QHash<int, Track> tracks_;
  double originS_ = 0.0;
  TeamGridCounters counters_;
};

}  // namespace cairn::runtime
