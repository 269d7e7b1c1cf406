#pragma once
// The feed from the coordinator's decoded reports to the SLAM worker on its own thread, and
// the worker's snapshots back into the world frame. The mapping of report fields onto SLAM
// calls lives here only: a DeadReckoningData report (x, y, θ in the robot's own odometry
// frame) predicts that robot; a reassembled laser scan, depth cloud or range-bearing
// sighting updates the map. A robot joins SLAM at its first dead-reckoning report, at its
// start pose (setStartPose) composed with that report (the odometry frame starts at the
// true start pose on boot), or, without a start pose, at the report's pose. All times given
// to SLAM are seconds since start() on the coordinator's clock, so odometry and scans share
// one clock. With ReportTiming::Device (the default) a report that carries the robot's
// clock (layout version 2: odometry, IMU, laser, depth and landmark reports) is timed by it,
// mapped onto the coordinator's clock by the robot's DeviceClock (offset and drift from the
// stream), and a scan is placed by the pose at its acquisition (SlamWorker); reports without
// it, and everything with ReportTiming::Arrival, are timed by their arrival.
//
// Motion input (setMotionSource, before start()): Wheels feeds each DeadReckoningData
// report's own x, y, θ; Fused feeds, for a robot that sends ImuData, the pose-fusion
// filter's pose for that report instead (pose_fusion_feed.h: wheels + gyro + compass, in
// the odometry frame, starting at the wheel pose), at the report's arrival time. The
// deadReckoningFed signal and the map→odometry correction keep using the wheel pose: the
// robot steers by its own wheel odometry, so the correction must map into that frame
// (C = S ⊕ W⁻¹ with W the wheel pose of the report whose fused pose S was predicted from).
// The filter runs with Wheels too, for every robot that sends ImuData: the console's
// pose-fusion view shows what it would give, whichever input SLAM is fed.
//
// For every robot in a snapshot the feed also estimates the map→odometry correction
// C = S ⊕ D⁻¹ (SLAM pose S ⊖ the dead-reckoning pose D it was predicted from). The D a
// snapshot was estimated from is the last one handed to the SLAM thread before the snapshot
// was taken, recorded on that thread, so the pairing is exact.
//
// Thread affinity: the coordinator's thread; the worker lives on the SLAM thread and is
// reached by queued calls only.

#include "runtime/map_frame.h"
#include "runtime/pose_fusion_feed.h"
#include "runtime/slam_worker.h"

#include "eval/trajectory_error.h"
#include "slam/prior_map.h"
#include "slam/slam_snapshot.h"
#include "team/device_clock.h"

#include <QHash>
#include <QObject>

#include <Eigen/Core>

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <vector>

class QThread;

namespace cairn {
class Coordinator;
struct DecodedReport;
}  // namespace cairn

namespace cairn::runtime {

/// A pose with its time (seconds since start()) and covariance, world frame.
using TimedPose = eval::TimedPose;

class SlamFeed : public QObject {
  Q_OBJECT
 public:
  SlamFeed(Coordinator *coordinator, SlamWorkerOptions options, bool keepTrajectories, QObject *parent = nullptr);
  ~SlamFeed() override;  ///< stop()

  /// Starts the SLAM thread and feeds it from now on; times count from `originMs` (epoch).
  void start(qint64 originMs);
  /// Everything queued is processed, the last snapshot delivered, the thread stopped.
  void stop();
  bool running() const { return worker_ != nullptr; }

  void setStartPose(int robot, const Eigen::Vector3d &pose);
  /// Wheels (the default) or Fused; before start().
  void setMotionSource(MotionSource source) { motion_ = source; }
  MotionSource motionSource() const { return motion_; }
  /// Device (the default) or Arrival; before start().
  void setReportTiming(ReportTiming timing) { timing_ = timing; }
  ReportTiming reportTiming() const { return timing_; }
  /// The robot's clock as estimated from its reports; null before one carried its time.
  const DeviceClock *deviceClock(int robot) const {
    const auto it = clocks_.find(robot);
    return it == clocks_.end() ? nullptr : &it.value();
  }
  /// Fused or Calibrated: whether the robot's motion input went through the filter (it sent ImuData).
  bool fusedRobot(int robot) const { return motion_ != MotionSource::Wheels && fusion_ && fusion_->fuses(robot); }
  /// The pose-fusion adapter (its filters, traces and counters) whatever the motion
  /// source; null before start().
  const PoseFusionFeed *poseFusion() const { return fusion_.get(); }
  /// Where the filter's frame origin lies in the world frame (map_frame.h); before start().
  void setMapOrigin(const Eigen::Vector2d &origin) { mapOrigin_ = origin; }
  Eigen::Vector2d mapOrigin() const { return mapOrigin_; }
  /// Localization mode: the team is localized against these walls (world frame).
  void setPriorMap(slam::PriorMap walls);
  /// Where the robot carries its laser (x, y [m], yaw [rad]); before or after start().
  void setLaserMount(int robot, const Eigen::Vector3d &mount);
  /// Its depth camera (SlamWorker::setDepthMount) and range-bearing sensor (x, y, yaw);
  /// before or after start().
  void setDepthMount(int robot, const DepthMount &mount);
  void setRangeBearingMount(int robot, const Eigen::Vector3d &mount);
  /// The mounts set, by robot (what the worker is given).
  const QHash<int, Eigen::Vector3d> &laserMounts() const { return laserMounts_; }
  const QHash<int, DepthMount> &depthMounts() const { return depthMounts_; }
  const QHash<int, Eigen::Vector3d> &rangeBearingMounts() const { return rangeBearingMounts_; }
  /// Subjects of range-bearing sightings that are robots of the team (subject → robot ID,
  /// ReplayReader::robotSubjects for a replayed dataset): observed as robots, not landmarks.
  void setRobotSubjects(const QHash<int, int> &subjects);

  const std::optional<slam::SlamSnapshot> &latestSnapshot() const { return latest_; }
  /// Valid after stop(): what the worker counted.
  const SlamWorkerCounters &counters() const { return finalCounters_; }
  /// How many calls wait for the SLAM thread; readable from any thread (a stepped clock
  /// holds simulated time back while it is long, so the filter keeps up at any speed).
  std::shared_ptr<const std::atomic<int>> backlog() const { return backlog_; }
  /// With keepTrajectories: SLAM pose estimates per robot (one per snapshot) and the
  /// dead-reckoning poses put into the world frame by the start pose.
  const std::map<int, std::vector<TimedPose>> &slamTrajectories() const { return slamTrack_; }
  const std::map<int, std::vector<TimedPose>> &deadReckoningTrajectories() const { return drTrack_; }

 signals:
  /// A robot's raw dead-reckoning pose (its odometry frame), as it was fed.
  void deadReckoningFed(int robot, const Eigen::Vector3d &pose);
  /// The map→odometry correction C of a robot, from the snapshot about to be published.
  void correctionEstimated(int robot, const Eigen::Vector3d &correction);
  void snapshotReady(const cairn::slam::SlamSnapshot &snapshot);
  /// A pose-fusion step of a robot (whatever SLAM's motion input): the filter's pose in the
  /// world frame at `time` (seconds from the feed's origin); `frameTurn` turns the filter's
  /// odometry frame into the world's. The filter is poseFusion()->filter(robot).
  void poseFused(int robot, double time, const Eigen::Vector3d &worldPose, double frameTurn);
  void problem(const QString &message);

 private:
  void onReport(const DecodedReport &report);
  /// Hands one motion pose (odometry frame) to SLAM; `wheels` is the robot's own wheel pose
  /// of the same report (for the correction), equal to `motion` with Wheels.
  void feedMotion(int robot, const Eigen::Vector3d &motion, const Eigen::Vector3d &wheels, double t);
  void onSnapshot(const slam::SlamSnapshot &filterFrame, const std::map<int, Eigen::Vector3d> &fedDeadReckoning);
  /// A report's time for SLAM [s since start()]: with Device timing and a device time, that
  /// time on the coordinator's clock (never later than its arrival), else its arrival.
  double timeOf(int robot, double deviceSeconds, double arrivalEpochS) const;
  /// Runs `call(worker)` on the SLAM thread, queued behind what came before.
  template <typename Call>
  void post(Call call) {
    if (!worker_) return;
    backlog_->fetch_add(1, std::memory_order_relaxed);
    QMetaObject::invokeMethod(
        worker_,
        [w = worker_, call, backlog = backlog_] {
          call(w);
          backlog->fetch_sub(1, std::memory_order_relaxed);
        },
        Qt::QueuedConnection);
  }

  Coordinator *coordinator_;
  SlamWorkerOptions options_;
  bool keepTrajectories_ = false;
  QThread *thread_ = nullptr;
  SlamWorker *worker_ = nullptr;  ///< lives on thread_, deleted there
  qint64 originMs_ = 0;
  Eigen::Vector2d mapOrigin_ = Eigen::Vector2d::Zero();
  std::optional<slam::PriorMap> priorMap_;  ///< world frame
  QHash<int, Eigen::Vector3d> startPoses_;
  MotionSource motion_ = MotionSource::Wheels;
  ReportTiming timing_ = ReportTiming::Device;
  QHash<int, DeviceClock> clocks_;
  std::unique_ptr<PoseFusionFeed> fusion_;  ///< made at start()
  QHash<int, bool> joined_;
  QHash<int, Eigen::Vector3d> laserMounts_;  ///< handed to the worker at start() and on change
  QHash<int, DepthMount> depthMounts_;       ///< the same
  QHash<int, Eigen::Vector3d> rangeBearingMounts_;
  /// Dead reckoning integrated from velocity-only reports (an imported MRCLAM session has
  /// v and w, no pose): the command in force until the next report, as the dataset means.
  struct VelocityDeadReckoning {
    double lastS = 0, v = 0, w = 0;
    Eigen::Vector3d pose = Eigen::Vector3d::Zero();
  };
  QHash<int, VelocityDeadReckoning> velocityDr_;
  Eigen::Vector3d integrateVelocity(int robot, double v, double w, double t);
  /// The wheel pose of the last motion input handed to the worker per robot: written and
  /// read on the SLAM thread only (in the call that feeds the worker and in the snapshot's
  /// emission).
  std::shared_ptr<std::map<int, Eigen::Vector3d>> fedToSlam_ = std::make_shared<std::map<int, Eigen::Vector3d>>();
  /// Calls posted to the SLAM thread and not yet run (a stepped clock waits on it).
  std::shared_ptr<std::atomic<int>> backlog_ = std::make_shared<std::atomic<int>>(0);
  std::optional<slam::SlamSnapshot> latest_;
  SlamWorkerCounters finalCounters_;
  std::map<int, std::vector<TimedPose>> slamTrack_, drTrack_;
};

}  // namespace cairn::runtime
