#pragma once
// The one input of the differential-drive motion model (SPEC §7 Odometry) and its adapters:
// velocities over a time step, pose increments, or encoder ticks with UMBmark factors.

#include <Eigen/Core>

#include <vector>

namespace cairn::slam {

/// Wheel and encoder geometry of one robot (SPEC §7: c_m = π D_n / (n C_e)).
struct EncoderCalibration {
  double wheelDiameter = 0.1;        ///< D_n [m]
  double gearRatio = 1.0;            ///< n
  double pulsesPerRevolution = 512;  ///< C_e
  double leftFactor = 1.0;           ///< c_L (UMBmark)
  double rightFactor = 1.0;          ///< c_R (UMBmark)
  double wheelBase = 0.3;            ///< b_n [m]
  double wheelBaseFactor = 1.0;      ///< E_b (UMBmark)

  double metresPerPulse() const;  ///< c_m
};

/// Left and right wheel speeds for a (v, ω) command: v_R = v + ω b/2, v_L = v − ω b/2.
struct WheelSpeeds {
  double left = 0.0;
  double right = 0.0;
};
WheelSpeeds wheelSpeedsForCommand(double v, double omega, double wheelBase);

/// Distance travelled and heading change of one robot over one odometry step.
struct OdometryIncrement {
  double distance = 0.0;  ///< Δs [m]
  double heading = 0.0;   ///< Δθ [rad]
  double duration = 0.0;  ///< dt [s], used by time-proportional noise terms

  static OdometryIncrement fromVelocity(double v, double omega, double dt);
  static OdometryIncrement fromPoseIncrement(double distance, double heading, double dt = 0.0);
  static OdometryIncrement fromEncoderTicks(long leftTicks, long rightTicks, const EncoderCalibration &calibration,
                                            double dt = 0.0);
};

/// The motion between two poses (x, y, θ) as rotate–translate–rotate increments, exact under
/// the motion model; a backwards displacement becomes a negative distance, not a half turn.
/// Used for odometry that reports poses (dead-reckoning reports, corrected logs).
std::vector<OdometryIncrement> incrementsBetween(const Eigen::Vector3d &from, const Eigen::Vector3d &to, double dt = 0.0);

}  // namespace cairn::slam
