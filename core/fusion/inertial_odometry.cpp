#include "fusion/inertial_odometry.h"

#include "common/angle.h"

#include <algorithm>
#include <cmath>

namespace cairn::fusion {

InertialOdometry::InertialOdometry(InertialOdometryOptions options) : options_(options) {}

Eigen::Vector3d InertialOdometry::biases() const {
  return groundCount_ > 0 ? Eigen::Vector3d(groundSum_ / static_cast<double>(groundCount_)) : Eigen::Vector3d::Zero();
}

void InertialOdometry::addSample(double time, double ax, double ay, double wz, bool flying) {
  if (!std::isfinite(time) || !std::isfinite(ax) || !std::isfinite(ay) || !std::isfinite(wz)) return;
  const double dt = started_ ? time - lastTime_ : 0.0;
  lastTime_ = time;
  started_ = true;
  if (!flying) {
    groundSum_ += Eigen::Vector3d(ax, ay, wz);
    ++groundCount_;
    velocity_.setZero();
    pending_.duration += std::max(0.0, dt);
    return;
  }
  if (!(dt > 0.0) || dt > 1.0) return;  // a gap: nothing to integrate over
  const InertialOdometryOptions &o = options_;
  const Eigen::Vector3d b = biases();
  const double mu = o.rotorDrag;
  velocity_ = Eigen::Vector2d(-(ax - b(0)) / mu, -(ay - b(1)) / mu);
  const double turn = (wz - b(2)) * dt;

  // Mean: integrate in the frame of the pending increment's start, at mid-turn.
  auto &u = pending_;
  const double heading = u.delta(2) + 0.5 * turn;
  const double c = std::cos(heading), s = std::sin(heading);
  const Eigen::Vector2d step = velocity_ * dt;
  u.delta(0) += c * step(0) - s * step(1);
  u.delta(1) += s * step(0) + c * step(1);
  u.delta(2) += turn;
  u.duration += dt;
  {
    const double cp = std::cos(pose_(2) + 0.5 * turn), sp = std::sin(pose_(2) + 0.5 * turn);
    pose_(0) += cp * step(0) - sp * step(1);
    pose_(1) += sp * step(0) + cp * step(1);
    pose_(2) = normaliseAngle(pose_(2) + turn);
  }

  // Covariance, per axis of velocity: white noise integrated once (σ_a/μ · dt per
  // sample); the bias's error (its calibration spread, then its walk since take-off) as a
  // constant velocity error, matched at the correlation horizon; the drag's relative error
  // scales the velocity itself.
  airborneSeconds_ += dt;
  const double T = o.correlationTime;
  const double calibrationVar =
      groundCount_ > 0 ? o.accelSigma * o.accelSigma / static_cast<double>(groundCount_) : o.accelSigma * o.accelSigma;
  const double biasVar = calibrationVar + o.accelBiasRandomWalk * o.accelBiasRandomWalk * (airborneSeconds_ + T);
  const double white = (o.accelSigma / mu) * (o.accelSigma / mu) * dt * dt;
  const double biasPosVar = biasVar / (mu * mu) * T * dt;
  const double dragRel = o.rotorDragRelativeSigma * o.rotorDragRelativeSigma;
  Eigen::Matrix2d velocityPart;
  velocityPart << white + biasPosVar + dragRel * step(0) * step(0) / dt * T, dragRel * step(0) * step(1) / dt * T,
      dragRel * step(0) * step(1) / dt * T, white + biasPosVar + dragRel * step(1) * step(1) / dt * T;
  Eigen::Matrix2d rotation;
  rotation << c, -s, s, c;
  u.covariance.topLeftCorner<2, 2>() += rotation * velocityPart * rotation.transpose();
  const double gyroCalVar =
      groundCount_ > 0 ? o.gyroSigma * o.gyroSigma / static_cast<double>(groundCount_) : o.gyroSigma * o.gyroSigma;
  const double gyroBiasVar = gyroCalVar + o.gyroBiasRandomWalk * o.gyroBiasRandomWalk * (airborneSeconds_ + T);
  u.covariance(2, 2) += o.gyroSigma * o.gyroSigma * dt * dt + gyroBiasVar * T * dt;
}

slam::BodyMotionIncrement InertialOdometry::takeIncrement() {
  slam::BodyMotionIncrement out = pending_;
  out.delta(2) = normaliseAngle(out.delta(2));
  pending_ = slam::BodyMotionIncrement{};
  return out;
}

}  // namespace cairn::fusion
