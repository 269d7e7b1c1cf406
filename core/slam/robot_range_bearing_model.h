#pragma once
// One robot measuring range and bearing to another robot of the team: the same geometry as
// a point landmark, but the "feature" is the (x, y) of the other robot's pose block.

#include <Eigen/Core>

namespace cairn::slam {

class RobotRangeBearingModel {
 public:
  static constexpr int MeasurementDim = 2;
  using Measurement = Eigen::Vector2d;  ///< (range, bearing)

  struct Prediction {
    Measurement z;
    Eigen::Matrix<double, 2, 3> Hobserver;  ///< ∂h/∂(observing robot)
    Eigen::Matrix<double, 2, 3> Htarget;    ///< ∂h/∂(observed robot); θ column is zero
  };

  static Prediction predict(const Eigen::Vector3d &observer, const Eigen::Vector3d &target);
  static Measurement residual(const Measurement &z, const Measurement &predicted);
};

}  // namespace cairn::slam
