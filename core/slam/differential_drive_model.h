#pragma once
// Motion model of SPEC §7 Prediction: x' = x + Δs cos(θ + Δθ/2), y' = y + Δs sin(θ + Δθ/2),
// θ' = θ + Δθ, with noise on (Δs, Δθ). Variances grow with distance and turn (not with
// the square of each increment), so the noise does not depend on the odometry rate.

#include "slam/odometry_increment.h"

#include <Eigen/Core>

namespace cairn::slam {

struct MotionNoiseOptions {
  double distanceVariancePerMetre = 0.002;  ///< var(Δs) per metre driven [m²/m]
  double headingVariancePerRadian = 0.004;  ///< var(Δθ) per radian turned [rad²/rad]
  double headingVariancePerMetre = 0.002;   ///< var(Δθ) per metre driven [rad²/m]
  double distanceVariancePerSecond = 0.0;   ///< time floor for var(Δs) [m²/s]
  double headingVariancePerSecond = 0.0;    ///< time floor for var(Δθ) [rad²/s]
};

class DifferentialDriveModel {
 public:
  using Pose = Eigen::Vector3d;

  struct Jacobians {
    Eigen::Matrix3d Fx;              ///< ∂x'/∂x
    Eigen::Matrix<double, 3, 2> Fu;  ///< ∂x'/∂(Δs, Δθ)
  };

  explicit DifferentialDriveModel(MotionNoiseOptions options = {}) : options_(options) {}

  const MotionNoiseOptions &options() const { return options_; }

  static Pose predict(const Pose &pose, const OdometryIncrement &u);
  static Jacobians jacobians(const Pose &pose, const OdometryIncrement &u);
  /// Covariance of (Δs, Δθ) for this increment.
  Eigen::Matrix2d incrementCovariance(const OdometryIncrement &u) const;
  /// F_u Q F_uᵀ: the noise the prediction adds to the robot's pose block.
  Eigen::Matrix3d poseNoise(const Pose &pose, const OdometryIncrement &u) const;

 private:
  MotionNoiseOptions options_;
};

}  // namespace cairn::slam
