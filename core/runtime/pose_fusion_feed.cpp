#include "runtime/pose_fusion_feed.h"

#include "team/coordinator.h"

#include "common/angle.h"
#include "sim/sensors.h"

#include <cmath>
#include <cstring>

namespace cairn::runtime {

namespace {

constexpr double kDeg = M_PI / 180.0;
// The built-in robot's firmware (firmware/core/modules): a 20 ms tick (communication
// tick_ms), dead reckoning and IMU reported every 5 ticks; the IMU's sample is the one
// acquired in the reporting tick.
constexpr double kTickSeconds = 0.020;
constexpr double kReportSeconds = 5 * kTickSeconds;
constexpr double kImuKeepSeconds = 2.0;

double field(const DecodedReport &r, std::string_view name) {
  const FieldValue *f = r.values.find(name);
  return f && !f->values.empty() ? f->values.front() : std::nan("");
}

}  // namespace

const char *motionSourceName(MotionSource source) {
  switch (source) {
    case MotionSource::Fused: return "fused";
    case MotionSource::Calibrated: return "calibrated";
    case MotionSource::Wheels: break;
  }
  return "wheels";
}

std::optional<MotionSource> motionSourceFromName(const char *name) {
  if (!name) return std::nullopt;
  if (std::strcmp(name, "wheels") == 0) return MotionSource::Wheels;
  if (std::strcmp(name, "fused") == 0) return MotionSource::Fused;
  if (std::strcmp(name, "calibrated") == 0) return MotionSource::Calibrated;
  return std::nullopt;
}

PoseFusionFeedSettings builtInRobotFusionSettings() {
  // The simulator's models (core/sim/sensors.h) as cairn-robot sets them up, and the
  // firmware's defaults (dead_reckoning settings = the body's nominal values).
  const sim::BodyOptions body;
  const sim::GyroOptions gyro;
  const sim::CompassOptions compass;
  PoseFusionFeedSettings s;
  s.metresPerTick = M_PI * body.wheelDiameter / (body.gearRatio * body.pulsesPerRev);
  fusion::PoseFusionOptions &o = s.filter;
  o.wheelBase = body.wheelBase;
  o.headingSigma = 0.01 * kDeg;  // the odometry frame starts at the robot's pose: the filter starts on it
  // Wheel diameter errors: cairn-robot's default ±0.002, the shipped scenarios' wheel_error
  // up to 0.004 (--wheel-error takes ±0.2): a prior wide enough for all of them.
  o.wheelScaleSigma = 2.5 * std::fabs(body.leftWheelError);
  o.wheelBaseSigma = 2.0 * std::fabs(body.wheelBaseError);
  o.gyroBiasSigma = 3.0 * std::fabs(gyro.bias);
  o.slipSigma = body.slipSigma;
  o.gyroSigma = gyro.sigma;
  o.gyroBiasRandomWalk = gyro.biasRandomWalk;
  // The gyro reads the yaw rate of one 20 ms physics tick, slip jitter included (variance
  // 2 slip² s / (b² tick) per sample); the step's rate is the mean of two samples 0.1 s
  // apart, and the true heading change over the step holds the jitter of all five ticks
  // (2 slip² s dt / b²), unseen by the samples. Per unit of wheel speed s, as a rate over dt:
  //   vibration² = slip² / b² · (1/tick + 2/dt).
  o.gyroVibration = body.slipSigma / body.wheelBase * std::sqrt(1.0 / kTickSeconds + 2.0 / kReportSeconds);
  // The accelerometer reads the acceleration of one 20 ms tick, reported at 10 Hz: the
  // motors' 0.1 s time constant changes the acceleration faster than that, so the samples
  // cannot be integrated into a speed. Not used (the common-mode wheel scale then stays
  // at its prior, as the filter's README says it does anyway).
  s.useAccelerometer = false;
  o.useAccelerometer = false;
  o.compassSigma = compass.sigmaDeg * kDeg;
  // The filter's own field rule, as bench_pose_fusion derives it: |B| within 3σ of the
  // magnetometer's field noise of the start value (the firmware's 20 % is far looser).
  const double fieldUt = std::hypot(compass.horizontalFieldUt, compass.verticalFieldUt);
  o.fieldThresholdPercent = 100.0 * 3.0 * compass.fieldSigmaUt / fieldUt;
  o.compassConfirmSeconds = 0.0;  // the shipped worlds have no magnetic zones: the thesis's rule
  // The vision heading's error is Gaussian clipped to its bound: at most its sigma. Its
  // frames arrive `latency` late (0.2 s), well within the history.
  const sim::VisionHeadingOptions vision;
  o.visionSigma = vision.sigmaDeg * kDeg;
  o.historySeconds = 1.0;
  return s;
}

PoseFusionFeed::PoseFusionFeed(PoseFusionFeedSettings settings) : settings_(std::move(settings)) {}

PoseFusionFeed::~PoseFusionFeed() = default;

void PoseFusionFeed::setStartHeading(int robot, double theta) { robots_[robot].startHeading = theta; }

bool PoseFusionFeed::fuses(int robot) const {
  const auto it = robots_.find(robot);
  return it != robots_.end() && !it->second.imu.empty();
}

const fusion::PoseFusionFilter *PoseFusionFeed::filter(int robot) const {
  const auto it = robots_.find(robot);
  return it == robots_.end() ? nullptr : it->second.filter.get();
}

const fusion::HeadingTrace *PoseFusionFeed::trace(int robot) const {
  const auto it = robots_.find(robot);
  return it == robots_.end() || !it->second.filter ? nullptr : &it->second.trace;
}

PoseFusionFeedCounters PoseFusionFeed::counters(int robot) const {
  const auto it = robots_.find(robot);
  return it == robots_.end() ? PoseFusionFeedCounters{} : it->second.counters;
}

std::vector<FusedMotion> PoseFusionFeed::onReport(const DecodedReport &report) {
  std::vector<FusedMotion> out;
  if (!report.packetLayout) return out;
  const std::string &name = report.packetLayout->name;
  const int id = report.robot;
  if (name == "ImuData") {
    Robot &r = robots_[id];
    const Sample s{field(report, "time"), field(report, "gz"), field(report, "ax")};
    if (!std::isfinite(s.time) || !std::isfinite(s.gyro)) return out;
    if (!r.imu.empty() && s.time <= r.imu.back().time) {
      ++r.counters.outOfOrder;
      return out;
    }
    ++r.counters.imuReports;
    r.imu.push_back(s);
    r.lastDeviceTime = std::max(r.lastDeviceTime, s.time);
    while (r.imu.size() > 2 && r.imu[1].time < s.time - kImuKeepSeconds) r.imu.pop_front();
    drain(id, r, out);
  } else if (name == "DeadReckoningData") {
    const auto it = robots_.find(id);
    if (it == robots_.end() || it->second.imu.empty()) return out;  // no gyro (yet): wheels
    Robot &r = it->second;
    const double t = field(report, "time"), left = field(report, "left_ticks"), right = field(report, "right_ticks");
    const Eigen::Vector3d wheels(field(report, "x"), field(report, "y"), field(report, "theta"));
    if (!std::isfinite(t) || !std::isfinite(left) || !std::isfinite(right) || !wheels.allFinite()) return out;
    const double last = !r.pending.empty() ? r.pending.back().time : (r.filter ? r.lastTime : -1.0);
    if (t <= last) {
      ++r.counters.outOfOrder;
      return out;
    }
    r.lastDeviceTime = std::max(r.lastDeviceTime, t);
    r.pending.push_back({t, report.receivedAtMs, int32_t(std::llround(left)), int32_t(std::llround(right)), wheels});
    drain(id, r, out);
  } else if (name == "CompassData") {
    const auto it = robots_.find(id);
    if (it == robots_.end() || !it->second.filter || !settings_.useCompass || !it->second.startHeading) return out;
    Robot &r = it->second;
    const double headingDeg = field(report, "heading"), fieldUt = field(report, "field"), accepted = field(report, "accepted");
    if (!std::isfinite(headingDeg) || !std::isfinite(fieldUt) || !(accepted > 0.5)) {
      ++r.counters.compassRefused;
      ++r.counters.compassFirmwareRefused;
      if (std::isfinite(headingDeg)) r.trace.addCompass({r.lastDeviceTime, headingOfBearingDegrees(headingDeg), false});
      return out;
    }
    // CompassData carries no time: it goes out in the tick of the last report before it
    // (DeadReckoningData of the same tick), and is applied after the step that ends there.
    const Compass reading{r.lastDeviceTime, odometryHeading(r, headingDeg), fieldUt};
    if (reading.time <= r.filter->time())
      applyCompass(r, reading);
    else
      r.compass.push_back(reading);
  } else if (name == "VisionHeadingData" && settings_.useVision) {
    onVision(robots_[id], report);
  }
  return out;
}

double PoseFusionFeed::odometryHeading(const Robot &r, double bearingDeg) {
  return normaliseAngle(headingOfBearingDegrees(bearingDeg) - *r.startHeading);
}

void PoseFusionFeed::onVision(Robot &r, const DecodedReport &report) {
  const double t = field(report, "time"), headingDeg = field(report, "heading"), latency = field(report, "latency");
  if (!r.filter || !r.startHeading) {
    ++r.counters.visionRefused;
    ++r.counters.visionBeforeStart;
    return;
  }
  if (!std::isfinite(t) || !std::isfinite(headingDeg)) {
    ++r.counters.visionRefused;
    return;
  }
  if (t <= r.lastVisionTime) {  // a repeat (GetModuleData) or a reordered report
    ++r.counters.outOfOrder;
    return;
  }
  r.lastVisionTime = t;
  const Vision v{t, odometryHeading(r, headingDeg), latency};
  // Taken after the latest step: applied once a step reaches its time, not extrapolated.
  if (v.time <= r.filter->time())
    applyVision(r, v);
  else
    r.vision.push_back(v);
}

void PoseFusionFeed::applyVision(Robot &r, const Vision &v) {
  const fusion::DelayedVerdict verdict = r.filter->addAbsoluteHeading(v.time, v.heading);
  r.trace.addVision({v.time, normaliseAngle(v.heading + *r.startHeading), verdict == fusion::DelayedVerdict::Applied, v.latency});
  switch (verdict) {
    case fusion::DelayedVerdict::Applied:
      ++r.counters.visionApplied;
      r.counters.visionLatency = v.latency;
      return;
    case fusion::DelayedVerdict::TooOld: ++r.counters.visionTooOld; break;
    case fusion::DelayedVerdict::InFuture: ++r.counters.visionInFuture; break;
    case fusion::DelayedVerdict::Invalid: break;
  }
  ++r.counters.visionRefused;
}

void PoseFusionFeed::applyCompass(Robot &r, const Compass &c) {
  const double time = std::min(c.time, r.filter->time());
  const fusion::CompassVerdict v = r.filter->addCompass(time, c.heading, c.field);
  r.trace.addCompass({time, normaliseAngle(c.heading + r.startHeading.value_or(0.0)), v == fusion::CompassVerdict::Accepted});
  if (v == fusion::CompassVerdict::Accepted) {
    ++r.counters.compassApplied;
    return;
  }
  ++r.counters.compassRefused;
  if (v == fusion::CompassVerdict::FieldDisturbed) ++r.counters.compassFieldRefused;
  if (v == fusion::CompassVerdict::Innovation) ++r.counters.compassGateRefused;
}

void PoseFusionFeed::drain(int id, Robot &r, std::vector<FusedMotion> &out) {
  while (!r.pending.empty() && !r.imu.empty() && r.imu.back().time >= r.pending.front().time) {
    const Pending p = r.pending.front();
    r.pending.pop_front();
    if (!r.filter) {
      r.filter = std::make_unique<fusion::PoseFusionFilter>(settings_.filter, p.wheels.x(), p.wheels.y(), p.wheels.z(), p.time);
      r.gyroOnly = r.wheelsUnwrapped = p.wheels.z();
    } else {
      fusion::MotionInput u;
      u.time = p.time;
      u.dt = p.time - r.lastTime;
      u.leftTravel = double(int32_t(uint32_t(p.left) - uint32_t(r.lastLeft))) * settings_.metresPerTick;  // counters wrap
      u.rightTravel = double(int32_t(uint32_t(p.right) - uint32_t(r.lastRight))) * settings_.metresPerTick;
      u.gyroRate = meanOver(r.imu, r.lastTime, p.time, &Sample::gyro);
      u.hasAccel = settings_.useAccelerometer;
      u.accel = u.hasAccel ? meanOver(r.imu, r.lastTime, p.time, &Sample::accel) : 0.0;
      if (r.filter->step(u)) ++r.counters.steps;
      if (std::isfinite(u.gyroRate)) r.gyroOnly += u.gyroRate * u.dt;
      r.wheelsUnwrapped += normaliseAngle(p.wheels.z() - r.wheelsUnwrapped);
    }
    r.lastTime = p.time;
    r.lastLeft = p.left;
    r.lastRight = p.right;
    while (!r.compass.empty() && r.compass.front().time <= p.time) {
      applyCompass(r, r.compass.front());
      r.compass.pop_front();
    }
    while (!r.vision.empty() && r.vision.front().time <= p.time) {
      applyVision(r, r.vision.front());
      r.vision.pop_front();
    }
    const fusion::PoseFusionFilter &f = *r.filter;
    const double toWorld = r.startHeading.value_or(0.0);
    r.trace.addStep({p.time, r.wheelsUnwrapped + toWorld, r.gyroOnly + toWorld, f.heading() + toWorld});
    const Eigen::Vector3d &c = f.calibratedPose();
    out.push_back({id, p.time, p.receivedAtMs, Eigen::Vector3d(f.x(), f.y(), normaliseAngle(f.heading())), p.wheels,
                   Eigen::Vector3d(c.x(), c.y(), normaliseAngle(c.z()))});
  }
}

double PoseFusionFeed::meanOver(const std::deque<Sample> &samples, double t0, double t1, double Sample::*value) {
  auto at = [&](double t) {
    if (t <= samples.front().time) return samples.front().*value;
    if (t >= samples.back().time) return samples.back().*value;
    for (std::size_t i = 1; i < samples.size(); ++i)
      if (samples[i].time >= t) {
        const Sample &a = samples[i - 1], &b = samples[i];
        const double k = (t - a.time) / (b.time - a.time);
        return a.*value + k * (b.*value - a.*value);
      }
    return samples.back().*value;
  };
  if (!(t1 > t0)) return at(t1);
  double area = 0.0, t = t0, v = at(t0);
  for (const Sample &s : samples) {
    if (s.time <= t0) continue;
    if (s.time >= t1) break;
    area += 0.5 * (v + s.*value) * (s.time - t);
    t = s.time;
    v = s.*value;
  }
  area += 0.5 * (v + at(t1)) * (t1 - t);
  return area / (t1 - t0);
}

}  // namespace cairn::runtime
