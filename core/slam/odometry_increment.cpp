#include "slam/odometry_increment.h"

#include "slam/angle.h"

#include <cmath>
#include <numbers>

namespace cairn::slam {

double EncoderCalibration::metresPerPulse() const { return std::numbers::pi * wheelDiameter / (gearRatio * pulsesPerRevolution); }

WheelSpeeds wheelSpeedsForCommand(double v, double omega, double wheelBase) {
  return {v - omega * wheelBase / 2.0, v + omega * wheelBase / 2.0};
}

OdometryIncrement OdometryIncrement::fromVelocity(double v, double omega, double dt) { return {v * dt, omega * dt, dt}; }

OdometryIncrement OdometryIncrement::fromPoseIncrement(double distance, double heading, double dt) {
  return {distance, heading, dt};
}

OdometryIncrement OdometryIncrement::fromEncoderTicks(long leftTicks, long rightTicks, const EncoderCalibration &c, double dt) {
  const double cm = c.metresPerPulse();
  const double dUL = c.leftFactor * cm * static_cast<double>(leftTicks);
  const double dUR = c.rightFactor * cm * static_cast<double>(rightTicks);
  return {(dUR + dUL) / 2.0, (dUR - dUL) / (c.wheelBaseFactor * c.wheelBase), dt};
}

std::vector<OdometryIncrement> incrementsBetween(const Eigen::Vector3d &p0, const Eigen::Vector3d &p1, double dt) {
  const Eigen::Vector2d d = p1.head<2>() - p0.head<2>();
  const double dist = d.norm();
  const double dTheta = normaliseAngle(p1(2) - p0(2));
  if (dist < 1e-9) return {OdometryIncrement::fromPoseIncrement(0.0, dTheta, dt)};
  double rot1 = normaliseAngle(std::atan2(d(1), d(0)) - p0(2));
  double sign = 1.0;
  if (std::abs(rot1) > std::numbers::pi / 2) {
    rot1 = normaliseAngle(rot1 - std::numbers::pi);
    sign = -1.0;
  }
  const double rot2 = normaliseAngle(dTheta - rot1);
  return {OdometryIncrement::fromPoseIncrement(0.0, rot1, dt / 3), OdometryIncrement::fromPoseIncrement(sign * dist, 0.0, dt / 3),
          OdometryIncrement::fromPoseIncrement(0.0, rot2, dt / 3)};
}

}  // namespace cairn::slam
