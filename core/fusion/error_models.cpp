#include "fusion/error_models.h"

#include <cmath>

namespace cairn::fusion {
namespace {

struct Step {
  double dL, dR, ds, base, dThetaW, omega, dThetaG, phi, accel;
};

Step step(const State &x, const MotionInput &u, double nominalBase) {
  Step s;
  s.dL = u.leftTravel * (1.0 + x[kLeftScale]);
  s.dR = u.rightTravel * (1.0 + x[kRightScale]);
  s.ds = 0.5 * (s.dL + s.dR);
  s.base = nominalBase * (1.0 + x[kBaseError]);
  s.dThetaW = (s.dR - s.dL) / s.base;
  s.omega = correctedRate(x, u.gyroRate);
  s.dThetaG = s.omega * u.dt;
  s.phi = x[kGyroHeading] + 0.5 * s.dThetaG;
  s.accel = (u.accel - x[kAccelBias]) / (1.0 + x[kAccelScale]);
  return s;
}

}  // namespace

double correctedRate(const State &x, double gyroRate) { return (gyroRate - x[kGyroBias]) / (1.0 + x[kGyroScale]); }

double correctedTravel(const State &x, const MotionInput &u) {
  return 0.5 * (u.leftTravel * (1.0 + x[kLeftScale]) + u.rightTravel * (1.0 + x[kRightScale]));
}

State propagate(const State &x, const MotionInput &u, double nominalBase) {
  const Step s = step(x, u, nominalBase);
  State n = x;
  n[kX] += s.ds * std::cos(s.phi);
  n[kY] += s.ds * std::sin(s.phi);
  n[kWheelHeading] += s.dThetaW;
  n[kGyroHeading] += s.dThetaG;
  if (u.hasAccel) n[kAccelVelocity] += s.accel * u.dt;
  return n;
}

Jacobian propagateJacobian(const State &x, const MotionInput &u, double nominalBase) {
  const Step s = step(x, u, nominalBase);
  Jacobian F = Jacobian::Identity();
  const double c = std::cos(s.phi), sn = std::sin(s.phi);
  const double gyroGain = 1.0 + x[kGyroScale];
  const double dThetaG_dkg = -s.dThetaG / gyroGain, dThetaG_dbg = -u.dt / gyroGain;
  // Position: through Δs (wheel scales) and through the heading φ (θ_g, k_g, b_g).
  F(kX, kGyroHeading) = -s.ds * sn;
  F(kY, kGyroHeading) = s.ds * c;
  F(kX, kLeftScale) = 0.5 * u.leftTravel * c;
  F(kX, kRightScale) = 0.5 * u.rightTravel * c;
  F(kY, kLeftScale) = 0.5 * u.leftTravel * sn;
  F(kY, kRightScale) = 0.5 * u.rightTravel * sn;
  F(kX, kGyroScale) = -s.ds * sn * 0.5 * dThetaG_dkg;
  F(kY, kGyroScale) = s.ds * c * 0.5 * dThetaG_dkg;
  F(kX, kGyroBias) = -s.ds * sn * 0.5 * dThetaG_dbg;
  F(kY, kGyroBias) = s.ds * c * 0.5 * dThetaG_dbg;
  // Wheel heading.
  F(kWheelHeading, kLeftScale) = -u.leftTravel / s.base;
  F(kWheelHeading, kRightScale) = u.rightTravel / s.base;
  F(kWheelHeading, kBaseError) = -s.dThetaW / (1.0 + x[kBaseError]);
  // Gyro heading.
  F(kGyroHeading, kGyroScale) = dThetaG_dkg;
  F(kGyroHeading, kGyroBias) = dThetaG_dbg;
  // Accelerometer speed.
  if (u.hasAccel) {
    const double accelGain = 1.0 + x[kAccelScale];
    F(kAccelVelocity, kAccelScale) = -s.accel * u.dt / accelGain;
    F(kAccelVelocity, kAccelBias) = -u.dt / accelGain;
  }
  return F;
}

Covariance processCovariance(const State &x, const MotionInput &u, double nominalBase, const ProcessNoise &n) {
  const Step s = step(x, u, nominalBase);
  // G: ∂propagate/∂(u_L, u_R, g, α).
  Eigen::Matrix<double, kStateSize, 4> G = Eigen::Matrix<double, kStateSize, 4>::Zero();
  const double c = std::cos(s.phi), sn = std::sin(s.phi);
  const double gl = 1.0 + x[kLeftScale], gr = 1.0 + x[kRightScale], gg = 1.0 / (1.0 + x[kGyroScale]);
  G(kX, 0) = 0.5 * gl * c;
  G(kY, 0) = 0.5 * gl * sn;
  G(kWheelHeading, 0) = -gl / s.base;
  G(kX, 1) = 0.5 * gr * c;
  G(kY, 1) = 0.5 * gr * sn;
  G(kWheelHeading, 1) = gr / s.base;
  G(kX, 2) = -s.ds * sn * 0.5 * u.dt * gg;
  G(kY, 2) = s.ds * c * 0.5 * u.dt * gg;
  G(kGyroHeading, 2) = u.dt * gg;
  if (u.hasAccel) G(kAccelVelocity, 3) = u.dt / (1.0 + x[kAccelScale]);
  const Eigen::Vector4d sigma(n.leftTravel, n.rightTravel, n.gyroRate, n.accel);
  Covariance Q = G * sigma.cwiseAbs2().asDiagonal() * G.transpose();
  Q(kGyroBias, kGyroBias) += n.gyroBiasStep * n.gyroBiasStep;
  for (int i : {kLeftScale, kRightScale, kBaseError, kGyroScale, kAccelScale}) Q(i, i) += n.scaleStep * n.scaleStep;
  return Q;
}

double headingAgreement(const State &x) { return x[kWheelHeading] - x[kGyroHeading]; }

RowJacobian headingAgreementJacobian() {
  RowJacobian H = RowJacobian::Zero();
  H[kWheelHeading] = 1.0;
  H[kGyroHeading] = -1.0;
  return H;
}

// The speed in the middle of the step, v_a − a dt/2, against the wheels' mean speed.
double speedAgreement(const State &x, const MotionInput &u) {
  const double a = (u.accel - x[kAccelBias]) / (1.0 + x[kAccelScale]);
  return x[kAccelVelocity] - 0.5 * a * u.dt - correctedTravel(x, u) / u.dt;
}

RowJacobian speedAgreementJacobian(const State &x, const MotionInput &u) {
  RowJacobian H = RowJacobian::Zero();
  const double gain = 1.0 + x[kAccelScale];
  const double a = (u.accel - x[kAccelBias]) / gain;
  H[kAccelVelocity] = 1.0;
  H[kAccelScale] = 0.5 * u.dt * a / gain;
  H[kAccelBias] = 0.5 * u.dt / gain;
  H[kLeftScale] = -0.5 * u.leftTravel / u.dt;
  H[kRightScale] = -0.5 * u.rightTravel / u.dt;
  return H;
}

double compassHeading(const State &x) { return x[kGyroHeading] + x[kCompassBias]; }

RowJacobian compassHeadingJacobian() {
  RowJacobian H = RowJacobian::Zero();
  H[kGyroHeading] = 1.0;
  H[kCompassBias] = 1.0;
  return H;
}

double absoluteHeading(const State &x, double gyroRate, double lead) {
  return x[kGyroHeading] + correctedRate(x, gyroRate) * lead;
}

RowJacobian absoluteHeadingJacobian(const State &x, double gyroRate, double lead) {
  RowJacobian H = RowJacobian::Zero();
  const double gain = 1.0 + x[kGyroScale];
  H[kGyroHeading] = 1.0;
  H[kGyroScale] = -correctedRate(x, gyroRate) * lead / gain;
  H[kGyroBias] = -lead / gain;
  return H;
}

}  // namespace cairn::fusion
