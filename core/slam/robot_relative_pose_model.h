#pragma once
// One robot measuring where another is in its own frame (a downward camera on a quad-rotor
// over a ground robot, issue 18): z = R(θ_o)ᵀ (p_t − p_o), and optionally the heading
// difference θ_t − θ_o from a marker.

#include <Eigen/Core>

namespace cairn::slam {

class RobotRelativePoseModel {
 public:
  struct Prediction {
    Eigen::Vector3d z;          ///< (x, y, θ_t − θ_o), the last normalised
    Eigen::Matrix3d Hobserver;  ///< ∂h/∂(observing robot)
    Eigen::Matrix3d Htarget;    ///< ∂h/∂(observed robot)
  };

  static Prediction predict(const Eigen::Vector3d &observer, const Eigen::Vector3d &target);
};

}  // namespace cairn::slam
