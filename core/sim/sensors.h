#pragma once
// Options (one struct per sensor, defaults in class) and readings of the simulated
// sensors. A sensor with rateHz ≤ 0 or enabled = false produces no scheduled readings;
// the firmware HAL may still poll it on demand. Units: metres, radians, seconds.
#include "sim/world.h"

#include <cstdint>
#include <variant>
#include <vector>

namespace cairn::sim {

/// Differential drive body and wheel odometry (SPEC §7).
struct BodyOptions {
  double wheelDiameter = 0.1;     ///< nominal D_n, metres
  double wheelBase = 0.35;        ///< nominal b_n, metres
  double gearRatio = 30.0;        ///< n
  double pulsesPerRev = 500.0;    ///< C_e
  double leftWheelError = 0.002;  ///< systematic: true diameter = nominal · (1 + error)
  double rightWheelError = -0.002;
  double wheelBaseError = 0.005;  ///< systematic: true base = nominal · (1 + error)
  double slipSigma = 0.001;       /// random: wheel travel noise, metres per √metre travelled
  // Slip events (off by default): now and then one wheel loses part of its ground travel
  // for a stretch while its encoder keeps counting, as on a dusty or wet patch.
  double slipEventRate = 0.0;      ///< events per metre travelled; 0 = none
  double slipEventLength = 0.2;    ///< metres of travel an event lasts
  double slipEventLoss = 0.3;      ///< fraction of the slipping wheel's ground travel lost
  double topSpeed = 1.0;           ///< wheel surface speed at 100 % duty, m/s
  double motorTimeConstant = 0.1;  ///< first-order wheel lag, s
  double radius = 0.2;             ///< collision disc, metres
  double batteryCapacityAh = 7.0;
};

struct OdometryOptions {
  bool enabled = true;
  double rateHz = 10.0;  ///< the thesis experiment's odometry rate
};

/// Where a sensor sits on the robot, in the plane: ahead of and left of the body centre,
/// and its 0° against the robot's heading (issue 15: SLAM and the grid are told the same).
struct PlanarMount {
  double x = 0.0;    ///< metres
  double y = 0.0;    ///< metres
  double yaw = 0.0;  ///< radians
  /// The sensor's pose in the world when the robot is at `robot`.
  Pose2D on(const Pose2D &robot) const;
};

struct LaserOptions {
  bool enabled = true;
  double rateHz = 5.0;
  double fovDeg = 180.0;
  double resolutionDeg = 0.5;
  double maxRange = 20.0;
  double minRange = 0.02;
  double sigma = 0.01;  ///< range noise, metres
  PlanarMount mount;
};

/// A ring of range sensors; sensor i of n looks at 2π i / n (0 forward, CCW).
struct RingOptions {
  bool enabled = true;
  double rateHz = 10.0;
  int count = 8;
  double ringRadius = 0.18;
  double maxRange = 3.0;
  double minRange = 0.02;
  double beamWidthDeg = 15.0;  ///< cone sampled by beamRays rays; the nearest echo wins
  int beamRays = 3;
  double sigma = 0.01;
};

inline RingOptions defaultUltrasonic() { return RingOptions{}; }
inline RingOptions defaultInfrared() {
  RingOptions o;
  o.count = 4;
  o.maxRange = 1.5;
  o.minRange = 0.1;
  o.beamWidthDeg = 0.0;
  o.beamRays = 1;
  o.sigma = 0.005;
  return o;
}

struct BumperOptions {
  bool enabled = true;
  double rateHz = 10.0;
  double contactMargin = 0.005;  ///< pressed within this distance of a wall, metres
};

struct CompassOptions {
  bool enabled = true;
  double rateHz = 10.0;
  double sigmaDeg = 0.5;
  double horizontalFieldUt = 22.0;
  double verticalFieldUt = 42.0;
  double fieldSigmaUt = 0.2;
};

struct GyroOptions {
  bool enabled = true;
  double rateHz = 50.0;
  double sigma = 0.002;            ///< white noise, rad/s
  double bias = 0.001;             ///< initial bias, rad/s
  double biasRandomWalk = 0.0005;  ///< drift, rad/s per √s
  double scaleError = 0.0;         ///< reading = (1 + scaleError) · true rate + bias + noise
};

struct AccelerometerOptions {
  bool enabled = true;
  double rateHz = 50.0;
  double sigma = 0.02;      ///< m/s²
  double bias = 0.0;        ///< added to ax (longitudinal), m/s²
  double scaleError = 0.0;  ///< ax = (1 + scaleError) · true acceleration + bias + noise
};

/// An absolute heading from vision (stereo odometry against a mapped scene, a visual
/// compass): slower than the gyro, late by `latency`, its error bounded rather than
/// drifting, and now and then no result at all. Off by default.
struct VisionHeadingOptions {
  bool enabled = false;
  double rateHz = 5.0;
  double latency = 0.2;   ///< s from acquisition to delivery
  double sigmaDeg = 0.3;  ///< Gaussian error ...
  double boundDeg = 1.0;  ///< ... clipped to ± this (the error is bounded)
  double dropout = 0.05;  ///< probability a frame yields no heading
};

struct LandmarkOptions {
  bool enabled = true;
  double rateHz = 5.0;
  double maxRange = 8.0;
  double fovDeg = 360.0;
  double rangeSigma = 0.03;
  double bearingSigmaDeg = 1.0;
  PlanarMount mount;  ///< ranges and bearings are from here
};

struct BatteryOptions {
  bool enabled = true;
  double rateHz = 1.0;
  double voltageSigma = 0.01;
};

struct GpsOptions {
  bool enabled = false;  ///< indoors by default
  double rateHz = 1.0;
  double sigma = 0.3;
  double originLat = 45.815, originLon = 15.9819;  ///< degrees at world (0, 0)
};

/// A depth camera looking ahead: pixels on walls or the floor become 3D points in the
/// robot frame (x forward, y left, z up from the floor).
struct DepthCameraOptions {
  bool enabled = false;
  double rateHz = 5.0;
  int width = 40, height = 30;
  double hfovDeg = 58.0, vfovDeg = 45.0;
  double height_m = 0.3;  ///< camera height above the floor
  double maxRange = 4.0;
  double sigma = 0.01;
  PlanarMount mount;  ///< the points are in the camera's frame, placed here (height_m above the floor)
};

struct SensorSetOptions {
  OdometryOptions odometry;
  LaserOptions laser;
  RingOptions ultrasonic = defaultUltrasonic();
  RingOptions infrared = defaultInfrared();
  BumperOptions bumpers;
  CompassOptions compass;
  GyroOptions gyro;
  AccelerometerOptions accelerometer;
  LandmarkOptions landmarks;
  BatteryOptions battery;
  GpsOptions gps;
  DepthCameraOptions depthCamera;
  VisionHeadingOptions visionHeading;
};

// ---- readings -------------------------------------------------------------------------

struct OdometryReading {
  double time = 0;
  double x = 0, y = 0, theta = 0;         ///< dead reckoning from the encoders, nominal geometry
  int64_t leftTicks = 0, rightTicks = 0;  ///< cumulative encoder counts
};
struct LaserScan {
  double time = 0;
  double angleMin = 0, angleStep = 0;  ///< radians, robot frame
  double maxRange = 0;
  std::vector<float> ranges;  ///< metres; 0 = no return
};
enum class RingKind : uint8_t { Ultrasonic, Infrared };
struct RingReading {
  double time = 0;
  RingKind kind = RingKind::Ultrasonic;
  std::vector<float> ranges;  ///< metres per sensor; 0 = no echo
};
struct BumperReading {
  double time = 0;
  bool front = false, rear = false;
};
struct CompassReading {
  double time = 0;
  double headingDeg = 0;          ///< clockwise from north (world +y), 0..360
  double mx = 0, my = 0, mz = 0;  ///< µT: x east, y north
  double fieldStrength = 0;       ///< |m|, µT
};
struct GyroReading {
  double time = 0;
  double wz = 0;  ///< rad/s, with bias, drift and noise
};
struct AccelReading {
  double time = 0;
  double ax = 0, ay = 0, az = 0;  ///< robot frame, m/s²
};
struct LandmarkObservation {
  int id = 0;
  double range = 0, bearing = 0;  ///< metres, radians in the robot frame
};
struct LandmarkReading {
  double time = 0;
  std::vector<LandmarkObservation> seen;
};
struct BatteryReading {
  double time = 0;
  double voltage = 0, current = 0, stateOfCharge = 1;
};
struct GpsReading {
  double time = 0;
  double latDeg = 0, lonDeg = 0;
};
/// Delivered at `arrival`; `time` is when the frame was taken.
struct VisionHeadingReading {
  double time = 0;
  double arrival = 0;
  double theta = 0;  ///< radians, CCW from world +x, in (−π, π]
};
struct CloudPoint {
  float x, y, z;
  bool floor;  ///< hit the floor (else a wall)
};
struct PointCloud {
  double time = 0;
  std::vector<CloudPoint> points;
};

using SensorReading = std::variant<OdometryReading, LaserScan, RingReading, BumperReading, CompassReading, GyroReading,
                                   AccelReading, LandmarkReading, BatteryReading, GpsReading, PointCloud, VisionHeadingReading>;

}  // namespace cairn::sim
