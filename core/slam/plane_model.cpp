#include "slam/plane_model.h"

#include "slam/angle.h"

#include <cmath>
#include <numbers>

namespace cairn::slam {

PlaneModel::Prediction PlaneModel::predict(const Eigen::Vector3d &robot, const Feature &plane) const {
  const double x = robot(0);
  const double y = robot(1);
  const double zr = sensorHeight_;
  const double ct = std::cos(plane(1));
  const double st = std::sin(plane(1));
  const double cp = std::cos(plane(2));
  const double sp = std::sin(plane(2));
  Prediction p;
  double rhoL = plane(0) - (x * ct * sp + y * st * sp + zr * cp);
  double thetaL = plane(1) - robot(2);
  double phiL = plane(2);
  p.Hr << -ct * sp, -st * sp, 0, 0, 0, -1, 0, 0, 0;
  p.Hf << 1, x * st * sp - y * ct * sp, -(x * ct * cp + y * st * cp - zr * sp), 0, 1, 0, 0, 0, 1;
  if (rhoL < 0) {
    rhoL = -rhoL;
    thetaL += std::numbers::pi;
    phiL = std::numbers::pi - phiL;
    p.Hr.row(0) *= -1.0;
    p.Hf.row(0) *= -1.0;
    p.Hr.row(2) *= -1.0;
    p.Hf.row(2) *= -1.0;
    p.flipped = true;
  }
  p.z << rhoL, normaliseAngle(thetaL), phiL;
  return p;
}

PlaneModel::Inverse PlaneModel::inverse(const Eigen::Vector3d &robot, const Measurement &z) const {
  const double x = robot(0);
  const double y = robot(1);
  const double zr = sensorHeight_;
  double theta = z(1) + robot(2);
  double phi = z(2);
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  const double cp = std::cos(phi);
  const double sp = std::sin(phi);
  double rho = z(0) + x * ct * sp + y * st * sp + zr * cp;
  const double dTheta = (-x * st + y * ct) * sp;
  const double dPhi = x * ct * cp + y * st * cp - zr * sp;
  Inverse g;
  g.Gr << ct * sp, st * sp, dTheta, 0, 0, 1, 0, 0, 0;
  g.Gz << 1, dTheta, dPhi, 0, 1, 0, 0, 0, 1;
  if (rho < 0) {
    rho = -rho;
    theta += std::numbers::pi;
    phi = std::numbers::pi - phi;
    g.Gr.row(0) *= -1.0;
    g.Gz.row(0) *= -1.0;
    g.Gr.row(2) *= -1.0;
    g.Gz.row(2) *= -1.0;
  }
  g.feature << rho, normaliseAngle(theta), phi;
  return g;
}

PlaneModel::Measurement PlaneModel::residual(const Measurement &z, const Measurement &predicted) {
  return {z(0) - predicted(0), normaliseAngle(z(1) - predicted(1)), z(2) - predicted(2)};
}

}  // namespace cairn::slam
