#pragma once
// The thesis's aerial–ground experiment (issue 18; seed §5.3, Figs. 5.19–5.20) in the built-in
// simulator: a ground robot with a laser and wheel odometry drives a square by its own
// SLAM pose; a quad-rotor with an IMU and a downward camera takes off beside it and tracks
// it from above with the tracking controller (firmware/core/cr_tracking.h), fed the ground
// robot's SLAM pose and the camera's measured relative position.
//
// Two filters watch the same run:
//   team  — both robots in one EKF: ground odometry and laser lines, the quad's inertial
//           odometry (core/fusion/inertial_odometry.h), every tracker sighting as a
//           robot-to-robot observation (relative position and heading);
//   alone — the ground robot by itself (odometry and lines), and the quad's inertial
//           odometry integrated alone (its IMU only).
// The ground robot steers by the "alone" filter, so both filters see the same trajectory
// and the difference between them is the observations' alone. The quad's controller uses
// the team filter, as the coordinator's SLAM pose is what it is sent.
// Plain C++; every random draw comes from the seed.

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace cairn::eval {

struct AerialTrackingOptions {
  std::string worldPath;  ///< a world core/sim loads (the office)
  uint64_t seed = 1;
  Eigen::Vector2d squareCorner{1.0, 1.0};  ///< [m] the ground robot starts here facing +x
  double squareSide = 3.0;                 ///< [m]
  int laps = 2;
  double altitude = 3.0;     ///< [m] the quad-rotor's tracking height
  double groundSpeed = 0.3;  ///< [m/s] the ground robot's top speed (its waypoint module's max_v)
  double timeout = 400.0;    ///< [s] of simulated time
  /// Per-seed factory spread of the quad's IMU (power-on biases) and of its true rotor drag
  /// against the nominal the odometry assumes; the noise models themselves are the
  /// simulator's defaults (sim/aerial_robot.h) and the odometry's settings follow them.
  double accelBiasSigma = 0.05;  ///< [m/s²]
  double gyroBiasSigma = 0.005;  ///< [rad/s]
  double rotorDragRelativeSigma = 0.05;
};

struct AerialTrackingFigures {
  std::string error;  ///< empty when the run completed
  bool tourCompleted = false;
  double duration = 0.0;          ///< [s] from the ground robot's start to the end of its tour
  double aerialAteTracked = 0.0;  ///< [m] quad-rotor position RMSE, team filter
  double aerialAteImu = 0.0;      ///< [m] … its inertial odometry alone
  double aerialNees = 0.0;        ///< mean pose NEES of the quad in the team filter (3 when consistent)
  double groundAteWith = 0.0;     ///< [m] ground robot, team filter (with the aerial observations)
  double groundAteWithout = 0.0;  ///< [m] … alone
  double inViewShare = 0.0;       ///< share of the tour's time the ground robot was inside the image
  double trackingErrorRms = 0.0;  ///< [m] horizontal distance quad ↔ the point it should hold
  long sightings = 0, sightingsUsed = 0, falseDetections = 0;
};

AerialTrackingFigures runAerialTracking(const AerialTrackingOptions &options);

}  // namespace cairn::eval
