#pragma once
// InertialOdometry: a quad-rotor's pose from its IMU alone (issue 18; seed §2.1.1: "flying
// robot uses inertial odometry"), drag-aided: a quad-rotor's thrust lies along its body
// z axis, so the horizontal specific force the accelerometer measures is the rotor drag
// −μ·v, and v = −(a − b)/μ gives the body velocity without integrating acceleration twice.
// The biases b are the means of the samples taken on the ground before take-off.
//
// What is left — white noise, the biases' random walk since calibration, the drag
// coefficient's uncertainty, the gyro — drifts the pose; increments() hands the SLAM
// filter each stretch's body-frame displacement with a covariance derived from those
// noise models (body_motion_model.h). Bias and drag errors are correlated in time while
// the filter's prediction noise is white: each is given the variance it accumulates over
// `correlationTime`, spread evenly over it, so the filter's covariance matches the true
// drift at that horizon and is conservative before it.
// Not thread-safe.

#include "slam/body_motion_model.h"

#include <Eigen/Core>

namespace cairn::fusion {

struct InertialOdometryOptions {
  double rotorDrag = 0.35;               ///< μ the odometry assumes [1/s]
  double rotorDragRelativeSigma = 0.05;  ///< its relative uncertainty (a calibrated airframe)
  double accelSigma = 0.05;              ///< white noise per sample [m/s²]
  double accelBiasRandomWalk = 0.0005;   ///< [m/s² per √s]
  double gyroSigma = 0.003;              ///< white noise per sample [rad/s]
  double gyroBiasRandomWalk = 0.0003;    ///< [rad/s per √s]
  double correlationTime = 10.0;         ///< [s] horizon at which correlated errors are matched
};

class InertialOdometry {
 public:
  explicit InertialOdometry(InertialOdometryOptions options = {});

  /// One IMU sample: body-frame specific force (ax, ay) and yaw rate wz; `flying` says the
  /// body is airborne (on the ground the samples calibrate the biases instead).
  void addSample(double time, double ax, double ay, double wz, bool flying);

  /// The motion since the last call, in the body frame of the pose then, with its covariance.
  slam::BodyMotionIncrement takeIncrement();
  /// The integrated pose in the frame it started in (x, y, θ).
  const Eigen::Vector3d &pose() const { return pose_; }
  void setPose(const Eigen::Vector3d &pose) { pose_ = pose; }
  /// Bias estimates from the ground samples (accel x, accel y, gyro z).
  Eigen::Vector3d biases() const;
  long groundSamples() const { return groundCount_; }
  /// Body velocity the odometry infers from the last sample [m/s].
  const Eigen::Vector2d &velocity() const { return velocity_; }

 private:
  InertialOdometryOptions options_;
  Eigen::Vector3d pose_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d groundSum_ = Eigen::Vector3d::Zero();
  long groundCount_ = 0;
  double lastTime_ = 0.0;
  bool started_ = false;
  double airborneSeconds_ = 0.0;  ///< since take-off: how far the biases have walked
  Eigen::Vector2d velocity_ = Eigen::Vector2d::Zero();
  slam::BodyMotionIncrement pending_;
};

}  // namespace cairn::fusion
