#pragma once
// The pose-fusion filter's state (SPEC §8, App. A): the dead-reckoning pose, the two
// headings it is built from (wheels and gyro) and the sensor errors the filter estimates.
// The Kalman filter runs on the errors of these (true − estimate); after every update the
// estimated errors are added here and reset to zero (indirect feedback).
#include <Eigen/Core>

namespace cairn::fusion {

/// Indices into State. Angles in radians, unwrapped (a full turn is 2π, not 0).
enum StateIndex : int {
  kX = 0,          ///< position, metres (world frame)
  kY,              ///<
  kWheelHeading,   ///< θ_w: heading integrated from the wheel encoders
  kGyroHeading,    ///< θ_g: heading integrated from the gyro (the pose's heading)
  kLeftScale,      ///< k_L: true left wheel travel = encoder travel · (1 + k_L)
  kRightScale,     ///< k_R
  kBaseError,      ///< k_b: true wheel distance = nominal · (1 + k_b)
  kGyroScale,      ///< k_g: gyro rate = (1 + k_g) · true rate + b_g
  kGyroBias,       ///< b_g, rad/s
  kAccelVelocity,  ///< v_a: speed integrated from the accelerometer, m/s
  kAccelScale,     ///< k_a: accelerometer = (1 + k_a) · true acceleration + b_a
  kAccelBias,      ///< b_a, m/s²
  kCompassBias,    ///< b_c: compass heading = true heading + b_c, radians
  kStateSize
};

using State = Eigen::Matrix<double, kStateSize, 1>;
using Covariance = Eigen::Matrix<double, kStateSize, kStateSize>;
using Jacobian = Eigen::Matrix<double, kStateSize, kStateSize>;
using RowJacobian = Eigen::Matrix<double, 1, kStateSize>;

/// The increments of one filter step, ending at `time`.
struct MotionInput {
  double time = 0.0;         ///< end of the step, seconds (the robot's clock)
  double dt = 0.0;           ///< step length, seconds
  double leftTravel = 0.0;   ///< encoder travel over the step with the nominal wheel, metres
  double rightTravel = 0.0;  ///<
  double gyroRate = 0.0;     ///< raw gyro reading for the step, rad/s
  double accel = 0.0;        ///< raw longitudinal accelerometer reading, m/s²
  bool hasAccel = true;      ///< false: v_a follows the wheels (no accelerometer)
};

/// The noise one step adds (the process noise's sources, each a standard deviation).
struct ProcessNoise {
  double leftTravel = 0.0, rightTravel = 0.0;  ///< wheel slip over the step, metres
  double gyroRate = 0.0;                       ///< reading noise, rad/s
  double accel = 0.0;                          ///< reading noise, m/s²
  double gyroBiasStep = 0.0;                   ///< bias random walk over the step, rad/s
  double scaleStep = 0.0;                      ///< scale factors' slow drift over the step
};

}  // namespace cairn::fusion
