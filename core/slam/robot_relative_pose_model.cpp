#include "slam/robot_relative_pose_model.h"

#include "slam/angle.h"

#include <cmath>

namespace cairn::slam {

RobotRelativePoseModel::Prediction RobotRelativePoseModel::predict(const Eigen::Vector3d &observer,
                                                                   const Eigen::Vector3d &target) {
  const double c = std::cos(observer(2)), s = std::sin(observer(2));
  const double dx = target(0) - observer(0), dy = target(1) - observer(1);
  Prediction p;
  p.z << c * dx + s * dy, -s * dx + c * dy, normaliseAngle(target(2) - observer(2));
  // Rows: x, y, heading. Columns: x, y, θ of the block.
  p.Hobserver << -c, -s, -s * dx + c * dy,  //
      s, -c, -c * dx - s * dy,              //
      0, 0, -1;
  p.Htarget << c, s, 0,  //
      -s, c, 0,          //
      0, 0, 1;
  return p;
}

}  // namespace cairn::slam
