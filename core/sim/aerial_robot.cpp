#include "sim/aerial_robot.h"

#include "common/angle.h"

#include <algorithm>
#include <cmath>

namespace cairn::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kGravity = 9.80665;

/// The fraction of dt a first-order lag with time constant tau closes (exact, stable at any dt).
double lagGain(double dt, double tau) { return tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0; }

}  // namespace

AerialRobot::AerialRobot(AerialRobotOptions options) : options_(std::move(options)) {
  state_.pose = options_.start;
  state_.pose.theta = normaliseAngle(state_.pose.theta);
  for (int s = 0; s < kStreams; ++s) rng_[s].reseed(Rng::derive(options_.seed, 0xA000u + static_cast<uint64_t>(s)));
  gyroBias_ = options_.imu.gyroBias;
  accelBiasX_ = options_.imu.accelBiasX;
  accelBiasY_ = options_.imu.accelBiasY;
  imuSchedule_ = SensorSchedule::every(true, options_.imu.rateHz);
  altimeterSchedule_ = SensorSchedule::every(true, options_.altimeter.rateHz);
  cameraSchedule_ = SensorSchedule::every(true, options_.camera.rateHz);
  batterySchedule_ = SensorSchedule::every(options_.battery.enabled, options_.battery.rateHz);
}

void AerialRobot::teleport(const Pose2D &pose, double altitude) {
  state_.pose = pose;
  state_.pose.theta = normaliseAngle(pose.theta);
  state_.altitude = std::max(0.0, altitude);
}

void AerialRobot::unwatch(const Robot *robot) {
  watched_.erase(std::remove_if(watched_.begin(), watched_.end(), [robot](const WatchedRobot &w) { return w.robot == robot; }),
                 watched_.end());
}

void AerialRobot::physics(double dt) {
  const QuadrotorOptions &b = options_.body;
  const double climbCommand = std::clamp(command_.climb, -b.maxClimbRate, b.maxClimbRate);
  if (!state_.flying() && climbCommand <= 0.0) {
    // On the ground: motors idle, nothing moves.
    state_.vx = state_.vy = state_.climbRate = state_.yawRate = state_.tiltX = state_.tiltY = 0.0;
    accelX_ = accelY_ = accelZ_ = tiltRateX_ = tiltRateY_ = 0.0;
    state_.current = 0.0;
    return;
  }
  // Yaw and climb: first-order responses to their commands.
  const double yawCommand = std::clamp(command_.yawRate, -b.maxYawRate, b.maxYawRate);
  state_.yawRate += (yawCommand - state_.yawRate) * lagGain(dt, b.yawTimeConstant);
  state_.pose.theta = normaliseAngle(state_.pose.theta + state_.yawRate * dt);
  const double climbBefore = state_.climbRate;
  state_.climbRate += (climbCommand - state_.climbRate) * lagGain(dt, b.climbTimeConstant);
  state_.altitude += state_.climbRate * dt;
  accelZ_ = (state_.climbRate - climbBefore) / dt;
  if (state_.altitude <= 0.0) {  // landed
    state_.altitude = 0.0;
    state_.climbRate = 0.0;
    state_.vx = state_.vy = state_.tiltX = state_.tiltY = 0.0;
    accelX_ = accelY_ = accelZ_ = 0.0;
    state_.current = 0.0;
    return;
  }

  // Horizontal: the on-board velocity loop asks for an acceleration that closes the
  // velocity error and cancels drag; the body leans for it with a first-order attitude lag.
  const double c = std::cos(state_.pose.theta), s = std::sin(state_.pose.theta);
  double forward = command_.forward, lateral = command_.lateral;
  const double speed = std::hypot(forward, lateral);
  if (speed > b.maxSpeed) {
    forward *= b.maxSpeed / speed;
    lateral *= b.maxSpeed / speed;
  }
  const double commandX = c * forward - s * lateral, commandY = s * forward + c * lateral;
  const double maxTilt = b.maxTiltDeg * kDeg;
  const double wantX = b.velocityGain * (commandX - state_.vx) + b.rotorDrag * state_.vx;
  const double wantY = b.velocityGain * (commandY - state_.vy) + b.rotorDrag * state_.vy;
  const double tiltSetX = std::clamp(std::atan(wantX / kGravity), -maxTilt, maxTilt);
  const double tiltSetY = std::clamp(std::atan(wantY / kGravity), -maxTilt, maxTilt);
  const double attitude = lagGain(dt, b.attitudeTimeConstant);
  const double tiltBeforeX = state_.tiltX, tiltBeforeY = state_.tiltY;
  state_.tiltX += (tiltSetX - state_.tiltX) * attitude;
  state_.tiltY += (tiltSetY - state_.tiltY) * attitude;
  tiltRateX_ = (state_.tiltX - tiltBeforeX) / dt;
  tiltRateY_ = (state_.tiltY - tiltBeforeY) / dt;
  accelX_ = kGravity * std::tan(state_.tiltX) - b.rotorDrag * state_.vx;
  accelY_ = kGravity * std::tan(state_.tiltY) - b.rotorDrag * state_.vy;
  state_.vx += accelX_ * dt;
  state_.vy += accelY_ * dt;
  state_.pose.x += state_.vx * dt;
  state_.pose.y += state_.vy * dt;
  state_.distance += std::hypot(state_.vx, state_.vy) * dt;

  state_.current = b.hoverCurrent / (std::cos(state_.tiltX) * std::cos(state_.tiltY));
}

void AerialRobot::step(double dt) {
  if (!(dt > 0.0)) return;
  physics(dt);
  const QuadrotorOptions &b = options_.body;
  state_.stateOfCharge = std::max(0.0, state_.stateOfCharge - state_.current * dt / 3600.0 / b.batteryCapacityAh);
  // The IMU's biases drift whether or not it flies.
  Rng &bias = rng_[kBias];
  const double walk = std::sqrt(dt);
  gyroBias_ += bias.gaussian(options_.imu.gyroBiasRandomWalk * walk);
  accelBiasX_ += bias.gaussian(options_.imu.accelBiasRandomWalk * walk);
  accelBiasY_ += bias.gaussian(options_.imu.accelBiasRandomWalk * walk);
  time_ += dt;

  auto due = [this](SensorSchedule &s) { return s.due(time_); };
  if (due(imuSchedule_)) publish(imu());
  if (due(altimeterSchedule_)) publish(altimeter());
  if (due(cameraSchedule_)) publish(tracker());
  if (due(batterySchedule_)) publish(battery());
}

void AerialRobot::publish(AerialReading reading) {
  if (queue_.size() >= Robot::kMaxQueued) queue_.erase(queue_.begin());
  queue_.push_back(std::move(reading));
}

std::vector<AerialReading> AerialRobot::takeReadings() {
  std::vector<AerialReading> out;
  out.swap(queue_);
  return out;
}

AerialImuReading AerialRobot::imu() {
  const AerialImuOptions &o = options_.imu;
  Rng &rng = rng_[kImu];
  const double c = std::cos(state_.pose.theta), s = std::sin(state_.pose.theta);
  // Thrust is along body z: horizontally the accelerometer feels only the rotor drag.
  const double mu = options_.body.rotorDrag;
  const double dragX = state_.flying() ? -mu * state_.vx : 0.0, dragY = state_.flying() ? -mu * state_.vy : 0.0;
  AerialImuReading r;
  r.time = time_;
  r.ax = c * dragX + s * dragY + accelBiasX_ + rng.gaussian(o.accelSigma);
  r.ay = -s * dragX + c * dragY + accelBiasY_ + rng.gaussian(o.accelSigma);
  r.az = (kGravity + accelZ_) / (std::cos(state_.tiltX) * std::cos(state_.tiltY)) + rng.gaussian(o.accelSigma);
  r.wx = c * tiltRateY_ - s * tiltRateX_ + rng.gaussian(o.gyroSigma);  // roll: leaning to the body's y
  r.wy = c * tiltRateX_ + s * tiltRateY_ + rng.gaussian(o.gyroSigma);  // pitch: leaning to the body's x
  r.wz = state_.yawRate + gyroBias_ + rng.gaussian(o.gyroSigma);
  return r;
}

AltitudeReading AerialRobot::altimeter() {
  return AltitudeReading{time_, std::max(0.0, state_.altitude + rng_[kAltimeter].gaussian(options_.altimeter.sigma))};
}

void AerialRobot::footprint(double altitude, double *halfX, double *halfY) const {
  const DownwardCameraOptions &o = options_.camera;
  *halfX = altitude * std::tan(0.5 * o.hfovDeg * kDeg);
  *halfY = altitude * std::tan(0.5 * o.vfovDeg * kDeg);
}

bool AerialRobot::inView(double worldX, double worldY) const {
  if (state_.altitude < options_.camera.minAltitude) return false;
  double halfX = 0, halfY = 0;
  footprint(state_.altitude, &halfX, &halfY);
  const double c = std::cos(state_.pose.theta), s = std::sin(state_.pose.theta);
  const double dx = worldX - state_.pose.x, dy = worldY - state_.pose.y;
  return std::fabs(c * dx + s * dy) <= halfX && std::fabs(-s * dx + c * dy) <= halfY;
}

TrackerReading AerialRobot::tracker() {
  const DownwardCameraOptions &o = options_.camera;
  Rng &rng = rng_[kCamera];
  TrackerReading r;
  r.time = time_;
  ++counters_.frames;
  const double trueAltitude = state_.altitude;
  const double altitudeSigma = options_.altimeter.sigma;
  r.altitude = std::max(0.0, trueAltitude + rng.gaussian(altitudeSigma));
  if (trueAltitude < o.minAltitude || r.altitude < o.minAltitude) return r;
  double halfX = 0, halfY = 0;
  footprint(trueAltitude, &halfX, &halfY);
  // The tracker scales image coordinates by the measured altitude: its error moves every
  // position radially, so the covariance carries that correlation.
  // The position error per axis of a robot at body (x, y) seen from `altitude`: the
  // angular error, grown toward the image edge.
  auto pixelNoise = [&](double x, double y, double altitude) {
    const double nx = x / halfX, ny = y / halfY;
    return o.pixelSigma * altitude * (1.0 + o.edgeGrowth * std::min(1.0, 0.5 * (nx * nx + ny * ny)));
  };
  auto covariance = [&](TrackedRobot &t) {
    const double sigma = pixelNoise(t.x, t.y, r.altitude);
    const double kx = t.x / r.altitude, ky = t.y / r.altitude;
    const double va = altitudeSigma * altitudeSigma;
    t.varX = sigma * sigma + kx * kx * va;
    t.varY = sigma * sigma + ky * ky * va;
    t.covXY = kx * ky * va;
  };
  const double c = std::cos(state_.pose.theta), s = std::sin(state_.pose.theta);
  for (const WatchedRobot &w : watched_) {
    if (!w.robot) continue;
    const Pose2D &g = w.robot->pose();
    const double dx = g.x - state_.pose.x, dy = g.y - state_.pose.y;
    const double bx = c * dx + s * dy, by = -s * dx + c * dy;
    if (std::fabs(bx) > halfX || std::fabs(by) > halfY) continue;
    if (rng.uniform() < o.missProbability) {
      ++counters_.missed;
      continue;
    }
    TrackedRobot t;
    t.id = w.id;
    const double scale = r.altitude / trueAltitude;
    t.x = bx * scale;
    t.y = by * scale;
    covariance(t);
    // The true error: the same model at the true place and altitude.
    const double sigma = pixelNoise(bx, by, trueAltitude);
    t.x += rng.gaussian(sigma);
    t.y += rng.gaussian(sigma);
    if (w.marker) {
      t.hasHeading = true;
      t.headingSigma = o.headingSigmaDeg * kDeg;
      t.heading = normaliseAngle(g.theta - state_.pose.theta + rng.gaussian(t.headingSigma));
    }
    r.seen.push_back(t);
    ++counters_.found;
  }
  // A false detection: something robot-like anywhere in the image, taken for a robot of the team.
  if (!watched_.empty() && rng.uniform() < o.falseDetectionRate) {
    TrackedRobot t;
    t.id = watched_[static_cast<size_t>(rng.uniform() * static_cast<double>(watched_.size())) % watched_.size()].id;
    t.x = (2.0 * rng.uniform() - 1.0) * halfX;
    t.y = (2.0 * rng.uniform() - 1.0) * halfY;
    covariance(t);
    r.seen.push_back(t);
    ++counters_.falseDetections;
  }
  return r;
}

double AerialRobot::batteryVoltage() const { return 14.0 + 2.6 * state_.stateOfCharge - 0.02 * state_.current; }

BatteryReading AerialRobot::battery() {
  return BatteryReading{time_, batteryVoltage() + rng_[kBattery].gaussian(options_.battery.voltageSigma), state_.current,
                        state_.stateOfCharge};
}

}  // namespace cairn::sim
