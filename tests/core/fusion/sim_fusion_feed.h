#pragma once
// SimFusionFeed: turns the built-in simulator's readings into the pose-fusion filter's
// inputs — one MotionInput per gyro reading (encoder increments since the last one, the
// accelerometer of the same instant), the compass as a CCW heading, the vision headings
// with the time they were taken. Shared by tests/core/fusion and bench_pose_fusion; the
// runtime's own feed (issue 16's wiring) will take its place.
#include "common/angle.h"
#include "fusion/fusion_state.h"
#include "sim/sensors.h"

#include <cmath>
#include <optional>
#include <variant>
#include <vector>

namespace cairn::fusion::testing {

struct FeedCompass {
  double time = 0, heading = 0, fieldStrength = 0;  ///< heading CCW from world +x, radians
};

struct FeedStep {
  std::optional<MotionInput> motion;  ///< a filter step is due
  std::optional<sim::OdometryReading> odometry;
  std::optional<FeedCompass> compass;
  std::vector<sim::VisionHeadingReading> vision;  ///< delivered now, taken earlier
};

class SimFusionFeed {
 public:
  explicit SimFusionFeed(const sim::BodyOptions &body)
      : metresPerTick_(M_PI * body.wheelDiameter / (body.gearRatio * body.pulsesPerRev)) {}

  /// One physics step's readings (odometry, gyro and accelerometer at one rate).
  FeedStep take(const std::vector<sim::SensorReading> &readings) {
    FeedStep out;
    const sim::GyroReading *gyro = nullptr;
    const sim::AccelReading *accel = nullptr;
    for (const auto &r : readings) {
      if (auto *p = std::get_if<sim::OdometryReading>(&r)) out.odometry = *p;
      if (auto *p = std::get_if<sim::GyroReading>(&r)) gyro = p;
      if (auto *p = std::get_if<sim::AccelReading>(&r)) accel = p;
      if (auto *p = std::get_if<sim::CompassReading>(&r))  // clockwise from north → CCW from east
        out.compass = FeedCompass{p->time, headingOfBearingDegrees(p->headingDeg), p->fieldStrength};
      if (auto *p = std::get_if<sim::VisionHeadingReading>(&r)) out.vision.push_back(*p);
    }
    if (out.odometry && gyro) {
      MotionInput u;
      u.time = gyro->time;
      u.dt = gyro->time - lastTime_;
      u.leftTravel = double(out.odometry->leftTicks - lastLeft_) * metresPerTick_;
      u.rightTravel = double(out.odometry->rightTicks - lastRight_) * metresPerTick_;
      u.gyroRate = gyro->wz;
      u.hasAccel = accel != nullptr;
      u.accel = accel ? accel->ax : 0.0;
      lastLeft_ = out.odometry->leftTicks;
      lastRight_ = out.odometry->rightTicks;
      lastTime_ = gyro->time;
      out.motion = u;
    }
    return out;
  }

 private:
  double metresPerTick_;
  int64_t lastLeft_ = 0, lastRight_ = 0;
  double lastTime_ = 0.0;
};

}  // namespace cairn::fusion::testing
