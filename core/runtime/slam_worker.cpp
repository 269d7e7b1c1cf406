#include "runtime/slam_worker.h"

#include "common/angle.h"
#include "common/run_clock.h"
#include "eval/mrclam_runner.h"

#include "slam/ekf_slam.h"
#include "slam/odometry_increment.h"
#include "slam/pose_composition.h"
#include "slam/range_bearing_model.h"

#include <Eigen/Geometry>

#include <QMetaType>
#include <QTimer>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cairn::runtime {

SlamWorkerOptions mrclamWorkerOptions() {
  const eval::MrclamOptions offline;
  SlamWorkerOptions options;
  options.filter = eval::mrclamFilterOptions(offline);
  options.landmarkRangeSigma = offline.rangeSigma;
  options.landmarkBearingSigma = offline.bearingSigma;
  options.robotRangeSigma = offline.robotRangeSigma;
  options.robotBearingSigma = offline.robotBearingSigma;
  options.initialPoseSigma = offline.initialPoseSigma;
  return options;
}

slam::PlaneExtractionOptions smallCloudPlaneOptions() {
  slam::PlaneExtractionOptions o;
  o.method = slam::PlaneMethod::Ransac;
  o.maxPlanes = 4;
  o.minInliers = 80;
  o.minInlierFraction = 0.05;
  o.distanceThreshold = 0.03;
  o.maxRange = 4.5;
  o.workingPoints = 0;
  return o;
}

namespace {
SlamWorkerOptions withPlaneSensorHeight(SlamWorkerOptions o) {
  o.filter.planeSensorHeight = o.depthMount.z;
  return o;
}
}  // namespace

SlamWorker::SlamWorker(SlamWorkerOptions options, QObject *parent)
    : QObject(parent),
      options_(withPlaneSensorHeight(std::move(options))),
      slam_(std::make_unique<slam::EkfSlam>(options_.filter)),
      extractor_(options_.lines),
      planeExtractor_(options_.planes),
      throttle_(new QTimer(this)) {
  qRegisterMetaType<cairn::LaserScan>();
  qRegisterMetaType<cairn::DepthCloud>();
  qRegisterMetaType<cairn::RangeBearingSightings>();
  qRegisterMetaType<cairn::slam::SlamSnapshot>();
  clock_.start();
  throttle_->setSingleShot(true);
  connect(throttle_, &QTimer::timeout, this, &SlamWorker::publish);
}

SlamWorker::~SlamWorker() = default;

void SlamWorker::addRobot(int robot, double x, double y, double theta, double time) {
  const double s = options_.initialPoseSigma;
  const Eigen::Vector3d pose(x, y, theta);
  if (const auto err = slam_->addRobot(robot, pose, Eigen::Vector3d(s * s, s * s, s * s).asDiagonal(), time)) {
    emit problem(QString::fromStdString("SLAM: " + *err));
    return;
  }
  lastDataTime_ = std::max(lastDataTime_, time);
  changed();
}

namespace {
/// The pose a fraction `a` of the way from `from` to `to` (the heading along the shorter turn).
Eigen::Vector3d interpolatePose(const Eigen::Vector3d &from, const Eigen::Vector3d &to, double a) {
  return {from.x() + a * (to.x() - from.x()), from.y() + a * (to.y() - from.y()),
          normaliseAngle(from.z() + a * normaliseAngle(to.z() - from.z()))};
}
}  // namespace

void SlamWorker::deadReckoning(int robot, double x, double y, double theta, double time) {
  ++counters_.odometryReports;
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta) || !std::isfinite(time)) {
    emit problem(QString("SLAM: dead-reckoning report of robot %1 is not finite; ignored").arg(robot));
    return;
  }
  RobotTrack &t = tracks_[robot];
  const Eigen::Vector3d now(x, y, theta);
  if (t.hasReport && time < t.lastTime) {
    ++counters_.timeWentBackwards;
    return;
  }
  if (t.hasReport && slam_->hasRobot(robot)) {
    // The dead-reckoning frame is the robot's own; its increments are frame-free. The step
    // is split at each observation taken inside it, applied at the pose of its instant.
    Eigen::Vector3d from = t.lastReport;
    double fromTime = t.lastTime;
    splitting_ = true;
    while (!t.waiting.empty() && t.waiting.front().takenAt <= time) {
      const Waiting w = std::move(t.waiting.front());
      t.waiting.pop_front();
      const double span = time - fromTime;
      const double a = span > 0 ? std::clamp((w.takenAt - fromTime) / span, 0.0, 1.0) : 1.0;
      const Eigen::Vector3d at = interpolatePose(from, now, a);
      const double atTime = fromTime + a * span;
      for (const auto &u : slam::incrementsBetween(from, at, atTime - fromTime)) slam_->predict(robot, u, atTime);
      from = at;
      fromTime = atTime;
      ++counters_.placedAtAcquisition;
      w.apply(Eigen::Vector3d::Zero(), std::max(atTime, lastDataTime_));
    }
    for (const auto &u : slam::incrementsBetween(from, now, time - fromTime)) slam_->predict(robot, u, time);
    splitting_ = false;
    changed();
  } else if (!slam_->hasRobot(robot)) {
    ++counters_.odometryBeforeJoin;
  }
  t.lastReport = now;
  t.lastTime = time;
  t.hasReport = true;
  t.history.emplace_back(time, now);
  while (t.history.size() > 2 && t.history.front().first < time - options_.placementHistorySeconds) t.history.pop_front();
  lastDataTime_ = std::max(lastDataTime_, time);
  applyWaiting(false);
}

void SlamWorker::place(int robot, double takenAt, double arrivalTime, Placement apply) {
  RobotTrack &t = tracks_[robot];
  const auto now = [&] {
    ++counters_.placedAtArrival;
    apply(Eigen::Vector3d::Zero(), std::max(arrivalTime, lastDataTime_));
  };
  if (!std::isfinite(takenAt) || !t.hasReport) return now();
  if (takenAt > t.lastTime) {
    if (takenAt - t.lastTime > options_.maxPlacementWaitSeconds) return now();  // its odometry stalled
    auto at =
        std::upper_bound(t.waiting.begin(), t.waiting.end(), takenAt, [](double v, const Waiting &w) { return v < w.takenAt; });
    t.waiting.insert(at, Waiting{takenAt, std::move(apply)});
    return;
  }
  // Taken before the last odometry report: the robot's pose then, seen from its pose now.
  if (t.history.empty() || takenAt < t.history.front().first) return now();
  const auto after =
      std::lower_bound(t.history.begin(), t.history.end(), takenAt, [](const auto &h, double v) { return h.first < v; });
  Eigen::Vector3d then = after->second;
  if (after != t.history.begin() && after->first > takenAt) {
    const auto before = std::prev(after);
    then = interpolatePose(before->second, after->second, (takenAt - before->first) / (after->first - before->first));
  }
  ++counters_.placedAtAcquisition;
  apply(slam::relativePose(t.lastReport, then), std::max(takenAt, lastDataTime_));
}

template <typename Observation>
void SlamWorker::admit(const Observation &observation, long &ofUnknownRobots,
                       void (SlamWorker::*apply)(const Observation &, const Eigen::Vector3d &, double)) {
  if (!slam_->hasRobot(observation.robot)) {
    ++ofUnknownRobots;
    return;
  }
  place(observation.robot, observation.takenAt, observation.receivedAt,
        [this, observation, apply](const Eigen::Vector3d &delta, double time) { (this->*apply)(observation, delta, time); });
}

void SlamWorker::applyWaiting(bool all) {
  for (auto &[robot, t] : tracks_)
    while (!t.waiting.empty() && (all || t.waiting.front().takenAt + options_.maxPlacementWaitSeconds < lastDataTime_)) {
      const Waiting w = std::move(t.waiting.front());
      t.waiting.pop_front();
      ++counters_.placedAtArrival;
      w.apply(Eigen::Vector3d::Zero(), lastDataTime_);
    }
}

void SlamWorker::laserScan(const cairn::LaserScan &scan) {
  ++counters_.scans;
  admit(scan, counters_.scansOfUnknownRobots, &SlamWorker::applyLaser);
}

void SlamWorker::applyLaser(const cairn::LaserScan &scan, const Eigen::Vector3d &delta, double time) {
  const int robot = scan.robot;
  if (!slam_->hasRobot(robot)) return;
  const auto &lines = extractor_.extract(scan.ranges, scan.angleMin, scan.angleStep);
  std::vector<slam::LineObservation> obs;
  obs.reserve(lines.size());
  const auto mount = laserMounts_.find(robot);
  const Eigen::Vector3d placed = slam::composePoses(delta, mount != laserMounts_.end() ? mount->second : Eigen::Vector3d::Zero());
  const bool moved = !placed.isZero();
  for (const auto &l : lines) {
    const slam::LineObservation o = slam::toLineObservation(l, options_.rhoSigmaFloor, options_.alphaSigmaFloor);
    obs.push_back(moved ? slam::lineInRobotFrame(o, placed) : o);
  }
  if (!obs.empty() && options_.priorMap) {
    const slam::PriorMapOutcome out = options_.priorMap->localize(*slam_, robot, obs);
    counters_.priorMatched += out.matched;
    counters_.priorUnmatched += out.unmatched;
    if (!out.error.empty()) emit problem(QString::fromStdString("localization against the prior map: " + out.error));
  } else if (!obs.empty()) {
    slam_->observeLines(robot, time, obs);
  }
  if (time - lastDuplicateCheck_ > options_.duplicateCheckPeriod) {
    slam_->mergeDuplicates();
    lastDuplicateCheck_ = time;
  }
  lastDataTime_ = time;
  observed();
}

void SlamWorker::depthCloud(const cairn::DepthCloud &cloud) {
  ++counters_.clouds;
  admit(cloud, counters_.cloudsOfUnknownRobots, &SlamWorker::applyDepth);
}

void SlamWorker::applyDepth(const cairn::DepthCloud &cloud, const Eigen::Vector3d &delta, double time) {
  const int robot = cloud.robot;
  if (!slam_->hasRobot(robot)) return;
  // Camera frame → the robot frame raised to the sensor height (PlaneModel's z_r, the
  // default mount's height), then by `delta` into the robot's current frame.
  const auto own = depthMounts_.find(robot);
  const DepthMount &m = own != depthMounts_.end() ? own->second : options_.depthMount;
  const Eigen::Matrix3d Rd = Eigen::AngleAxisd(delta.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d mountR =
      (Eigen::AngleAxisd(m.yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(m.pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(m.roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Matrix3f R = (Rd * mountR).cast<float>();
  const Eigen::Vector3f t =
      (Rd * Eigen::Vector3d(m.x, m.y, m.z - options_.depthMount.z) + Eigen::Vector3d(delta.x(), delta.y(), 0.0)).cast<float>();
  std::vector<Eigen::Vector3f> points;
  points.reserve(cloud.pointCount());
  for (std::size_t i = 0; i < cloud.pointCount(); ++i)
    points.push_back(R * Eigen::Vector3f(cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]) + t);
  const auto planes = planeExtractor_.extract(points);
  std::vector<slam::PlaneObservation> obs;
  obs.reserve(planes.size());
  const double sr = options_.planeRhoSigmaFloor, sa = options_.planeAngleSigmaFloor;
  for (const auto &p : planes) {
    slam::PlaneObservation o;
    o.z = p.params;
    o.noise = p.covariance + Eigen::Vector3d(sr * sr, sa * sa, sa * sa).asDiagonal().toDenseMatrix();
    o.boundary = p.boundary;
    obs.push_back(std::move(o));
  }
  if (!obs.empty()) {
    counters_.planeObservations += long(obs.size());
    slam_->observePlanes(robot, time, obs);
  }
  lastDataTime_ = time;
  observed();
}

void SlamWorker::rangeBearing(const cairn::RangeBearingSightings &sightings) {
  ++counters_.landmarkReports;
  if (slam_->hasRobot(sightings.robot) && sightings.readings.empty()) {  // nothing in view: nothing to place
    lastDataTime_ = std::max(sightings.receivedAt, lastDataTime_);
    return;
  }
  admit(sightings, counters_.landmarksOfUnknownRobots, &SlamWorker::applyRangeBearing);
}

void SlamWorker::applyRangeBearing(const cairn::RangeBearingSightings &sightings, const Eigen::Vector3d &delta, double time) {
  const int robot = sightings.robot;
  if (!slam_->hasRobot(robot)) return;
  const double sr = options_.landmarkRangeSigma, sb = options_.landmarkBearingSigma;
  const Eigen::Matrix2d R = Eigen::Vector2d(sr * sr, sb * sb).asDiagonal();
  const double rr = options_.robotRangeSigma, rb = options_.robotBearingSigma;
  const Eigen::Matrix2d robotR = Eigen::Vector2d(rr * rr, rb * rb).asDiagonal();
  const auto mount = rangeBearingMounts_.find(robot);
  const Eigen::Vector3d placed =
      slam::composePoses(delta, mount != rangeBearingMounts_.end() ? mount->second : Eigen::Vector3d::Zero());
  const bool moved = !placed.isZero();
  // The sighting as from the robot's origin, where the filter's model measures.
  auto onRobot = [&](const Eigen::Vector2d &z, const Eigen::Matrix2d &noise) -> std::optional<slam::RangeBearingModel::OnRobot> {
    if (!moved) return slam::RangeBearingModel::OnRobot{z, noise};
    return slam::RangeBearingModel::fromMount(placed, z, noise);
  };
  std::vector<slam::PointObservation> obs;
  std::vector<slam::RobotObservation> robots;
  obs.reserve(sightings.readings.size());
  for (const auto &r : sightings.readings) {
    const Eigen::Vector2d z(r.range, r.bearing);
    if (const auto seen = options_.robotSubjects.find(r.subject); r.subject > 0 && seen != options_.robotSubjects.end()) {
      if (seen->second != robot)
        if (const auto s = onRobot(z, robotR)) robots.push_back({seen->second, s->z, s->noise});
      continue;  // a robot is never a landmark (and never sees itself)
    }
    const int signature = r.subject > 0 ? r.subject : (r.barcode > 0 ? r.barcode : -1);
    if (const auto s = onRobot(z, R)) obs.push_back({s->z, s->noise, signature});
  }
  lastDataTime_ = time;
  if (obs.empty() && robots.empty()) return;
  if (!obs.empty()) {
    counters_.landmarkSightings += long(obs.size());
    slam_->observePoints(robot, time, obs);
  }
  if (!robots.empty()) {
    counters_.robotSightings += long(robots.size());
    const slam::ObservationOutcome out = slam_->observeRobots(robot, time, robots);
    counters_.robotSightingsRejected += long(robots.size()) - out.matched;
  }
  observed();
}

void SlamWorker::observed() {
  const long failures = slam_->statistics().consistencyFailures;
  if (failures > reportedConsistencyFailures_) {
    reportedConsistencyFailures_ = failures;
    emit problem(QString::fromStdString("SLAM consistency check failed: " + slam_->statistics().lastError));
  }
  changed();
}

void SlamWorker::reset() {
  slam_ = std::make_unique<slam::EkfSlam>(options_.filter);
  extractor_.resetStats();
  tracks_.clear();
  lastDataTime_ = 0.0;
  lastPublishDataTime_ = 0.0;
  lastDuplicateCheck_ = 0.0;
  reportedConsistencyFailures_ = 0;
  changed();
}

void SlamWorker::publishNow() {
  throttle_->stop();
  publish();
}

// Coalesces changes: at most one snapshot per 1/maxSnapshotRate, and the last change is
// always published (the timer fires once the interval has passed).
// On a simulated clock (a faster-than-real-time run) the interval is counted in data time,
// so the robots get as many corrected poses per simulated second at any speed; a change
// left over is published by the next one or by publishNow.
void SlamWorker::changed() {
  dirty_ = true;
  if (splitting_) return;  // deadReckoning() calls again once the step is whole
  if (runClockSimulated()) {
    const double interval = 1.0 / std::max(options_.maxSnapshotRate, 0.1);
    if (lastPublishMs_ < 0 || lastDataTime_ - lastPublishDataTime_ >= interval) publish();
    return;
  }
  if (throttle_->isActive()) return;
  const qint64 interval = static_cast<qint64>(std::ceil(1000.0 / std::max(options_.maxSnapshotRate, 0.1)));
  const qint64 now = clock_.elapsed();
  const qint64 since = lastPublishMs_ < 0 ? interval : now - lastPublishMs_;
  if (since >= interval)
    publish();
  else
    throttle_->start(static_cast<int>(interval - since));
}

void SlamWorker::publish() {
  if (!dirty_ && lastPublishMs_ >= 0) return;
  dirty_ = false;
  lastPublishMs_ = clock_.elapsed();
  lastPublishDataTime_ = lastDataTime_;
  ++counters_.snapshots;
  emit snapshotReady(slam_->snapshot(lastDataTime_));
}

}  // namespace cairn::runtime
