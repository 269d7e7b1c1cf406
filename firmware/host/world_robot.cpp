#include "world_robot.h"

#include "common/angle.h"
#include "sim/robot.h"
#include "sim/world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>

namespace {

using cairn::sim::Robot;
using cairn::sim::World;

constexpr double kSpeedOfSound = 343.0;

}  // namespace

struct cr_world_robot {
  std::unique_ptr<World> ownedWorld;  // set when the robot loaded the world itself
  std::unique_ptr<Robot> body;
  cr_robot firmware;
  sim_eeprom eeprom;
  char eepromCopy[SIM_EEPROM_PATH_MAX + 16] = "";  // the corrupt image's copy, when one was made
  cr_hal hal;
  cr_sim_write_fn write = nullptr;
  void *writeContext = nullptr;
  uint32_t nowMs = 0;
  double trueMs = 0.0;      ///< simulated time since boot
  double clockDrift = 0.0;  ///< sim_config::clock_drift_ppm · 1e-6

  /// The firmware's clock at a simulated time since boot [ms]: the true time scaled by its
  /// drift (a crystal's error). now_ms and every time stamp the HAL hands over use it.
  uint32_t firmwareMs(double simMs) const { return static_cast<uint32_t>(std::llround(simMs * (1.0 + clockDrift))); }
};

namespace {

cr_world_robot *self(void *user) { return static_cast<cr_world_robot *>(user); }

uint32_t halNowMs(void *user) { return self(user)->nowMs; }

size_t halWrite(void *user, const uint8_t *bytes, size_t n) {
  cr_world_robot *r = self(user);
  return r->write ? r->write(r->writeContext, bytes, n) : n;
}

int halEepromRead(void *user, uint16_t address, uint8_t *bytes, uint16_t n) {
  return sim_eeprom_read(&self(user)->eeprom, address, bytes, n);
}

int halEepromWrite(void *user, uint16_t address, const uint8_t *bytes, uint16_t n) {
  return sim_eeprom_write(&self(user)->eeprom, address, bytes, n);
}

int halMotorOutput(void *user, const cr_motor_output *out) {
  self(user)->body->setWheelDuty(out->left_duty_percent, out->right_duty_percent);
  return 0;
}

int halMotorStatus(void *user, cr_motor_status *status) {
  const Robot &b = *self(user)->body;
  const double top = b.options().body.topSpeed;
  const double left = std::fabs(b.state().targetLeft) / top * 100.0, right = std::fabs(b.state().targetRight) / top * 100.0;
  status->left_current_dA = uint8_t(left * 0.25 + 0.5);
  status->right_current_dA = uint8_t(right * 0.25 + 0.5);
  status->temperature_c = uint8_t(30.0 + (left + right) * 0.05);
  return 0;
}

int halEncoders(void *user, int32_t *left, int32_t *right) {
  const Robot &b = *self(user)->body;
  *left = int32_t(uint32_t(uint64_t(b.leftTicks())));  // counters wrap freely
  *right = int32_t(uint32_t(uint64_t(b.rightTicks())));
  return 0;
}

int halUltrasonic(void *user, uint8_t index, uint16_t maxEchoUs, uint16_t *echoUs) {
  Robot &b = *self(user)->body;
  if (index >= b.options().sensors.ultrasonic.count) return -1;  // no such transducer
  const double maxRange = maxEchoUs * 1e-6 * kSpeedOfSound / 2.0;
  const double range = b.ultrasonicRange(index);
  *echoUs = (range < 0.0 || range > maxRange) ? 0 : uint16_t(2.0 * range / kSpeedOfSound * 1e6 + 0.5);
  return 0;
}

int halInfrared(void *user, uint8_t index, uint16_t *rangeMm) {
  Robot &b = *self(user)->body;
  if (index >= b.options().sensors.infrared.count) return -1;
  const double range = b.infraredRange(index);
  *rangeMm = range < 0.0 ? 0 : uint16_t(range * 1000.0 + 0.5);
  return 0;
}

int halBumpers(void *user, uint8_t *pressed) {
  const cairn::sim::BumperReading r = self(user)->body->bumpers();
  *pressed = uint8_t((r.front ? 0x01u : 0u) | (r.rear ? 0x02u : 0u));
  return 0;
}

int halCompass(void *user, cr_compass_sample *sample) {
  const cairn::sim::CompassReading r = self(user)->body->compass();
  sample->heading_deg = float(r.headingDeg);
  sample->mx_ut = float(r.mx);
  sample->my_ut = float(r.my);
  sample->mz_ut = float(r.mz);
  return 0;
}

int halImu(void *user, cr_imu_sample *sample) {
  Robot &b = *self(user)->body;
  const cairn::sim::AccelReading a = b.accelerometer();
  const cairn::sim::GyroReading g = b.gyro();
  sample->ax = float(a.ax);
  sample->ay = float(a.ay);
  sample->az = float(a.az);
  sample->gx = 0.0f;
  sample->gy = 0.0f;
  sample->gz = float(g.wz);
  return 0;
}

int halBattery(void *user, cr_battery_sample *sample) {
  const cairn::sim::BatteryReading r = self(user)->body->battery();
  sample->voltage_v = float(r.voltage);
  sample->current_a = float(r.current);
  return 0;
}

int halGps(void *user, cr_gps_sample *sample) {
  const cairn::sim::GpsReading r = self(user)->body->gps();
  sample->lat_e7 = int32_t(std::floor(r.latDeg * 1e7 + 0.5));
  sample->lon_e7 = int32_t(std::floor(r.lonDeg * 1e7 + 0.5));
  sample->alt_cm = 12000;
  sample->fix = 2;
  sample->satellites = 9;
  return 0;
}

int halLaser(void *user, const cr_laser_request *request, uint16_t *rangesMm) {
  Robot &b = *self(user)->body;
  const double maxRange = request->max_range_mm * 1e-3;
  for (uint16_t i = 0; i < request->count; ++i) {
    const double bearing = (request->angle_min_cdeg + double(i) * request->angle_step_cdeg) * M_PI / 18000.0;
    const double range = b.laserRange(bearing, maxRange);
    rangesMm[i] = range <= 0.0 ? 0 : uint16_t(std::lround(range * 1000.0));
  }
  return 0;
}

// The simulator's cloud is in the robot frame with z up from the floor; the firmware
// reports the camera frame (origin at the optical centre, height_m above the floor).
int halDepth(void *user, const cr_depth_request *request, cr_depth_point *points, uint16_t *count) {
  Robot &b = *self(user)->body;
  cairn::sim::DepthCameraOptions o = b.options().sensors.depthCamera;
  o.width = request->width;
  o.height = request->height;
  o.hfovDeg = request->hfov_cdeg * 0.01;
  o.vfovDeg = request->vfov_cdeg * 0.01;
  o.maxRange = request->max_range_mm * 1e-3;
  const cairn::sim::PointCloud cloud = b.depthCloud(o);
  const std::size_t capacity = std::size_t(request->width) * request->height;
  std::size_t n = 0;
  auto mm = [](double m) { return int16_t(std::clamp<long>(std::lround(m * 1000.0), -32767, 32767)); };
  for (const auto &p : cloud.points) {
    if (n >= capacity) break;
    points[n++] = {mm(p.x), mm(p.y), mm(p.z - o.height_m)};
  }
  *count = uint16_t(n);
  return 0;
}

// The simulator's sightings (ID, range, bearing), nearest first when more are in view
// than the firmware has room for; an RFID tag's ID names its landmark, so subject = barcode.
int halLandmarks(void *user, const cr_landmark_request *request, cr_landmark_sighting *sightings, uint8_t *count) {
  Robot &b = *self(user)->body;
  cairn::sim::LandmarkReading r = b.landmarks(request->max_range_mm * 1e-3, request->fov_cdeg * 0.01);
  std::sort(r.seen.begin(), r.seen.end(), [](const auto &x, const auto &y) { return x.range < y.range; });
  std::size_t n = 0;
  for (const auto &seen : r.seen) {
    if (n >= request->capacity) break;
    if (seen.id < 1 || seen.id > 65535 || seen.range < 0.0) continue;
    const auto id = uint16_t(seen.id);
    sightings[n++] = {id, id, uint16_t(std::min<long>(std::lround(seen.range * 1000.0), 65535)),
                      int16_t(std::clamp<long>(std::lround(seen.bearing * 1000.0), -3142, 3142))};
  }
  *count = uint8_t(n);
  return 0;
}

// The camera's newest result since the last poll, stamped with the firmware clock of its
// frame. The body's clock started with the firmware's (both at boot), so its time is the
// firmware's true time — a sum of floating-point steps where trueMs sums whole ticks:
// rounded to the microsecond, a frame taken in a tick gets that tick's now_ms exactly.
int halVisionHeading(void *user, cr_vision_heading_sample *sample) {
  cr_world_robot *r = self(user);
  const std::vector<cairn::sim::VisionHeadingReading> arrived = r->body->takeArrivedVisionHeadings();
  sample->fresh = arrived.empty() ? 0 : 1;
  if (arrived.empty()) return 0;
  sample->taken_ms = r->firmwareMs(std::round(arrived.back().time * 1e6) * 1e-3);
  sample->heading_deg = float(cairn::bearingDegreesOfHeading(arrived.back().theta));
  return 0;
}

cairn::sim::RobotOptions bodyOptions(const sim_config &c, uint8_t id) {
  cairn::sim::RobotOptions o;
  o.name = "robot-" + std::to_string(id);
  o.seed = c.seed ? c.seed : id;
  auto &b = o.body;
  b.wheelDiameter = c.wheel_diameter;
  b.wheelBase = c.wheel_base;
  b.gearRatio = c.gear_ratio;
  b.pulsesPerRev = c.pulses_per_rev;
  b.leftWheelError = c.left_wheel_error;
  b.rightWheelError = c.right_wheel_error;
  b.wheelBaseError = c.wheel_base_error;
  b.topSpeed = c.top_speed;
  b.motorTimeConstant = c.motor_time_constant;
  b.radius = c.radius;
  b.batteryCapacityAh = c.battery_capacity_ah;
  auto &s = o.sensors;
  s.ultrasonic.count = c.ultrasonic_count;
  s.ultrasonic.ringRadius = c.ring_radius;
  s.ultrasonic.sigma = c.ultrasonic_sigma;
  s.ultrasonic.maxRange = 6.0;  // the firmware's echo timeout cuts it shorter
  s.infrared.count = c.infrared_count;
  s.infrared.ringRadius = c.ring_radius;
  s.infrared.sigma = c.infrared_sigma;
  s.laser.sigma = c.laser_sigma;
  s.laser.mount = {c.laser_mount[0], c.laser_mount[1], c.laser_mount[2]};
  s.depthCamera.mount = {c.depth_mount[0], c.depth_mount[1], c.depth_mount[2]};
  s.landmarks.mount = {c.landmark_mount[0], c.landmark_mount[1], c.landmark_mount[2]};
  s.laser.maxRange = 80.0;  // the firmware's request sets the real limit
  s.compass.sigmaDeg = c.compass_sigma_deg;
  s.gps.enabled = true;
  s.gps.sigma = c.gps_sigma;
  s.gps.originLat = c.gps_origin_lat;
  s.gps.originLon = c.gps_origin_lon;
  auto &v = s.visionHeading;
  v.enabled = (c.sensors & SIM_SENSOR_VISION) != 0;  // its frames run on their own schedule
  v.rateHz = c.vision_rate_hz;
  v.latency = c.vision_latency_s;
  v.sigmaDeg = c.vision_sigma_deg;
  v.boundDeg = c.vision_bound_deg;
  v.dropout = c.vision_dropout;
  return o;
}

void setError(char *error, size_t size, const std::string &message) {
  if (error && size) std::snprintf(error, size, "%s", message.c_str());
}

}  // namespace

void sim_config_defaults(sim_config *c) {
  *c = sim_config{};
  c->wheel_diameter = 0.1;
  c->wheel_base = 0.35;
  c->gear_ratio = 30.0;
  c->pulses_per_rev = 500.0;
  c->left_wheel_error = 0.002;
  c->right_wheel_error = -0.002;
  c->wheel_base_error = 0.005;
  c->top_speed = 1.0;
  c->motor_time_constant = 0.1;
  c->radius = 0.2;
  c->seed = 1;
  c->ultrasonic_count = 8;
  c->infrared_count = 4;
  c->ring_radius = 0.18;
  c->ultrasonic_sigma = 0.01;
  c->infrared_sigma = 0.005;
  c->laser_sigma = 0.01;
  for (int i = 0; i < 3; ++i) c->laser_mount[i] = c->depth_mount[i] = c->landmark_mount[i] = 0.0;
  c->compass_sigma_deg = 0.5;
  c->gps_sigma = 0.3;
  c->gps_origin_lat = 45.815;
  c->gps_origin_lon = 15.9819;
  c->battery_capacity_ah = 7.0;
  c->sensors = SIM_SENSORS_DEFAULT;
  const cairn::sim::VisionHeadingOptions vision;
  c->vision_rate_hz = vision.rateHz;
  c->vision_latency_s = vision.latency;
  c->vision_sigma_deg = vision.sigmaDeg;
  c->vision_bound_deg = vision.boundDeg;
  c->vision_dropout = vision.dropout;
}

cr_world_robot *cr_world_robot_create_in(const World &world, const double *pose, const sim_config *config, uint8_t id,
                                         const char *eeprom_path, cr_sim_write_fn write, void *write_context, char *error,
                                         size_t error_size, double slip_sigma) {
  cairn::sim::RobotOptions options = bodyOptions(*config, id);
  if (slip_sigma >= 0.0) options.body.slipSigma = slip_sigma;
  if (pose) {
    options.start = {pose[0], pose[1], pose[2]};
    if (!world.isFree(pose[0], pose[1], config->radius)) {
      char text[160];
      std::snprintf(text, sizeof text, "the pose %.3g,%.3g lies within the robot's radius (%.2g m) of a wall", pose[0], pose[1],
                    config->radius);
      setError(error, error_size, text);
      return nullptr;
    }
  } else {
    const auto free = world.freePoseNearCentre(config->radius);
    if (!free) {
      setError(error, error_size, "the world has no free spot for the robot; give --pose X,Y,THETA");
      return nullptr;
    }
    options.start = *free;
  }
  auto robot = std::make_unique<cr_world_robot>();
  char reason[SIM_EEPROM_PATH_MAX + 200] = "";
  if (sim_eeprom_open(&robot->eeprom, eeprom_path, reason, sizeof reason) != 0) {
    setError(error, error_size, reason);
    return nullptr;
  }
  robot->body = std::make_unique<Robot>(world, std::move(options));
  robot->body->setScheduledReadings(false);  // the firmware polls at its own rates
  robot->write = write;
  robot->writeContext = write_context;
  robot->clockDrift = config->clock_drift_ppm * 1e-6;
  cr_hal *hal = &robot->hal;
  std::memset(hal, 0, sizeof *hal);
  hal->user = robot.get();
  hal->now_ms = halNowMs;
  hal->write = halWrite;
  hal->eeprom_read = halEepromRead;
  hal->eeprom_write = halEepromWrite;
  hal->motor_output = halMotorOutput;
  hal->motor_status = halMotorStatus;
  hal->encoders = halEncoders;
  hal->ultrasonic_echo = halUltrasonic;
  hal->infrared_range = halInfrared;
  hal->bumpers = halBumpers;
  hal->compass = halCompass;
  hal->imu = halImu;
  hal->battery = halBattery;
  hal->gps = halGps;
  hal->laser_scan = halLaser;
  hal->depth_cloud = halDepth;
  hal->landmarks = halLandmarks;
  hal->vision_heading = halVisionHeading;
  sim_sensor_set_apply(hal, config->sensors);
  // Start-up rewrites the image (boot_count, defaults for a corrupt one): held in memory
  // until a corrupt image has been copied, so no settings are lost without a trace.
  robot->eeprom.hold = 1;
  cr_robot_init(&robot->firmware, hal, id);
  if (robot->firmware.eeprom_status > 0 && robot->eeprom.path[0] &&
      sim_eeprom_keep_copy(&robot->eeprom, robot->eepromCopy, sizeof robot->eepromCopy) != 0) {
    setError(error, error_size, std::string(robot->eepromCopy) + "; the corrupt image is left as it is");
    return nullptr;
  }
  if (sim_eeprom_release(&robot->eeprom, reason, sizeof reason) != 0) {
    setError(error, error_size, reason);
    return nullptr;
  }
  return robot.release();
}

cr_world_robot *cr_world_robot_create(const char *world_path, const char *landmarks_path, const double *pose,
                                      const sim_config *config, uint8_t id, const char *eeprom_path, cr_sim_write_fn write,
                                      void *write_context, char *error, size_t error_size) {
  auto loaded = World::load(world_path ? world_path : "");
  if (!loaded) {
    setError(error, error_size, loaded.error());
    return nullptr;
  }
  auto world = std::make_unique<World>(std::move(loaded).value());
  if (landmarks_path) {
    const auto landmarks = World::loadLandmarks(landmarks_path);
    if (!landmarks) {
      setError(error, error_size, landmarks.error());
      return nullptr;
    }
    for (const auto &l : landmarks.value()) world->addLandmark(l);
  }
  char reason[400] = "";
  cr_world_robot *robot =
      cr_world_robot_create_in(*world, pose, config, id, eeprom_path, write, write_context, reason, sizeof reason);
  if (!robot) {
    setError(error, error_size, std::string(world_path) + ": " + reason);
    return nullptr;
  }
  robot->ownedWorld = std::move(world);
  return robot;
}

void cr_world_robot_destroy(cr_world_robot *robot) { delete robot; }

void cr_world_robot_receive(cr_world_robot *robot, const uint8_t *bytes, size_t n) {
  cr_robot_receive(&robot->firmware, bytes, n);
}

void cr_world_robot_step(cr_world_robot *robot) {
  const uint8_t tickMs = cr_robot_tick_ms(&robot->firmware);
  robot->body->step(tickMs * 1e-3);
  robot->trueMs += tickMs;
  robot->nowMs = robot->firmwareMs(robot->trueMs);
  cr_robot_tick(&robot->firmware);
}

uint8_t cr_world_robot_tick_ms(const cr_world_robot *robot) { return cr_robot_tick_ms(&robot->firmware); }

cr_robot *cr_world_robot_firmware(cr_world_robot *robot) { return &robot->firmware; }

const char *cr_world_robot_eeprom_copy(const cr_world_robot *robot) { return robot->eepromCopy[0] ? robot->eepromCopy : nullptr; }

void cr_world_robot_pose(const cr_world_robot *robot, double *x, double *y, double *theta) {
  const auto &p = robot->body->pose();
  *x = p.x;
  *y = p.y;
  *theta = p.theta;
}

const Robot &cr_world_robot_body(const cr_world_robot *robot) { return *robot->body; }
