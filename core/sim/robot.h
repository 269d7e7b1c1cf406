#pragma once
// Robot: one simulated differential-drive robot — first-order wheel motors, wheels with
// systematic (diameter, base) and random (slip) errors, walls that stop the body, a
// draining battery — and its sensors. Each sensor draws noise from its own seeded
// stream, so the same seed gives the same run, and polling one sensor on demand (the
// firmware HAL does) never changes what another one reports.
// Not thread-safe; keeps a reference to the World, which must outlive it.
#include "sim/random.h"
#include "sim/sensor_schedule.h"
#include "sim/sensors.h"
#include "sim/world.h"

#include <functional>
#include <string>
#include <vector>

namespace cairn::sim {

struct RobotOptions {
  std::string name = "robot";
  Pose2D start;
  uint64_t seed = 1;
  BodyOptions body;
  SensorSetOptions sensors;
};

/// The ground truth of one robot.
struct RobotState {
  Pose2D pose;
  double v = 0, w = 0;                           ///< true body velocity, m/s and rad/s
  double accel = 0;                              ///< longitudinal, m/s²
  double wheelRateLeft = 0, wheelRateRight = 0;  ///< rad/s
  double targetLeft = 0, targetRight = 0;        ///< commanded wheel surface speeds, m/s
  double encoderLeft = 0, encoderRight = 0;      ///< counts, fractional
  double stateOfCharge = 1.0;
  double current = 0.0;   ///< A
  bool blocked = false;   ///< a wall stopped the last step
  double distance = 0.0;  ///< travelled, metres
};

class Robot {
 public:
  Robot(const World &world, RobotOptions options);

  // Commands.
  void setWheelSpeeds(double leftMps, double rightMps);        ///< wheel surface speeds at the nominal radius
  void setWheelDuty(double leftPercent, double rightPercent);  ///< −100..100, as the MD03 driver
  void setVelocity(double v, double w);                        ///< SPEC §7: v_R = v + ω b/2, v_L = v − ω b/2

  /// Advances physics by dt (sub-stepped so a wall can never be crossed), then emits
  /// the readings of every sensor that is due.
  void step(double dt);
  double time() const { return time_; }
  const RobotState &state() const { return state_; }
  const Pose2D &pose() const { return state_.pose; }
  const RobotOptions &options() const { return options_; }
  /// Moves the body (and resets nothing else); for tests and scenario set-up.
  void teleport(const Pose2D &pose) { state_.pose = pose; }

  /// Scheduled readings since the last call (at most kMaxQueued are kept).
  std::vector<SensorReading> takeReadings();
  /// Instead of queueing, hand every scheduled reading to sink (null: queue again).
  void setReadingSink(std::function<void(const SensorReading &)> sink) { sink_ = std::move(sink); }
  /// Off: no scheduled readings at all (the firmware polls on demand instead) — except
  /// the vision heading, a camera with its own frame rate and processing delay: its frames
  /// are still taken on schedule and wait for takeArrivedVisionHeadings().
  void setScheduledReadings(bool on) { scheduled_ = on; }
  static constexpr std::size_t kMaxQueued = 20000;

  // On-demand measurements, noise included.
  int64_t leftTicks() const;
  int64_t rightTicks() const;
  OdometryReading odometry() const;
  /// One laser beam at `bearing` (robot frame); −1 = no return within maxRange.
  double laserRange(double bearing, double maxRange);
  LaserScan laserScan();
  /// Ultrasonic / infrared sensor `index` of its ring; −1 = no echo (or no such sensor).
  double ultrasonicRange(int index);
  double infraredRange(int index);
  RingReading ring(RingKind kind);
  BumperReading bumpers() const;
  CompassReading compass();
  GyroReading gyro();
  AccelReading accelerometer();
  LandmarkReading landmarks();
  /// With another reach and field of view than the robot's (the firmware's range_bearing
  /// module asks for its own); noise from the robot's options.
  LandmarkReading landmarks(double maxRange, double fovDeg);
  BatteryReading battery();
  GpsReading gps();
  PointCloud depthCloud();
  /// A cloud with other camera settings than the robot's (the firmware's depth_camera
  /// module asks for its own resolution, field of view and range).
  PointCloud depthCloud(const DepthCameraOptions &camera);
  /// With scheduled readings off: the vision headings whose latency has passed since the
  /// last call, oldest first (with them on, they are published instead).
  std::vector<VisionHeadingReading> takeArrivedVisionHeadings();
  /// Ground truth of the gyro's current bias (rad/s), for estimators' tests.
  double gyroBias() const { return gyroBias_; }
  double batteryVoltage() const;

 private:
  enum Stream {
    kBody,
    kLaser,
    kSonar,
    kInfrared,
    kCompass,
    kGyro,
    kAccel,
    kLandmark,
    kBattery,
    kGps,
    kDepth,
    kSlip,
    kVision,
    kStreams
  };

  void physics(double dt);
  void publishDue();
  void takeVisionFrame();
  void publish(SensorReading reading);
  double ringRange(const RingOptions &o, Rng &rng, int index);

  const World &world_;
  RobotOptions options_;
  RobotState state_;
  double time_ = 0.0;
  double gyroBias_ = 0.0;
  // Dead reckoning from whole encoder counts with the nominal geometry (SPEC §7).
  Pose2D odometry_;
  int64_t odoLeft_ = 0, odoRight_ = 0;
  Rng rng_[kStreams];
  SensorSchedule odometrySchedule_, laserSchedule_, sonarSchedule_, infraredSchedule_, bumperSchedule_, compassSchedule_,
      gyroSchedule_, accelSchedule_, landmarkSchedule_, batterySchedule_, gpsSchedule_, depthSchedule_, visionSchedule_;
  std::vector<VisionHeadingReading> visionInFlight_;  ///< taken, not yet delivered
  double slipRemaining_ = 0.0;                        ///< metres left of the current slip event
  bool slipLeft_ = true;                              ///< which wheel slips
  bool scheduled_ = true;
  std::vector<SensorReading> queue_;
  std::function<void(const SensorReading &)> sink_;
};

}  // namespace cairn::sim
