#include "sim/robot.h"

#include "common/angle.h"

#include <algorithm>
#include <cmath>

namespace cairn::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kGravity = 9.80665;
constexpr double kEarthRadius = 6371000.0;
constexpr double kMaxSubstep = 0.02;  // metres: far below any robot radius

}  // namespace

Robot::Robot(const World &world, RobotOptions options) : world_(world), options_(std::move(options)) {
  state_.pose = options_.start;
  odometry_ = options_.start;
  for (int i = 0; i < kStreams; ++i) rng_[i].reseed(Rng::derive(options_.seed, uint64_t(i) + 1));
  const auto &s = options_.sensors;
  gyroBias_ = s.gyro.bias;
  odometrySchedule_ = SensorSchedule::every(s.odometry.enabled, s.odometry.rateHz);
  laserSchedule_ = SensorSchedule::every(s.laser.enabled, s.laser.rateHz);
  sonarSchedule_ = SensorSchedule::every(s.ultrasonic.enabled, s.ultrasonic.rateHz);
  infraredSchedule_ = SensorSchedule::every(s.infrared.enabled, s.infrared.rateHz);
  bumperSchedule_ = SensorSchedule::every(s.bumpers.enabled, s.bumpers.rateHz);
  compassSchedule_ = SensorSchedule::every(s.compass.enabled, s.compass.rateHz);
  gyroSchedule_ = SensorSchedule::every(s.gyro.enabled, s.gyro.rateHz);
  accelSchedule_ = SensorSchedule::every(s.accelerometer.enabled, s.accelerometer.rateHz);
  landmarkSchedule_ = SensorSchedule::every(s.landmarks.enabled, s.landmarks.rateHz);
  batterySchedule_ = SensorSchedule::every(s.battery.enabled, s.battery.rateHz);
  gpsSchedule_ = SensorSchedule::every(s.gps.enabled, s.gps.rateHz);
  depthSchedule_ = SensorSchedule::every(s.depthCamera.enabled, s.depthCamera.rateHz);
  visionSchedule_ = SensorSchedule::every(s.visionHeading.enabled, s.visionHeading.rateHz);
}

void Robot::setWheelSpeeds(double leftMps, double rightMps) {
  // A non-finite command stops the wheel: NaN passes std::clamp and would poison the pose.
  const double top = options_.body.topSpeed;
  state_.targetLeft = std::isfinite(leftMps) ? std::clamp(leftMps, -top, top) : 0.0;
  state_.targetRight = std::isfinite(rightMps) ? std::clamp(rightMps, -top, top) : 0.0;
}

void Robot::setWheelDuty(double leftPercent, double rightPercent) {
  setWheelSpeeds(leftPercent / 100.0 * options_.body.topSpeed, rightPercent / 100.0 * options_.body.topSpeed);
}

void Robot::setVelocity(double v, double w) {
  const double half = 0.5 * w * options_.body.wheelBase;
  setWheelSpeeds(v - half, v + half);
}

void Robot::step(double dt) {
  if (dt <= 0.0) return;
  physics(dt);
  time_ += dt;
  if (scheduled_)
    publishDue();
  else if (visionSchedule_.due(time_))
    takeVisionFrame();
}

std::vector<VisionHeadingReading> Robot::takeArrivedVisionHeadings() {
  const double t = time_ + 1e-9;  // the schedules' slack
  const auto arrived =
      std::find_if(visionInFlight_.begin(), visionInFlight_.end(), [t](const VisionHeadingReading &r) { return r.arrival > t; });
  std::vector<VisionHeadingReading> out(visionInFlight_.begin(), arrived);
  visionInFlight_.erase(visionInFlight_.begin(), arrived);
  return out;
}

void Robot::physics(double dt) {
  const BodyOptions &b = options_.body;
  const double nominalRadius = b.wheelDiameter / 2.0;
  const double blend = 1.0 - std::exp(-dt / b.motorTimeConstant);
  const double countsPerRadian = b.gearRatio * b.pulsesPerRev / (2.0 * M_PI);
  const double leftRadius = nominalRadius * (1.0 + b.leftWheelError);
  const double rightRadius = nominalRadius * (1.0 + b.rightWheelError);
  const double base = b.wheelBase * (1.0 + b.wheelBaseError);
  const double previousV = state_.v;
  RobotState &s = state_;

  s.wheelRateLeft += (s.targetLeft / nominalRadius - s.wheelRateLeft) * blend;
  s.wheelRateRight += (s.targetRight / nominalRadius - s.wheelRateRight) * blend;
  // Encoders count wheel rotation whether or not the wheels slip or push on a wall.
  s.encoderLeft += s.wheelRateLeft * dt * countsPerRadian;
  s.encoderRight += s.wheelRateRight * dt * countsPerRadian;

  // Ground travel of each wheel: true radius, plus slip noise growing with √distance.
  double dl = s.wheelRateLeft * leftRadius * dt, dr = s.wheelRateRight * rightRadius * dt;
  Rng &rng = rng_[kBody];
  dl += rng.gaussian(b.slipSigma * std::sqrt(std::fabs(dl)));
  dr += rng.gaussian(b.slipSigma * std::sqrt(std::fabs(dr)));
  if (b.slipEventRate > 0.0) {  // off by default: no draw, the streams stay as they were
    Rng &slip = rng_[kSlip];
    const double travel = 0.5 * (std::fabs(dl) + std::fabs(dr));
    if (slipRemaining_ <= 0.0 && slip.uniform() < b.slipEventRate * travel) {
      slipRemaining_ = b.slipEventLength;
      slipLeft_ = slip.uniform() < 0.5;
    }
    if (slipRemaining_ > 0.0) {
      (slipLeft_ ? dl : dr) *= 1.0 - b.slipEventLoss;
      slipRemaining_ -= travel;
    }
  }
  const double ds = 0.5 * (dl + dr), dtheta = (dr - dl) / base;

  const int substeps = std::max(1, int(std::ceil(std::fabs(ds) / kMaxSubstep)));
  const double searchRadius = b.radius + kMaxSubstep + 0.01;
  double clearance = world_.nearestWall(s.pose.x, s.pose.y, searchRadius).distance;
  s.blocked = false;
  double moved = 0.0;
  for (int i = 0; i < substeps; ++i) {
    const double heading = s.pose.theta + 0.5 * dtheta / substeps;
    const double nx = s.pose.x + ds / substeps * std::cos(heading);
    const double ny = s.pose.y + ds / substeps * std::sin(heading);
    const double next = world_.nearestWall(nx, ny, searchRadius).distance;
    // A wall stops the body unless the move takes it away from the wall.
    if (next < b.radius && next <= clearance) {
      s.blocked = true;
    } else {
      s.pose.x = nx;
      s.pose.y = ny;
      clearance = next;
      moved += ds / substeps;
    }
    s.pose.theta = normaliseAngle(s.pose.theta + dtheta / substeps);
  }
  if (s.blocked) {
    // Pushing on a wall stalls the drive: the wheels keep only their turning part, so
    // the encoders (and the odometry) see the stop and the robot can still turn away.
    const double turnLeft = 0.5 * (s.wheelRateLeft - s.wheelRateRight);
    s.wheelRateLeft = turnLeft;
    s.wheelRateRight = -turnLeft;
  }
  s.v = moved / dt;
  s.w = dtheta / dt;
  s.accel = (s.v - previousV) / dt;
  s.distance += std::fabs(moved);

  const double duty = (std::fabs(s.wheelRateLeft) + std::fabs(s.wheelRateRight)) * nominalRadius / b.topSpeed;
  s.current = 0.4 + 1.5 * duty;
  s.stateOfCharge = std::max(0.0, s.stateOfCharge - s.current * dt / 3600.0 / b.batteryCapacityAh);

  gyroBias_ += rng_[kGyro].gaussian(options_.sensors.gyro.biasRandomWalk * std::sqrt(dt));

  // Dead reckoning on whole counts, as the firmware does it.
  const int64_t left = leftTicks(), right = rightTicks();
  const double cm = M_PI * b.wheelDiameter / (b.gearRatio * b.pulsesPerRev);
  const double dUL = cm * double(left - odoLeft_), dUR = cm * double(right - odoRight_);
  odoLeft_ = left;
  odoRight_ = right;
  const double ods = 0.5 * (dUR + dUL), odth = (dUR - dUL) / b.wheelBase;
  odometry_.x += ods * std::cos(odometry_.theta + odth / 2);
  odometry_.y += ods * std::sin(odometry_.theta + odth / 2);
  odometry_.theta = normaliseAngle(odometry_.theta + odth);
}

void Robot::publish(SensorReading reading) {
  if (sink_) {
    sink_(reading);
    return;
  }
  if (queue_.size() >= kMaxQueued) queue_.erase(queue_.begin(), queue_.begin() + std::ptrdiff_t(kMaxQueued / 2));
  queue_.push_back(std::move(reading));
}

std::vector<SensorReading> Robot::takeReadings() {
  std::vector<SensorReading> out;
  out.swap(queue_);
  return out;
}

void Robot::publishDue() {
  const double t = time_ + 1e-9;  // the schedules' slack, for the late vision headings too
  auto due = [this](SensorSchedule &s) { return s.due(time_); };
  if (due(odometrySchedule_)) publish(odometry());
  if (due(laserSchedule_)) publish(laserScan());
  if (due(sonarSchedule_)) publish(ring(RingKind::Ultrasonic));
  if (due(infraredSchedule_)) publish(ring(RingKind::Infrared));
  if (due(bumperSchedule_)) publish(bumpers());
  if (due(compassSchedule_)) publish(compass());
  if (due(gyroSchedule_)) publish(gyro());
  if (due(accelSchedule_)) publish(accelerometer());
  if (due(landmarkSchedule_)) publish(landmarks());
  if (due(batterySchedule_)) publish(battery());
  if (due(gpsSchedule_)) publish(gps());
  if (due(depthSchedule_)) publish(depthCloud());
  if (due(visionSchedule_)) takeVisionFrame();
  // Late headings are delivered in the order they were taken, once their latency has passed.
  while (!visionInFlight_.empty() && visionInFlight_.front().arrival <= t) {
    publish(visionInFlight_.front());
    visionInFlight_.erase(visionInFlight_.begin());
  }
}

void Robot::takeVisionFrame() {
  const VisionHeadingOptions &o = options_.sensors.visionHeading;
  Rng &rng = rng_[kVision];
  if (rng.uniform() < o.dropout) return;
  const double bound = std::fabs(o.boundDeg) * kDeg;
  const double error = std::clamp(rng.gaussian(o.sigmaDeg * kDeg), -bound, bound);
  VisionHeadingReading r;
  r.time = time_;
  r.arrival = time_ + std::max(0.0, o.latency);
  r.theta = normaliseAngle(state_.pose.theta + error);
  visionInFlight_.push_back(r);
}

Pose2D PlanarMount::on(const Pose2D &robot) const {
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  return {robot.x + x * c - y * s, robot.y + x * s + y * c, normaliseAngle(robot.theta + yaw)};
}

int64_t Robot::leftTicks() const { return int64_t(std::floor(state_.encoderLeft)); }
int64_t Robot::rightTicks() const { return int64_t(std::floor(state_.encoderRight)); }

OdometryReading Robot::odometry() const {
  return OdometryReading{time_, odometry_.x, odometry_.y, odometry_.theta, leftTicks(), rightTicks()};
}

double Robot::laserRange(double bearing, double maxRange) {
  const LaserOptions &o = options_.sensors.laser;
  const Pose2D at = o.mount.on(state_.pose);
  double r = world_.castRay(at.x, at.y, at.theta + bearing, maxRange);
  if (r < 0.0) return -1.0;
  r += rng_[kLaser].gaussian(o.sigma);
  return (r < o.minRange || r > maxRange) ? -1.0 : r;
}

LaserScan Robot::laserScan() {
  const LaserOptions &o = options_.sensors.laser;
  LaserScan scan;
  scan.time = time_;
  scan.angleStep = o.resolutionDeg * kDeg;
  scan.angleMin = -0.5 * o.fovDeg * kDeg;
  scan.maxRange = o.maxRange;
  const int count = std::max(1, int(std::lround(o.fovDeg / o.resolutionDeg)) + 1);
  scan.ranges.resize(std::size_t(count));
  for (int i = 0; i < count; ++i) {
    const double r = laserRange(scan.angleMin + i * scan.angleStep, o.maxRange);
    scan.ranges[std::size_t(i)] = r < 0.0 ? 0.0f : float(r);
  }
  return scan;
}

double Robot::ringRange(const RingOptions &o, Rng &rng, int index) {
  if (index < 0 || index >= o.count) return -1.0;
  const Pose2D &p = state_.pose;
  const double angle = p.theta + 2.0 * M_PI * index / o.count;
  const double sx = p.x + o.ringRadius * std::cos(angle), sy = p.y + o.ringRadius * std::sin(angle);
  double best = -1.0;
  const int rays = std::max(1, o.beamRays);
  for (int k = 0; k < rays; ++k) {
    const double offset = rays == 1 ? 0.0 : (-0.5 + double(k) / (rays - 1)) * o.beamWidthDeg * kDeg;
    const double r = world_.castRay(sx, sy, angle + offset, o.maxRange);
    if (r >= 0.0 && (best < 0.0 || r < best)) best = r;
  }
  if (best < 0.0) return -1.0;
  best += rng.gaussian(o.sigma);
  return std::max(best, o.minRange);
}

double Robot::ultrasonicRange(int index) { return ringRange(options_.sensors.ultrasonic, rng_[kSonar], index); }
double Robot::infraredRange(int index) { return ringRange(options_.sensors.infrared, rng_[kInfrared], index); }

RingReading Robot::ring(RingKind kind) {
  RingReading r;
  r.time = time_;
  r.kind = kind;
  const RingOptions &o = kind == RingKind::Ultrasonic ? options_.sensors.ultrasonic : options_.sensors.infrared;
  r.ranges.resize(std::size_t(std::max(0, o.count)));
  for (int i = 0; i < o.count; ++i) {
    const double d = kind == RingKind::Ultrasonic ? ultrasonicRange(i) : infraredRange(i);
    r.ranges[std::size_t(i)] = d < 0.0 ? 0.0f : float(d);
  }
  return r;
}

BumperReading Robot::bumpers() const {
  BumperReading r;
  r.time = time_;
  const double radius = options_.body.radius;
  const WallContact c = world_.nearestWall(state_.pose.x, state_.pose.y, radius + 0.05);
  if (c.distance < radius + options_.sensors.bumpers.contactMargin) {
    const double relative = normaliseAngle(c.direction - state_.pose.theta);
    (std::fabs(relative) < M_PI / 2 ? r.front : r.rear) = true;
  }
  return r;
}

CompassReading Robot::compass() {
  const CompassOptions &o = options_.sensors.compass;
  Rng &rng = rng_[kCompass];
  double deflection = 0.0, scale = 1.0;
  world_.magneticDisturbance(state_.pose.x, state_.pose.y, &deflection, &scale);
  // World x points east, y north; the compass measures clockwise from north.
  double heading = 90.0 - state_.pose.theta / kDeg + deflection + rng.gaussian(o.sigmaDeg);
  heading = std::fmod(heading, 360.0);
  if (heading < 0.0) heading += 360.0;
  const double h = o.horizontalFieldUt * scale;
  CompassReading r;
  r.time = time_;
  r.headingDeg = heading;
  r.mx = h * std::cos(heading * kDeg) + rng.gaussian(o.fieldSigmaUt);
  r.my = h * std::sin(heading * kDeg) + rng.gaussian(o.fieldSigmaUt);
  r.mz = o.verticalFieldUt + rng.gaussian(o.fieldSigmaUt);
  r.fieldStrength = std::sqrt(r.mx * r.mx + r.my * r.my + r.mz * r.mz);
  return r;
}

GyroReading Robot::gyro() {
  const GyroOptions &o = options_.sensors.gyro;
  const double rate = o.scaleError != 0.0 ? (1.0 + o.scaleError) * state_.w : state_.w;
  return GyroReading{time_, rate + gyroBias_ + rng_[kGyro].gaussian(o.sigma)};
}

AccelReading Robot::accelerometer() {
  const AccelerometerOptions &o = options_.sensors.accelerometer;
  const double sigma = o.sigma;
  Rng &rng = rng_[kAccel];
  double ax = state_.accel;
  if (o.scaleError != 0.0 || o.bias != 0.0) ax = (1.0 + o.scaleError) * ax + o.bias;
  return AccelReading{time_, ax + rng.gaussian(sigma), state_.v * state_.w + rng.gaussian(sigma), kGravity + rng.gaussian(sigma)};
}

LandmarkReading Robot::landmarks() { return landmarks(options_.sensors.landmarks.maxRange, options_.sensors.landmarks.fovDeg); }

LandmarkReading Robot::landmarks(double maxRange, double fovDeg) {
  const LandmarkOptions &o = options_.sensors.landmarks;
  Rng &rng = rng_[kLandmark];
  LandmarkReading r;
  r.time = time_;
  const Pose2D p = o.mount.on(state_.pose);  // the reader's pose: ranges and bearings are from it
  for (const Landmark &l : world_.landmarks()) {
    const double dx = l.x - p.x, dy = l.y - p.y, d = std::hypot(dx, dy);
    if (d > maxRange) continue;
    const double world = std::atan2(dy, dx), bearing = normaliseAngle(world - p.theta);
    if (std::fabs(bearing) > 0.5 * fovDeg * kDeg + 1e-12) continue;
    const double wall = world_.castRay(p.x, p.y, world, d);
    if (wall >= 0.0 && wall < d - 0.05) continue;  // behind a wall
    r.seen.push_back({l.id, d + rng.gaussian(o.rangeSigma), normaliseAngle(bearing + rng.gaussian(o.bearingSigmaDeg * kDeg))});
  }
  return r;
}

double Robot::batteryVoltage() const { return 11.2 + 1.6 * state_.stateOfCharge - 0.05 * state_.current; }

BatteryReading Robot::battery() {
  return BatteryReading{time_, batteryVoltage() + rng_[kBattery].gaussian(options_.sensors.battery.voltageSigma), state_.current,
                        state_.stateOfCharge};
}

GpsReading Robot::gps() {
  const GpsOptions &o = options_.sensors.gps;
  Rng &rng = rng_[kGps];
  const double x = state_.pose.x + rng.gaussian(o.sigma), y = state_.pose.y + rng.gaussian(o.sigma);
  const double lat = o.originLat + y / kEarthRadius / kDeg;
  const double lon = o.originLon + x / (kEarthRadius * std::cos(lat * kDeg)) / kDeg;
  return GpsReading{time_, lat, lon};
}

PointCloud Robot::depthCloud() { return depthCloud(options_.sensors.depthCamera); }

PointCloud Robot::depthCloud(const DepthCameraOptions &o) {
  Rng &rng = rng_[kDepth];
  PointCloud cloud;
  cloud.time = time_;
  const Pose2D p = o.mount.on(state_.pose);  // the camera's pose: the points are in its frame
  const int w = std::max(1, o.width), h = std::max(1, o.height);
  cloud.points.reserve(std::size_t(w) * std::size_t(h));
  for (int j = 0; j < w; ++j) {
    const double az = w == 1 ? 0.0 : (0.5 - double(j) / (w - 1)) * o.hfovDeg * kDeg;  // left positive
    const double wall = world_.castRay(p.x, p.y, p.theta + az, o.maxRange);
    const double ca = std::cos(az), sa = std::sin(az);
    for (int i = 0; i < h; ++i) {
      const double el = h == 1 ? 0.0 : (0.5 - double(i) / (h - 1)) * o.vfovDeg * kDeg;  // up positive
      double horizontal = -1.0, z = 0.0;
      bool floor = false;
      if (el < 0.0) {
        const double toFloor = o.height_m / std::tan(-el);
        if (wall < 0.0 || toFloor < wall) {
          horizontal = toFloor;
          floor = true;
        }
      }
      if (!floor && wall >= 0.0) {
        z = o.height_m + wall * std::tan(el);
        if (z >= 0.0 && z <= world_.wallHeight()) horizontal = wall;
      }
      if (horizontal < 0.0) continue;
      const double range = horizontal / std::cos(el);
      if (range > o.maxRange) continue;
      const double noisy = horizontal * (1.0 + rng.gaussian(o.sigma) / range);
      cloud.points.push_back({float(noisy * ca), float(noisy * sa), floor ? 0.0f : float(z), floor});
    }
  }
  return cloud;
}

}  // namespace cairn::sim
