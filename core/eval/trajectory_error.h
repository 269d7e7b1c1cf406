#pragma once
// A run's trajectories against a sampled ground truth: the true pose at any time between
// two samples, and the ATE/RPE/NEES of an estimated track (eval/trajectory_metrics.h).

#include "eval/trajectory_metrics.h"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace cairn::eval {

struct TruthSample {
  double time = 0.0;  ///< [s] in the run's clock
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();
};

/// One pose of an estimated track (SLAM or dead reckoning).
struct TimedPose {
  double time = 0.0;
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// The true pose at `t`, linearly between the samples around it; none outside them or
/// across a gap of more than a second (the robot stalled or the file is damaged).
std::optional<Eigen::Vector3d> truthAt(const std::vector<TruthSample> &truth, double t);

/// The true pose at `t`, else the nearest sample's (across a gap); none without samples.
std::optional<Eigen::Vector3d> nearestTruth(const std::vector<TruthSample> &truth, double t);

/// Errors of `track` at the times the truth covers, RPE over 1 s.
TrajectoryErrors errorsOf(const std::vector<TimedPose> &track, const std::vector<TruthSample> &truth);

/// [m] the length of the true path.
double distanceDriven(const std::vector<TruthSample> &truth);

}  // namespace cairn::eval
