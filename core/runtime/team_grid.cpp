#include "runtime/team_grid.h"

#include "common/angle.h"
#include "slam/pose_composition.h"
#include "team/coordinator.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cairn::runtime {

namespace {

// The simulator's rings (core/sim/sensors.h RingOptions): sensor i of n looks at 2π i / n.
maps::RangeScan ringScan(const FieldValue &values, double scale) {
  maps::RangeScan s;
  const std::size_t n = values.values.size();
  s.angleMin = 0.0;
  s.angleStep = n ? 2.0 * std::numbers::pi / double(n) : 0.0;
  s.ranges.reserve(n);
  for (double v : values.values) s.ranges.push_back(v > 0 ? static_cast<float>(v * scale) : std::nanf(""));
  return s;
}

maps::RangeSensorModel modelOf(RangeSensorKind kind) {
  switch (kind) {
    case RangeSensorKind::Laser: return maps::laserModel();
    case RangeSensorKind::Ultrasonic: return maps::ultrasonicModel();
    case RangeSensorKind::Infrared: return maps::infraredModel();
  }
  return maps::laserModel();
}

}  // namespace

TeamGrid::TeamGrid(Coordinator *coordinator, PoseSource poseOf, TeamGridOptions options, QObject *parent)
    : QObject(parent),
      coordinator_(coordinator),
      poseOf_(std::move(poseOf)),
      options_(options),
      grid_(maps::OnlineGrid::covering(options_.min, options_.max, options_.resolution)) {
  connect(coordinator_, &Coordinator::laserScanReceived, this, &TeamGrid::onLaserScan);
  connect(coordinator_, &Coordinator::reportReceived, this, &TeamGrid::onReport);
}

void TeamGrid::setExtent(maps::WorldPoint min, maps::WorldPoint max) {
  options_.min = min;
  options_.max = max;
  grid_ = maps::OnlineGrid::covering(min, max, options_.resolution);
}

void TeamGrid::setMount(int robot, RangeSensorKind kind, const maps::SensorMount &mount) {
  mounts_[robot].insert(int(kind), mount);
}

void TeamGrid::onLaserScan(const LaserScan &scan) {
  maps::RangeScan s;
  s.angleMin = scan.angleMin;
  s.angleStep = scan.angleStep;
  s.ranges.reserve(scan.ranges.size());
  for (double r : scan.ranges) s.ranges.push_back(static_cast<float>(r));  // NaN stays NaN: no return
  ++counters_.laserScans;
  insert(scan.robot, scan.receivedAt - originS_, RangeSensorKind::Laser, s);
}

void TeamGrid::onReport(const DecodedReport &report) {
  if (!report.packetLayout) return;
  const std::string &name = report.packetLayout->name;
  const double time = report.receivedAtMs / 1000.0 - originS_;
  if (name == "UltrasonicData") {
    if (const FieldValue *echo = report.values.find("echo")) {
      ++counters_.ultrasonicReports;
      // Round trip: half the echo time (µs) at the speed of sound.
      insert(report.robot, time, RangeSensorKind::Ultrasonic, ringScan(*echo, 1e-6 * options_.speedOfSound / 2.0));
    }
  } else if (name == "InfraredData") {
    if (const FieldValue *range = report.values.find("range")) {
      ++counters_.infraredReports;
      insert(report.robot, time, RangeSensorKind::Infrared, ringScan(*range, 1.0));
    }
  }
}

void TeamGrid::insert(int robot, double time, RangeSensorKind kind, const maps::RangeScan &scan) {
  const std::optional<GridPose> pose = poseOf_ ? poseOf_(robot) : std::nullopt;
  if (!pose) {
    ++counters_.withoutPose;
    return;
  }
  Track &track = tracks_[robot];
  if (track.last) {
    track.distance += (pose->odometry.head<2>() - track.last->odometry.head<2>()).norm();
    // Where the previous correction would put the robot now, against where the new one does.
    const Eigen::Vector3d before = slam::composePoses(track.last->correction, pose->odometry);
    const Eigen::Vector3d after = slam::composePoses(pose->correction, pose->odometry);
    if ((after - before).head<2>().norm() > options_.jump.translationTolerance ||
        std::abs(normaliseAngle(after.z() - before.z())) > options_.jump.rotationTolerance) {
      ++counters_.jumps;
      if (options_.reinsertOnJump)
        followJump(robot, track, slam::composePoses(pose->correction, slam::invertPose(track.last->correction)));
    }
  }
  track.last = pose;
  const Eigen::Vector3d world = slam::composePoses(pose->correction, pose->odometry);
  maps::RangeSensor sensor{mounts_.value(robot).value(int(kind)), modelOf(kind)};
  if (!grid_.insertScan(robot, time, maps::RobotPose{world.x(), world.y(), world.z()}, sensor, scan)) return;
  if (options_.reinsertOnJump) {
    track.sinceJump.push_back({time, track.distance, world});
    // Older scans are never moved: drop them from the front (amortised, a block at a time).
    const auto old = std::find_if(track.sinceJump.begin(), track.sinceJump.end(),
                                  [&](const Placement &p) { return p.time >= time - options_.reinsertWindowS; });
    if (old - track.sinceJump.begin() > 64) track.sinceJump.erase(track.sinceJump.begin(), old);
  }
  emit updated();
}

void TeamGrid::followJump(int robot, Track &track, const Eigen::Vector3d &jump) {
  // The window: the scans since the last jump, within reinsertWindowS of the newest.
  std::vector<Placement> &kept = track.sinceJump;
  if (kept.empty()) return;
  const double newest = kept.back().time;
  const auto first =
      std::find_if(kept.begin(), kept.end(), [&](const Placement &p) { return p.time >= newest - options_.reinsertWindowS; });
  const double d0 = first->distance, span = track.distance - d0;
  const double t0 = first->time, duration = newest - t0;
  std::vector<maps::TimedPose> corrected;
  corrected.reserve(std::size_t(kept.end() - first));
  for (auto p = first; p != kept.end(); ++p) {
    // Its share: by distance driven, by time when the robot turned on the spot.
    const double share = span > 1e-3 ? (p->distance - d0) / span : duration > 0 ? (p->time - t0) / duration : 1.0;
    p->world = slam::composePoses(share * jump, p->world);
    p->world.z() = normaliseAngle(p->world.z());
    corrected.push_back({p->time, maps::RobotPose{p->world.x(), p->world.y(), p->world.z()}});
  }
  counters_.scansReinserted += long(grid_.reinsert(robot, std::move(corrected), options_.jump).moved);
  kept.clear();  // the next jump spreads from here
}

maps::OccupancyGrid TeamGrid::occupancy() const {
  return grid_.toOccupancyGrid(options_.freeThreshold, options_.occupiedThreshold);
}

std::vector<maps::FrontierRegion> TeamGrid::frontiers(std::size_t minCells) const {
  return grid_.frontiers(minCells, options_.freeThreshold, options_.occupiedThreshold);
}

}  // namespace cairn::runtime
