#pragma once
// Motion of a robot that also moves sideways (a quad-rotor, issue 18): a displacement
// (dx, dy) in the body frame at the start of the step and a turn dθ, with the full 3×3
// covariance of that increment (the inertial odometry's, core/fusion/inertial_odometry.h):
//   x' = x + dx cos θ − dy sin θ,  y' = y + dx sin θ + dy cos θ,  θ' = θ + dθ.

#include <Eigen/Core>

namespace cairn::slam {

struct BodyMotionIncrement {
  Eigen::Vector3d delta = Eigen::Vector3d::Zero();       ///< (dx, dy, dθ), body frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of delta
  double duration = 0.0;                                 ///< s
};

class BodyMotionModel {
 public:
  using Pose = Eigen::Vector3d;
  struct Jacobians {
    Eigen::Matrix3d Fx;  ///< ∂x'/∂x
    Eigen::Matrix3d Fu;  ///< ∂x'/∂delta
  };
  static Pose predict(const Pose &pose, const BodyMotionIncrement &u);
  static Jacobians jacobians(const Pose &pose, const BodyMotionIncrement &u);
  /// F_u Σ F_uᵀ: the noise the step adds to the pose block.
  static Eigen::Matrix3d poseNoise(const Pose &pose, const BodyMotionIncrement &u);
};

}  // namespace cairn::slam
