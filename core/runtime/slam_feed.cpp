#include "runtime/slam_feed.h"

#include "slam/differential_drive_model.h"
#include "slam/odometry_increment.h"
#include "slam/pose_composition.h"
#include "team/coordinator.h"

#include <QCoreApplication>
#include <QThread>

#include <cmath>

namespace cairn::runtime {

namespace {

double field(const DecodedPayload &d, std::string_view name) {
  const FieldValue *f = d.find(name);
  return f && !f->values.empty() ? f->values.front() : std::nan("");
}

}  // namespace

SlamFeed::SlamFeed(Coordinator *coordinator, SlamWorkerOptions options, bool keepTrajectories, QObject *parent)
    : QObject(parent), coordinator_(coordinator), options_(std::move(options)), keepTrajectories_(keepTrajectories) {
  qRegisterMetaType<cairn::slam::SlamSnapshot>();
  qRegisterMetaType<cairn::LaserScan>();
}

SlamFeed::~SlamFeed() { stop(); }

void SlamFeed::setStartPose(int robot, const Eigen::Vector3d &pose) {
  startPoses_.insert(robot, pose);
  if (fusion_) fusion_->setStartHeading(robot, pose.z());
}

void SlamFeed::start(qint64 originMs) {
  if (thread_) return;
  originMs_ = originMs;
  if (!fusion_) {
    fusion_ = std::make_unique<PoseFusionFeed>();
    for (auto it = startPoses_.cbegin(); it != startPoses_.cend(); ++it) fusion_->setStartHeading(it.key(), it.value().z());
  }
  thread_ = new QThread(this);
  thread_->setObjectName(QStringLiteral("cairn-slam"));
  if (priorMap_) options_.priorMap = std::make_shared<const slam::PriorMap>(priorMap_->translated(-mapOrigin_));
  worker_ = new SlamWorker(options_);
  worker_->moveToThread(thread_);
  connect(thread_, &QThread::finished, worker_, &QObject::deleteLater);
  // Direct: runs on the SLAM thread as the snapshot is emitted, when fedToSlam_ holds exactly
  // the dead-reckoning poses the snapshot's robot poses were predicted from.
  connect(
      worker_, &SlamWorker::snapshotReady, worker_,
      [this, fed = fedToSlam_](const slam::SlamSnapshot &s) {
        QMetaObject::invokeMethod(
            this, [this, s, d = *fed] { onSnapshot(s, d); }, Qt::QueuedConnection);
      },
      Qt::DirectConnection);
  connect(worker_, &SlamWorker::problem, this, &SlamFeed::problem);
  for (auto it = laserMounts_.cbegin(); it != laserMounts_.cend(); ++it) worker_->setLaserMount(it.key(), it.value());
  for (auto it = depthMounts_.cbegin(); it != depthMounts_.cend(); ++it) worker_->setDepthMount(it.key(), it.value());
  for (auto it = rangeBearingMounts_.cbegin(); it != rangeBearingMounts_.cend(); ++it)
    worker_->setRangeBearingMount(it.key(), it.value());
  thread_->start();

  const double origin = originMs_ / 1000.0;
  connect(coordinator_, &Coordinator::reportReceived, this, &SlamFeed::onReport);
  // Each observation is timed (takenAt) when it was taken; a device time NaN leaves it NaN.
  auto timed = [this, origin](auto observation) {
    observation.takenAt = std::isfinite(observation.deviceTime) && timing_ == ReportTiming::Device
                              ? timeOf(observation.robot, observation.deviceTime, observation.receivedAt)
                              : std::nan("");
    observation.receivedAt -= origin;
    return observation;
  };
  connect(coordinator_, &Coordinator::laserScanReceived, this,
          [this, timed](const LaserScan &scan) { post([copy = timed(scan)](SlamWorker *w) { w->laserScan(copy); }); });
  connect(coordinator_, &Coordinator::depthCloudReceived, this,
          [this, timed](const DepthCloud &cloud) { post([copy = timed(cloud)](SlamWorker *w) { w->depthCloud(copy); }); });
  connect(coordinator_, &Coordinator::rangeBearingReceived, this, [this, timed](const RangeBearingSightings &sightings) {
    post([copy = timed(sightings)](SlamWorker *w) { w->rangeBearing(copy); });
  });
}

void SlamFeed::setRobotSubjects(const QHash<int, int> &subjects) {
  std::map<int, int> map;
  for (auto it = subjects.cbegin(); it != subjects.cend(); ++it) map[it.key()] = it.value();
  options_.robotSubjects = map;  // a worker started later begins with them
  post([map](SlamWorker *w) { w->setRobotSubjects(map); });
}

void SlamFeed::setLaserMount(int robot, const Eigen::Vector3d &mount) {
  laserMounts_.insert(robot, mount);
  post([robot, mount](SlamWorker *w) { w->setLaserMount(robot, mount); });
}

void SlamFeed::setDepthMount(int robot, const DepthMount &mount) {
  depthMounts_.insert(robot, mount);
  post([robot, mount](SlamWorker *w) { w->setDepthMount(robot, mount); });
}

void SlamFeed::setRangeBearingMount(int robot, const Eigen::Vector3d &mount) {
  rangeBearingMounts_.insert(robot, mount);
  post([robot, mount](SlamWorker *w) { w->setRangeBearingMount(robot, mount); });
}

void SlamFeed::setPriorMap(slam::PriorMap walls) {
  priorMap_ = std::move(walls);
  if (!worker_) return;  // start() hands it over
  auto inFilterFrame = std::make_shared<const slam::PriorMap>(priorMap_->translated(-mapOrigin_));
  post([inFilterFrame](SlamWorker *w) { w->setPriorMap(inFilterFrame); });
}

double SlamFeed::timeOf(int robot, double deviceSeconds, double arrivalEpochS) const {
  const double arrival = arrivalEpochS - originMs_ / 1000.0;
  const DeviceClock *clock = timing_ == ReportTiming::Device ? deviceClock(robot) : nullptr;
  if (!clock || !std::isfinite(deviceSeconds)) return arrival;
  return std::min(clock->toLocal(deviceSeconds) - originMs_ / 1000.0, arrival);
}

void SlamFeed::onReport(const DecodedReport &report) {
  if (!worker_ || !report.packetLayout) return;
  const int robot = report.robot;
  const double device = report.values.deviceTime();
  const double arrivalS = report.receivedAtMs / 1000.0;
  // Every report with the robot's clock refines its estimate (laser fragments too), before
  // the report itself is timed by it.
  if (std::isfinite(device)) clocks_[robot].observe(device, arrivalS);
  if (fusion_)
    for (const FusedMotion &m : fusion_->onReport(report)) {
      const double t = timeOf(m.robot, m.deviceTime, m.receivedAtMs / 1000.0);
      if (motion_ != MotionSource::Wheels)
        feedMotion(m.robot, motion_ == MotionSource::Fused ? m.fused : m.calibrated, m.wheels, t);
      const Eigen::Vector3d origin = startPoses_.value(m.robot, Eigen::Vector3d::Zero());
      emit poseFused(m.robot, t, slam::composePoses(origin, m.fused), origin.z());
    }
  if (report.packetLayout->name != "DeadReckoningData") return;
  const double t = timeOf(robot, device, arrivalS);
  Eigen::Vector3d dr(field(report.values, "x"), field(report.values, "y"), field(report.values, "theta"));
  if (!report.values.find("x") && report.values.find("v") && report.values.find("w"))
    dr = integrateVelocity(robot, field(report.values, "v"), field(report.values, "w"), t);
  if (dr.allFinite()) emit deadReckoningFed(robot, dr);  // the robot's own odometry frame: what it steers by
  if (fusedRobot(robot)) return;                         // its motion input comes from the filter (above)
  feedMotion(robot, dr, dr, t);
}

void SlamFeed::feedMotion(int robot, const Eigen::Vector3d &motion, const Eigen::Vector3d &wheels, double t) {
  const Eigen::Vector3d origin = startPoses_.value(robot, Eigen::Vector3d::Zero());
  if (!joined_.value(robot) && motion.allFinite()) {
    joined_.insert(robot, true);
    const Eigen::Vector3d pose = slam::composePoses(origin, motion) - Eigen::Vector3d(mapOrigin_.x(), mapOrigin_.y(), 0.0);
    post([robot, pose, t](SlamWorker *w) { w->addRobot(robot, pose.x(), pose.y(), pose.z(), t); });
  }
  if (keepTrajectories_ && motion.allFinite())
    drTrack_[robot].push_back({t, slam::composePoses(origin, motion), Eigen::Matrix3d::Zero()});
  post([fed = fedToSlam_, robot, motion, wheels, t](SlamWorker *w) {
    if (motion.allFinite() && wheels.allFinite()) (*fed)[robot] = wheels;
    w->deadReckoning(robot, motion.x(), motion.y(), motion.z(), t);
  });
}

Eigen::Vector3d SlamFeed::integrateVelocity(int robot, double v, double w, double t) {
  const bool known = velocityDr_.contains(robot);
  VelocityDeadReckoning &s = velocityDr_[robot];
  if (!std::isfinite(v) || !std::isfinite(w)) return s.pose;  // a bad report moves nothing
  if (known && t > s.lastS)
    s.pose = slam::DifferentialDriveModel::predict(s.pose, slam::OdometryIncrement::fromVelocity(s.v, s.w, t - s.lastS));
  if (!known || t > s.lastS) s.lastS = t;
  s.v = v;
  s.w = w;
  return s.pose;
}

void SlamFeed::onSnapshot(const slam::SlamSnapshot &filterFrame, const std::map<int, Eigen::Vector3d> &fedDeadReckoning) {
  const slam::SlamSnapshot snapshot = toWorldFrame(filterFrame, mapOrigin_);
  if (keepTrajectories_)
    for (const auto &r : snapshot.robots) {
      auto &track = slamTrack_[r.id];
      if (track.empty() || snapshot.time > track.back().time) track.push_back({snapshot.time, r.pose, r.covariance});
    }
  for (const auto &r : snapshot.robots)
    if (const auto d = fedDeadReckoning.find(r.id); d != fedDeadReckoning.end() && r.pose.allFinite())
      emit correctionEstimated(r.id, slam::composePoses(r.pose, slam::invertPose(d->second)));
  latest_ = snapshot;
  emit snapshotReady(snapshot);
}

void SlamFeed::stop() {
  if (!thread_) return;
  disconnect(coordinator_, nullptr, this, nullptr);
  if (worker_) {
    // Everything queued before this runs first; the last snapshot is then delivered below.
    SlamWorkerCounters counters;
    QMetaObject::invokeMethod(
        worker_,
        [w = worker_, &counters] {
          w->applyAllWaiting();
          w->publishNow();
          counters = w->counters();
        },
        Qt::BlockingQueuedConnection);
    finalCounters_ = counters;
    thread_->quit();
    thread_->wait();
    worker_ = nullptr;
    QCoreApplication::sendPostedEvents(this, QEvent::MetaCall);  // the snapshots still queued for us
  }
  thread_ = nullptr;
}

}  // namespace cairn::runtime
