#include "slam/differential_drive_model.h"

#include "slam/angle.h"

#include <cmath>

namespace cairn::slam {

DifferentialDriveModel::Pose DifferentialDriveModel::predict(const Pose &pose, const OdometryIncrement &u) {
  const double mid = pose(2) + u.heading / 2.0;
  return {pose(0) + u.distance * std::cos(mid), pose(1) + u.distance * std::sin(mid), normaliseAngle(pose(2) + u.heading)};
}

DifferentialDriveModel::Jacobians DifferentialDriveModel::jacobians(const Pose &pose, const OdometryIncrement &u) {
  const double mid = pose(2) + u.heading / 2.0;
  const double c = std::cos(mid);
  const double s = std::sin(mid);
  const double ds = u.distance;
  Jacobians J;
  J.Fx << 1, 0, -ds * s, 0, 1, ds * c, 0, 0, 1;
  J.Fu << c, -ds * s / 2.0, s, ds * c / 2.0, 0, 1;
  return J;
}

Eigen::Matrix2d DifferentialDriveModel::incrementCovariance(const OdometryIncrement &u) const {
  const double ds = std::abs(u.distance);
  const double dth = std::abs(u.heading);
  const double dt = std::abs(u.duration);
  Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
  Q(0, 0) = options_.distanceVariancePerMetre * ds + options_.distanceVariancePerSecond * dt;
  Q(1, 1) =
      options_.headingVariancePerRadian * dth + options_.headingVariancePerMetre * ds + options_.headingVariancePerSecond * dt;
  return Q;
}

Eigen::Matrix3d DifferentialDriveModel::poseNoise(const Pose &pose, const OdometryIncrement &u) const {
  const Jacobians J = jacobians(pose, u);
  return J.Fu * incrementCovariance(u) * J.Fu.transpose();
}

}  // namespace cairn::slam
