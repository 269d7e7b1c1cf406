#include "slam/range_bearing_model.h"

#include "slam/angle.h"

#include <algorithm>
#include <cmath>

namespace cairn::slam {

RangeBearingModel::Prediction RangeBearingModel::predict(const Eigen::Vector3d &robot, const Feature &point) {
  const double dx = point(0) - robot(0);
  const double dy = point(1) - robot(1);
  // A landmark at the robot's centre has no bearing; keep the Jacobian finite.
  const double q = std::max(dx * dx + dy * dy, 1e-12);
  const double r = std::sqrt(q);
  Prediction p;
  p.z << r, normaliseAngle(std::atan2(dy, dx) - robot(2));
  p.Hr << -dx / r, -dy / r, 0, dy / q, -dx / q, -1;
  p.Hf << dx / r, dy / r, -dy / q, dx / q;
  return p;
}

RangeBearingModel::Inverse RangeBearingModel::inverse(const Eigen::Vector3d &robot, const Measurement &z) {
  const double a = robot(2) + z(1);
  const double c = std::cos(a);
  const double s = std::sin(a);
  Inverse g;
  g.feature << robot(0) + z(0) * c, robot(1) + z(0) * s;
  g.Gr << 1, 0, -z(0) * s, 0, 1, z(0) * c;
  g.Gz << c, -z(0) * s, s, z(0) * c;
  return g;
}

RangeBearingModel::Measurement RangeBearingModel::residual(const Measurement &z, const Measurement &predicted) {
  return {z(0) - predicted(0), normaliseAngle(z(1) - predicted(1))};
}

std::optional<RangeBearingModel::OnRobot> RangeBearingModel::fromMount(const Eigen::Vector3d &mount, const Measurement &z,
                                                                       const Eigen::Matrix2d &noise) {
  const Inverse atMount = inverse(mount, z);
  if (!(atMount.feature.norm() > 1e-9)) return std::nullopt;
  const Prediction fromOrigin = predict(Eigen::Vector3d::Zero(), atMount.feature);
  const Eigen::Matrix2d J = fromOrigin.Hf * atMount.Gz;
  return OnRobot{fromOrigin.z, J * noise * J.transpose()};
}

}  // namespace cairn::slam
