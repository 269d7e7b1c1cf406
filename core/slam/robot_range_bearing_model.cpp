#include "slam/robot_range_bearing_model.h"

#include "slam/range_bearing_model.h"

namespace cairn::slam {

RobotRangeBearingModel::Prediction RobotRangeBearingModel::predict(const Eigen::Vector3d &observer,
                                                                   const Eigen::Vector3d &target) {
  const auto point = RangeBearingModel::predict(observer, target.head<2>());
  Prediction p;
  p.z = point.z;
  p.Hobserver = point.Hr;
  p.Htarget.setZero();
  p.Htarget.leftCols<2>() = point.Hf;
  return p;
}

RobotRangeBearingModel::Measurement RobotRangeBearingModel::residual(const Measurement &z, const Measurement &predicted) {
  return RangeBearingModel::residual(z, predicted);
}

}  // namespace cairn::slam
