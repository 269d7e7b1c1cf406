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
};

struct TeamGridCounters {
  long laserScans = 0;
  long ultrasonicReports = 0;
  long infraredReports = 0;
  long withoutPose = 0;  ///< reports of a robot whose pose is not known yet: left out
};

enum class RangeSensorKind { Laser, Ultrasonic, Infrared };

class TeamGrid : public QObject {
  Q_OBJECT
 public:
  /// `poseOf(robot)` gives the robot's world pose now (x, y, θ), or nothing.
  using PoseSource = std::function<std::optional<Eigen::Vector3d>(int robot)>;
  TeamGrid(Coordinator *coordinator, PoseSource poseOf, TeamGridOptions options = {}, QObject *parent = nullptr);

  /// Where the robot carries a sensor kind (robot frame); the centre until set.
  void setMount(int robot, RangeSensorKind kind, const maps::SensorMount &mount);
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

  Coordinator *coordinator_;
  PoseSource poseOf_;
  TeamGridOptions options_;
  maps::OnlineGrid grid_;
  QHash<int, QHash<int, maps::SensorMount>> mounts_;  ///< robot → kind → mount
  double originS_ = 0.0;
  TeamGridCounters counters_;
};

}  // namespace cairn::runtime
