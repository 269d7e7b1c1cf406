#include "runtime/slam_recording.h"

#include "runtime/map_snapshot_format.h"

#include "recording/session_recorder.h"

#include <cmath>

namespace cairn::runtime {

void SlamRecording::begin(SessionRecorder *recorder, double originS) {
  recorder_ = recorder;
  originS_ = originS;
  nextPoseDue_.clear();
  nextFusionDue_.clear();
  nextMapDue_.reset();
  lastMapTime_ = -1.0;
}

void SlamRecording::onSnapshot(const slam::SlamSnapshot &s) {
  if (!recorder_) return;
  if (options_.estimateRateHz > 0) {
    const double period = 1.0 / options_.estimateRateHz;
    std::vector<EstimatedPose> poses;
    for (const auto &r : s.robots) {
      if (!r.pose.allFinite()) continue;
      // Due times advance by whole periods, so the mean rate is the set one whatever the
      // snapshots' spacing; after a gap the next pose is a period on.
      const auto due = nextPoseDue_.try_emplace(r.id, s.time).first;
      if (s.time < due->second) continue;
      due->second = due->second + period > s.time ? due->second + period : s.time + period;
      EstimatedPose p;
      p.robot = r.id;
      p.timeS = originS_ + s.time;
      p.x = r.pose.x();
      p.y = r.pose.y();
      p.theta = r.pose.z();
      p.covariance.reserve(9);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) p.covariance.push_back(static_cast<float>(r.covariance(i, j)));
      poses.push_back(std::move(p));
    }
    counters_.poses += long(poses.size());
    if (!poses.empty()) recorder_->recordEstimatedPoses(poses);
  }
  if (options_.mapInterval > 0) {
    if (!nextMapDue_) nextMapDue_ = s.time + options_.mapInterval;
    if (s.time >= *nextMapDue_) {
      recordMap(&s, s.time);
      nextMapDue_ = s.time + options_.mapInterval;
    }
  }
}

void SlamRecording::onPoseFusion(int robot, double time, const Eigen::Vector3d &worldPose, double frameTurn,
                                 const fusion::PoseFusionFilter &filter) {
  if (!recorder_ || !(options_.estimateRateHz > 0) || !worldPose.allFinite()) return;
  const auto due = nextFusionDue_.try_emplace(robot, time).first;
  if (time < due->second) return;
  const double period = 1.0 / options_.estimateRateHz;
  due->second = due->second + period > time ? due->second + period : time + period;
  PoseFusionEstimate e;
  e.pose.robot = robot;
  e.pose.timeS = originS_ + time;
  e.pose.x = worldPose.x();
  e.pose.y = worldPose.y();
  e.pose.theta = worldPose.z();
  // (x, y, θ) of the filter, its odometry frame turned into the world's.
  const int index[3] = {fusion::kX, fusion::kY, fusion::kGyroHeading};
  Eigen::Matrix3d P;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) P(i, j) = filter.covariance()(index[i], index[j]);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R.topLeftCorner<2, 2>() << std::cos(frameTurn), -std::sin(frameTurn), std::sin(frameTurn), std::cos(frameTurn);
  const Eigen::Matrix3d world = R * P * R.transpose();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e.pose.covariance.push_back(static_cast<float>(world(i, j)));
  for (const int k : {fusion::kLeftScale, fusion::kRightScale, fusion::kBaseError, fusion::kGyroScale, fusion::kGyroBias,
                      fusion::kAccelScale, fusion::kAccelBias, fusion::kCompassBias}) {
    e.errors.push_back(filter.state()[k]);
    e.errors.push_back(std::sqrt(std::max(0.0, filter.covariance()(k, k))));
  }
  ++counters_.fusionEstimates;
  recorder_->recordPoseFusion({e});
}

void SlamRecording::finish(const std::optional<slam::SlamSnapshot> &last) {
  if (recorder_ && options_.finalMap) recordMap(last ? &*last : nullptr, last ? last->time : lastMapTime_);
  recorder_ = nullptr;
}

void SlamRecording::recordMap(const slam::SlamSnapshot *snapshot, double time) {
  std::vector<MapSnapshotRow> rows;
  if (snapshot) rows.push_back(map_snapshot::featuresRow(*snapshot));
  if (grid_)
    if (const maps::OccupancyGrid g = grid_(); !g.empty()) rows.push_back(map_snapshot::gridRow(g));
  if (rows.empty()) return;
  for (MapSnapshotRow &r : rows) r.timeS = originS_ + std::max(time, 0.0);
  lastMapTime_ = time;
  ++counters_.mapSnapshots;
  recorder_->recordMapSnapshots(std::move(rows));
}

}  // namespace cairn::runtime
