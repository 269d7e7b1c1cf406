#pragma once
// AerialRobot: one simulated quad-rotor (issue 18; seed §5.3, the AirRobot of Figs.
// 5.19–5.20) — body velocities, climb rate and yaw rate commanded as in USARSim's aerial
// DRIVE, an on-board velocity loop that tilts the body with a first-order attitude
// response, rotor drag, an IMU with noise and drifting biases, an altimeter, a battery,
// and a downward camera that reports the ground robots it sees.
//
// Why rotor drag: a quad-rotor's thrust lies along its body z axis, so the horizontal
// specific force its accelerometer measures is the rotor drag, −μ·v in the body frame.
// That makes body velocity observable from the IMU alone (the drag-aided inertial
// odometry of core/fusion/inertial_odometry.h), with an error set by the accelerometer's
// bias and the drag coefficient's uncertainty: what the tracking observations correct.
//
// The camera is gimbal-stabilised (it looks straight down whatever the tilt), so a ground
// robot at horizontal offset d from the body appears at d / altitude in the image plane.
// It flies above the walls: no collisions. Not thread-safe; the ground robots it watches
// (setWatchedRobots) must outlive it or be unwatched first.
#include "sim/random.h"
#include "sim/robot.h"
#include "sim/sensor_schedule.h"
#include "sim/sensors.h"
#include "sim/world.h"

#include <string>
#include <variant>
#include <vector>

namespace cairn::sim {

struct QuadrotorOptions {
  double velocityGain = 1.5;           ///< 1/s: the on-board velocity loop's bandwidth
  double attitudeTimeConstant = 0.15;  ///< s: roll and pitch follow their set points first-order
  double maxTiltDeg = 20.0;            ///< per axis
  double rotorDrag = 0.35;             ///< μ [1/s]: horizontal drag acceleration per m/s of airspeed
  double maxSpeed = 2.0;               ///< m/s, horizontal command limit
  double climbTimeConstant = 0.4;      ///< s
  double maxClimbRate = 1.0;           ///< m/s
  double yawTimeConstant = 0.15;       ///< s
  double maxYawRate = 1.5;             ///< rad/s
  double batteryCapacityAh = 4.0;
  double hoverCurrent = 10.0;  ///< A drawn in flight (none on the ground)
};

/// A 6-axis IMU at the body centre. Biases start at the given values (a factory spread is
/// the caller's: draw them per seed) and drift as random walks.
struct AerialImuOptions {
  double rateHz = 100.0;
  double gyroSigma = 0.003;                   ///< rad/s white noise per sample
  double gyroBias = 0.0;                      ///< rad/s on the yaw axis at power-on
  double gyroBiasRandomWalk = 0.0003;         ///< rad/s per √s
  double accelSigma = 0.05;                   ///< m/s² white noise per sample and axis
  double accelBiasX = 0.0, accelBiasY = 0.0;  ///< m/s² at power-on, body frame
  double accelBiasRandomWalk = 0.0005;        ///< m/s² per √s
};

struct AltimeterOptions {
  double rateHz = 20.0;
  double sigma = 0.02;  ///< m
};

/// The downward camera and its ground-robot tracker (a Haar-like detector in the thesis).
/// A robot in the field of view is found with probability 1 − missProbability; its
/// position in the body frame has a standard deviation of pixelSigma · altitude per axis
/// (an angular error), grown by (1 + edgeGrowth · r²) with r the distance from the image
/// centre as a fraction of the half-diagonal (lens distortion, blur at the edges).
struct DownwardCameraOptions {
  double rateHz = 10.0;
  double hfovDeg = 70.0;      ///< along the body x axis
  double vfovDeg = 55.0;      ///< along the body y axis
  double pixelSigma = 0.006;  ///< rad
  double edgeGrowth = 1.0;
  double headingSigmaDeg = 4.0;  ///< for robots that carry a heading marker
  double missProbability = 0.05;
  double falseDetectionRate = 0.02;  ///< expected false detections per frame
  double minAltitude = 0.3;          ///< below this the image is unusable
};

struct AerialRobotOptions {
  std::string name = "quadrotor";
  Pose2D start;  ///< on the ground
  uint64_t seed = 1;
  QuadrotorOptions body;
  AerialImuOptions imu;
  AltimeterOptions altimeter;
  DownwardCameraOptions camera;
  BatteryOptions battery;
};

/// The ground truth of one aerial robot.
struct AerialState {
  Pose2D pose;                      ///< x, y and yaw
  double altitude = 0.0;            ///< m above the floor
  double vx = 0.0, vy = 0.0;        ///< world frame, m/s
  double climbRate = 0.0;           ///< m/s
  double yawRate = 0.0;             ///< rad/s
  double tiltX = 0.0, tiltY = 0.0;  ///< rad: the thrust's lean toward world +x and +y
  double stateOfCharge = 1.0;
  double current = 0.0;
  double distance = 0.0;  ///< flown horizontally, m
  bool flying() const { return altitude > 0.0; }
};

/// USARSim's aerial DRIVE: body-frame velocities, climb rate and yaw rate.
struct AerialCommand {
  double forward = 0.0;  ///< m/s along the body x axis
  double lateral = 0.0;  ///< m/s along the body y axis (left)
  double climb = 0.0;    ///< m/s up
  double yawRate = 0.0;  ///< rad/s CCW
};

// ---- readings -------------------------------------------------------------------------

struct AerialImuReading {
  double time = 0;
  double ax = 0, ay = 0, az = 0;  ///< specific force, body frame, m/s²
  double wx = 0, wy = 0, wz = 0;  ///< rad/s
};
struct AltitudeReading {
  double time = 0;
  double altitude = 0;  ///< m
};
/// One ground robot found in the image: where it is relative to the aerial robot's body
/// (x forward, y left, metres) with the covariance of that estimate.
struct TrackedRobot {
  int id = 0;
  double x = 0, y = 0;
  double varX = 0, varY = 0, covXY = 0;
  bool hasHeading = false;
  double heading = 0;       ///< its heading minus the aerial robot's, rad
  double headingSigma = 0;  ///< rad
};
struct TrackerReading {
  double time = 0;
  double altitude = 0;  ///< the altimeter reading the positions were scaled with
  std::vector<TrackedRobot> seen;
};
using AerialReading = std::variant<AerialImuReading, AltitudeReading, TrackerReading, BatteryReading>;

/// A ground robot the camera can see, by the ID the team knows it under.
struct WatchedRobot {
  int id = 0;
  const Robot *robot = nullptr;
  bool marker = true;  ///< carries a heading marker
};

class AerialRobot {
 public:
  explicit AerialRobot(AerialRobotOptions options);

  void setCommand(const AerialCommand &command) { command_ = command; }
  const AerialCommand &command() const { return command_; }
  void setWatchedRobots(std::vector<WatchedRobot> robots) { watched_ = std::move(robots); }
  const std::vector<WatchedRobot> &watchedRobots() const { return watched_; }
  /// Forgets a ground robot (before it is destroyed).
  void unwatch(const Robot *robot);

  /// Advances physics by dt, then emits every reading that is due.
  void step(double dt);
  double time() const { return time_; }
  const AerialState &state() const { return state_; }
  const Pose2D &pose() const { return state_.pose; }
  const AerialRobotOptions &options() const { return options_; }
  void teleport(const Pose2D &pose, double altitude);

  /// Scheduled readings since the last call (at most Robot::kMaxQueued are kept).
  std::vector<AerialReading> takeReadings();

  // On-demand measurements, noise included.
  AerialImuReading imu();
  AltitudeReading altimeter();
  TrackerReading tracker();
  BatteryReading battery();
  double batteryVoltage() const;
  /// Ground truth of the IMU's current biases, for estimators' tests.
  double gyroBias() const { return gyroBias_; }
  double accelBiasX() const { return accelBiasX_; }
  double accelBiasY() const { return accelBiasY_; }
  /// Frames the camera has taken, robots it found, robots it missed, false detections.
  struct TrackerCounters {
    long frames = 0, found = 0, missed = 0, falseDetections = 0;
  };
  const TrackerCounters &trackerCounters() const { return counters_; }
  /// Whether a ground point lies inside the camera's field of view now (truth).
  bool inView(double worldX, double worldY) const;

 private:
  enum Stream { kImu, kAltimeter, kCamera, kBattery, kBias, kStreams };

  void physics(double dt);
  void publish(AerialReading reading);
  /// Half-widths of the image footprint on the floor at this altitude, metres.
  void footprint(double altitude, double *halfX, double *halfY) const;

  AerialRobotOptions options_;
  AerialState state_;
  AerialCommand command_;
  std::vector<WatchedRobot> watched_;
  double time_ = 0.0;
  double gyroBias_ = 0.0, accelBiasX_ = 0.0, accelBiasY_ = 0.0;
  double accelX_ = 0.0, accelY_ = 0.0, accelZ_ = 0.0;  ///< last true world-frame acceleration
  double tiltRateX_ = 0.0, tiltRateY_ = 0.0;
  Rng rng_[kStreams];
  SensorSchedule imuSchedule_, altimeterSchedule_, cameraSchedule_, batterySchedule_;
  std::vector<AerialReading> queue_;
  TrackerCounters counters_;
};

}  // namespace cairn::sim
