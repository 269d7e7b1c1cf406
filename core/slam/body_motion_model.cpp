#include "slam/body_motion_model.h"

#include "slam/angle.h"

#include <cmath>

namespace cairn::slam {

BodyMotionModel::Pose BodyMotionModel::predict(const Pose &pose, const BodyMotionIncrement &u) {
  const double c = std::cos(pose(2)), s = std::sin(pose(2));
  return Pose(pose(0) + c * u.delta(0) - s * u.delta(1), pose(1) + s * u.delta(0) + c * u.delta(1),
              normaliseAngle(pose(2) + u.delta(2)));
}

BodyMotionModel::Jacobians BodyMotionModel::jacobians(const Pose &pose, const BodyMotionIncrement &u) {
  const double c = std::cos(pose(2)), s = std::sin(pose(2));
  Jacobians J;
  J.Fx << 1, 0, -s * u.delta(0) - c * u.delta(1),  //
      0, 1, c * u.delta(0) - s * u.delta(1),       //
      0, 0, 1;
  J.Fu << c, -s, 0,  //
      s, c, 0,       //
      0, 0, 1;
  return J;
}

Eigen::Matrix3d BodyMotionModel::poseNoise(const Pose &pose, const BodyMotionIncrement &u) {
  const Eigen::Matrix3d Fu = jacobians(pose, u).Fu;
  return Fu * u.covariance * Fu.transpose();
}

}  // namespace cairn::slam
