#pragma once
// Trajectory error measures: ATE after the best SE(2) alignment (no scale), unaligned ATE,
// translational RPE over a fixed time window, and NEES of the pose against ground truth.

#include <Eigen/Core>

#include <vector>

namespace cairn::eval {

struct PoseSample {
  double time = 0.0;
  Eigen::Vector3d estimate;
  Eigen::Vector3d truth;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< zero when there is none (dead reckoning)
};

struct TrajectoryErrors {
  double ateAligned = 0.0;    ///< [m] RMSE after rotation + translation alignment
  double ateUnaligned = 0.0;  ///< [m] RMSE in the map frame
  double rpe = 0.0;           ///< [m] RMSE of relative translation error over the window
  double neesMean = 0.0;      ///< mean of eᵀ P⁻¹ e (3 dof: 3 when consistent); 0 without covariances
  /// Shares of the samples with covariance whose NEES lies above / below the two-sided 95 %
  /// interval of χ²₃ (kNeesBounds95): 0.025 each for a consistent filter. Per sample, so the
  /// strong correlation of a run's samples over time does not fake a tight bound.
  double neesShareAbove = 0.0;
  double neesShareBelow = 0.0;
  int samples = 0;
};

/// The two-sided 95 % interval of a consistent 3-dof pose NEES: χ²₃ at 0.025 and 0.975.
struct NeesBounds {
  double low = 0.0, high = 0.0;
};
NeesBounds neesBounds95();

TrajectoryErrors evaluateTrajectory(const std::vector<PoseSample> &samples, double rpeWindow);

}  // namespace cairn::eval
