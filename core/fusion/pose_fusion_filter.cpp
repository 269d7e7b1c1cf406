#include "fusion/pose_fusion_filter.h"

#include "common/angle.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cairn::fusion {

PoseFusionFilter::PoseFusionFilter(PoseFusionOptions options, double x, double y, double theta, double time)
    : options_(options), time_(time), calibrated_(x, y, theta) {
  x_.setZero();
  x_[kX] = x;
  x_[kY] = y;
  x_[kWheelHeading] = theta;
  x_[kGyroHeading] = theta;
  const PoseFusionOptions &o = options_;
  State sigma;
  sigma << o.positionSigma, o.positionSigma, o.headingSigma, o.headingSigma, o.wheelScaleSigma, o.wheelScaleSigma,
      o.wheelBaseSigma, o.gyroScaleSigma, o.gyroBiasSigma, o.accelVelocitySigma, o.accelScaleSigma, o.accelBiasSigma,
      o.compassBiasSigma;
  P_ = sigma.cwiseAbs2().asDiagonal();
  // Both headings start from the same known start heading: their errors are one error.
  P_(kWheelHeading, kGyroHeading) = P_(kGyroHeading, kWheelHeading) = o.headingSigma * o.headingSigma;
}

void PoseFusionFilter::update(double innovation, const RowJacobian &H, double variance) {
  const Eigen::Matrix<double, kStateSize, 1> PHt = P_ * H.transpose();
  const double S = (H * PHt)(0, 0) + variance;
  if (!(S > 0.0)) return;
  const State K = PHt / S;
  const State delta = K * innovation;
  // Joseph form: stays symmetric and positive through thousands of tight agreements.
  const Jacobian IKH = Jacobian::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * variance * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  // Feedback: the estimated errors go into the dead reckoning; the error state is zero again.
  x_ += delta;
  lastCorrection_ = delta;
}

void PoseFusionFilter::predictAndAgree(const MotionInput &input) {
  MotionInput u = input;
  if (!options_.useAccelerometer) u.hasAccel = false;
  const PoseFusionOptions &o = options_;
  ProcessNoise n;
  // The wheels' mean speed: what makes the body shake and slip.
  const double speed = u.dt > 0.0 ? 0.5 * (std::fabs(u.leftTravel) + std::fabs(u.rightTravel)) / u.dt : 0.0;
  n.leftTravel = o.slipSigma * std::sqrt(std::fabs(u.leftTravel));
  n.rightTravel = o.slipSigma * std::sqrt(std::fabs(u.rightTravel));
  n.gyroRate = std::sqrt(o.gyroSigma * o.gyroSigma + o.gyroVibration * o.gyroVibration * speed);
  n.accel = std::sqrt(o.accelSigma * o.accelSigma + o.accelVibration * o.accelVibration * speed);
  n.gyroBiasStep = o.gyroBiasRandomWalk * std::sqrt(u.dt);
  n.scaleStep = o.scaleRandomWalk * std::sqrt(u.dt);
  MotionInput linearisation = u;
  linearisation.gyroRate = regressor_.gyroRate;
  linearisation.accel = regressor_.accel;
  const Jacobian F = propagateJacobian(x_, linearisation, o.wheelBase);
  const Covariance Q = processCovariance(x_, u, o.wheelBase, n);
  x_ = propagate(x_, u, o.wheelBase);
  P_ = F * P_ * F.transpose() + Q;
  time_ = u.time;
  ++counters_.steps;

  if (o.useWheelHeading)
    update(-headingAgreement(x_), headingAgreementJacobian(), o.headingAgreementSigma * o.headingAgreementSigma);
  if (u.hasAccel && u.dt > 0.0) {
    // The wheels' mean speed over the step carries their slip; the accelerometer's
    // mid-step speed its reading noise and the sample-and-hold of a changing acceleration.
    const double slip = o.slipSigma * o.slipSigma * (std::fabs(u.leftTravel) + std::fabs(u.rightTravel)) / (4.0 * u.dt * u.dt);
    const double a = (u.accel - x_[kAccelBias]) / (1.0 + x_[kAccelScale]);
    const double hold = 0.5 * a * u.dt;
    const double noise = 0.5 * n.accel * u.dt;
    update(-speedAgreement(x_, u), speedAgreementJacobian(x_, linearisation), slip + hold * hold + noise * noise);
  }
  constexpr double kSmoothing = 0.2;  // about five steps
  regressor_.gyroRate += kSmoothing * (u.gyroRate - regressor_.gyroRate);
  regressor_.accel += kSmoothing * (u.accel - regressor_.accel);
}

void PoseFusionFilter::applyAbsolute(const Absolute &a) {
  if (a.kind == AbsoluteKind::Compass) {
    update(normaliseAngle(a.value - compassHeading(x_)), compassHeadingJacobian(), options_.compassSigma * options_.compassSigma);
  } else {
    update(normaliseAngle(a.value - absoluteHeading(x_, a.gyroRate, a.lead)), absoluteHeadingJacobian(x_, a.gyroRate, a.lead),
           options_.visionSigma * options_.visionSigma);
  }
}

bool PoseFusionFilter::step(const MotionInput &u) {
  const bool finite = std::isfinite(u.time) && std::isfinite(u.dt) && std::isfinite(u.leftTravel) &&
                      std::isfinite(u.rightTravel) && std::isfinite(u.gyroRate) && (!u.hasAccel || std::isfinite(u.accel));
  if (!finite || !(u.dt > 0.0)) {
    ++counters_.invalidInputs;
    return false;
  }
  {
    // The increment as the estimates stand, turned from the filter's heading into the
    // calibrated odometry's (they part where an update corrected the heading).
    MotionInput pure = u;
    pure.hasAccel = pure.hasAccel && options_.useAccelerometer;
    const State predicted = propagate(x_, pure, options_.wheelBase);
    const double turn = calibrated_.z() - x_[kGyroHeading];
    const double dx = predicted[kX] - x_[kX], dy = predicted[kY] - x_[kY];
    calibrated_.x() += std::cos(turn) * dx - std::sin(turn) * dy;
    calibrated_.y() += std::sin(turn) * dx + std::cos(turn) * dy;
    calibrated_.z() += predicted[kGyroHeading] - x_[kGyroHeading];
  }
  history_.push_back(Record{u, x_, P_, regressor_, {}});
  predictAndAgree(u);
  trimHistory();
  confirmCompass();
  return true;
}

void PoseFusionFilter::trimHistory() {
  while (history_.size() > 1 && history_.front().input.time < time_ - options_.historySeconds) history_.pop_front();
}

CompassVerdict PoseFusionFilter::addCompass(double time, double heading, double fieldStrength) {
  if (!std::isfinite(time) || !std::isfinite(heading) || !std::isfinite(fieldStrength) || !(fieldStrength > 0.0)) {
    ++counters_.invalidInputs;
    return CompassVerdict::Invalid;
  }
  if (referenceField_ <= 0.0) referenceField_ = fieldStrength;
  const double hold = options_.compassConfirmSeconds;
  // Near iron or motors the field strength changes and the heading is not to be trusted.
  if (std::fabs(fieldStrength - referenceField_) > options_.fieldThresholdPercent * 0.01 * referenceField_) {
    ++counters_.compassDisturbed;
    lastDisturbed_ = time;
    gateStreak_ = {};  // a lock-out is judged on calm readings only
    // Held readings taken shortly before: already near the disturbance.
    while (!heldCompass_.empty() && heldCompass_.back().time >= time - hold) {
      heldCompass_.pop_back();
      ++counters_.compassNearDisturbance;
    }
    return CompassVerdict::FieldDisturbed;
  }
  if (hold > 0.0) {
    if (time - lastDisturbed_ < hold) {
      ++counters_.compassNearDisturbance;
      return CompassVerdict::NearDisturbance;
    }
    heldCompass_.push_back(Absolute{AbsoluteKind::Compass, time, heading, 0.0, 0.0});
    confirmCompass();
    return CompassVerdict::Held;
  }
  if (!passesCompassGate(heading) && !recoverFromLockOut(time, heading)) {
    ++counters_.compassInnovation;
    return CompassVerdict::Innovation;
  }
  gateStreak_ = {};
  const Absolute a{AbsoluteKind::Compass, time, heading, 0.0, 0.0};
  applyAbsolute(a);
  if (!history_.empty()) history_.back().absolutes.push_back(a);
  ++counters_.compassAccepted;
  return CompassVerdict::Accepted;
}

bool PoseFusionFilter::passesCompassGate(double heading) const {
  if (options_.compassGateSigmas <= 0.0) return true;
  const double innovation = normaliseAngle(heading - compassHeading(x_));
  const RowJacobian H = compassHeadingJacobian();
  const double S = (H * P_ * H.transpose())(0, 0) + options_.compassSigma * options_.compassSigma;
  return innovation * innovation <= options_.compassGateSigmas * options_.compassGateSigmas * S;
}

bool PoseFusionFilter::recoverFromLockOut(double time, double heading) {
  const int needed = options_.compassRecoverReadings;
  if (needed <= 0) return false;
  const double innovation = normaliseAngle(heading - compassHeading(x_));
  const double side = innovation >= 0.0 ? 1.0 : -1.0;
  if (gateStreak_.count == 0 || side != gateStreak_.side) gateStreak_ = {0, time, side};
  ++gateStreak_.count;
  if (gateStreak_.count < needed || time - gateStreak_.since < options_.compassRecoverSeconds) return false;
  // The wheels' and the gyro's headings are held together by their agreement: widen
  // their common part, leave their difference as known.
  const double widen = innovation * innovation;
  for (int i : {kWheelHeading, kGyroHeading})
    for (int j : {kWheelHeading, kGyroHeading}) P_(i, j) += widen;
  ++counters_.compassRecoveries;
  return true;
}

bool PoseFusionFilter::insertAt(Absolute a, bool compassGate) {
  // The step whose end lies nearest the measurement.
  std::size_t k = 0;
  double best = std::fabs(history_[0].input.time - a.time);
  for (std::size_t i = 1; i < history_.size(); ++i) {
    const double d = std::fabs(history_[i].input.time - a.time);
    if (d < best) {
      best = d;
      k = i;
    }
  }
  Record &at = history_[k];
  a.lead = a.kind == AbsoluteKind::Vision ? a.time - at.input.time : 0.0;
  a.gyroRate = at.input.gyroRate;
  // Back to the state before step k, then every step again with what it had.
  x_ = at.before;
  P_ = at.beforeP;
  regressor_ = at.regressor;
  bool applied = false;
  for (std::size_t i = k; i < history_.size(); ++i) {
    Record &r = history_[i];
    r.before = x_;
    r.beforeP = P_;
    r.regressor = regressor_;
    predictAndAgree(r.input);
    --counters_.steps;  // a replay is not a new step
    ++counters_.replayedSteps;
    for (const Absolute &old : r.absolutes) applyAbsolute(old);
    if (i == k && (!compassGate || passesCompassGate(a.value))) {
      applyAbsolute(a);
      r.absolutes.push_back(a);
      applied = true;
    }
  }
  return applied;
}

void PoseFusionFilter::confirmCompass() {
  const double hold = options_.compassConfirmSeconds;
  while (!heldCompass_.empty() && heldCompass_.front().time <= time_ - hold + 1e-9) {
    const Absolute a = heldCompass_.front();
    heldCompass_.pop_front();
    if (history_.empty() || a.time < history_.front().input.time - history_.front().input.dt - 1e-9) {
      ++counters_.compassTooOld;
      continue;
    }
    if (insertAt(a, true))
      ++counters_.compassAccepted;
    else
      ++counters_.compassInnovation;
  }
}

DelayedVerdict PoseFusionFilter::addAbsoluteHeading(double time, double heading) {
  if (!std::isfinite(time) || !std::isfinite(heading)) {
    ++counters_.invalidInputs;
    return DelayedVerdict::Invalid;
  }
  const double halfStep = history_.empty() ? 1e-9 : 0.5 * history_.back().input.dt + 1e-9;
  if (time > time_ + halfStep) {
    ++counters_.visionInFuture;
    return DelayedVerdict::InFuture;
  }
  if (options_.delay == DelayHandling::OnArrival || history_.empty() || time >= time_ - halfStep) {
    // Current (or treated as current): no replay.
    const double rate = history_.empty() ? 0.0 : history_.back().input.gyroRate;
    const double lead = options_.delay == DelayHandling::OnArrival ? 0.0 : time - time_;
    const Absolute a{AbsoluteKind::Vision, time, heading, lead, rate};
    applyAbsolute(a);
    if (!history_.empty()) history_.back().absolutes.push_back(a);
    ++counters_.visionApplied;
    return DelayedVerdict::Applied;
  }
  // The step whose end lies nearest the measurement; the oldest step's start is the limit.
  const Record &oldest = history_.front();
  if (time < oldest.input.time - oldest.input.dt - 1e-9) {
    ++counters_.visionTooOld;
    return DelayedVerdict::TooOld;
  }
  insertAt(Absolute{AbsoluteKind::Vision, time, heading, 0.0, 0.0}, false);
  ++counters_.visionApplied;
  return DelayedVerdict::Applied;
}

}  // namespace cairn::fusion
