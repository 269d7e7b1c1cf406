#pragma once
// SLAM's estimates into the live session (issue 15): every robot's corrected pose with its
// covariance, decimated to a set rate of data time, into estimated_poses; the map (lines,
// planes, points and the online occupancy grid) into map_snapshots at a set interval and
// once more at the end. Rows go through the SessionRecorder to the report writer's thread
// (its batches and back-pressure); nothing here touches the database. The rows' format is
// runtime/map_snapshot_format.h.
//
// Thread affinity: the Coordinator's (snapshots arrive there from the SlamFeed).

#include "fusion/pose_fusion_filter.h"
#include "maps/occupancy_grid.h"
#include "slam/slam_snapshot.h"

#include <functional>
#include <map>
#include <optional>

namespace cairn {
class SessionRecorder;
}

namespace cairn::runtime {

struct SlamRecordingOptions {
  double estimateRateHz = 10.0;  ///< [Hz] of data time, per robot; 0: no estimated poses
  double mapInterval = 10.0;     ///< [s] of data time between map snapshots; 0: only the one at the end
  bool finalMap = true;          ///< the map at the end of the session
};

struct SlamRecordingCounters {
  long poses = 0;            ///< estimated poses handed to the recorder
  long fusionEstimates = 0;  ///< pose-fusion estimates (pose and sensor errors) handed to it
  long mapSnapshots = 0;     ///< map snapshots (features and grid count as one)
};

class SlamRecording {
 public:
  using GridSource = std::function<maps::OccupancyGrid()>;
  SlamRecording(SlamRecordingOptions options, GridSource grid) : options_(options), grid_(std::move(grid)) {}

  /// Records into `recorder` (nullptr: nothing) from now; snapshot times count from `originS` (epoch seconds).
  void begin(SessionRecorder *recorder, double originS);
  /// A SLAM snapshot (world frame): the poses that are due, the map when its interval has passed.
  void onSnapshot(const slam::SlamSnapshot &snapshot);
  /// One pose-fusion step of a robot at `time` (seconds from the origin, as snapshots): its
  /// pose in the world frame and the filter's state (odometry frame, turned by `frameTurn`
  /// into the world), when due at the estimate rate.
  void onPoseFusion(int robot, double time, const Eigen::Vector3d &worldPose, double frameTurn,
                    const fusion::PoseFusionFilter &filter);
  /// The final map: `last` (the last snapshot, if any) and the grid as it is now. Stops recording.
  void finish(const std::optional<slam::SlamSnapshot> &last);

  const SlamRecordingCounters &counters() const { return counters_; }
  const SlamRecordingOptions &options() const { return options_; }

 private:
  void recordMap(const slam::SlamSnapshot *snapshot, double time);

  SlamRecordingOptions options_;
  GridSource grid_;
  SessionRecorder *recorder_ = nullptr;
  double originS_ = 0.0;
  std::map<int, double> nextPoseDue_;    ///< robot → data time its next pose is due
  std::map<int, double> nextFusionDue_;  ///< the same for the pose-fusion estimates
  std::optional<double> nextMapDue_;
  double lastMapTime_ = -1.0;
  SlamRecordingCounters counters_;
};

}  // namespace cairn::runtime
