#pragma once
// The sensor error models of App. A as functions of the full state, with their analytic
// Jacobians (checked against numeric ones in tests/core/fusion/test_fusion_models).
//   wheels:  d_L = u_L (1 + k_L), d_R = u_R (1 + k_R), Δs = (d_L + d_R)/2,
//            Δθ_w = (d_R − d_L) / (b (1 + k_b))
//   gyro:    ω = (g − b_g) / (1 + k_g), Δθ_g = ω dt
//   accel:   a = (α − b_a) / (1 + k_a), v_a ← v_a + a dt
//   compass: ψ = θ + b_c
//   pose:    x ← x + Δs cos(θ_g + Δθ_g/2), y ← y + Δs sin(θ_g + Δθ_g/2)
// Scale factors, wheel distance and biases are constant apart from slow random walks.
#include "fusion/fusion_state.h"

#include <Eigen/Core>

namespace cairn::fusion {

/// Dead reckoning with the sensor errors removed: the state after one step.
State propagate(const State &x, const MotionInput &u, double nominalBase);
/// ∂propagate/∂x at x.
Jacobian propagateJacobian(const State &x, const MotionInput &u, double nominalBase);
/// The process noise covariance of one step: G Σ Gᵀ over the input noises plus the
/// random walks of the sensor errors.
Covariance processCovariance(const State &x, const MotionInput &u, double nominalBase, const ProcessNoise &n);

/// The corrected gyro rate ω of a step.
double correctedRate(const State &x, double gyroRate);
/// The corrected wheel travel Δs of a step.
double correctedTravel(const State &x, const MotionInput &u);

/// Scalar measurement models h(x) and their Jacobians ∂h/∂x.
/// Wheels and gyro agree on the heading: 0 = θ_w − θ_g.
double headingAgreement(const State &x);
RowJacobian headingAgreementJacobian();
/// Wheels and accelerometer agree on the speed: 0 = v_a − Δs/dt.
double speedAgreement(const State &x, const MotionInput &u);
RowJacobian speedAgreementJacobian(const State &x, const MotionInput &u);
/// The compass: ψ = θ_g + b_c.
double compassHeading(const State &x);
RowJacobian compassHeadingJacobian();
/// An absolute heading taken `lead` seconds after the state's time (vision): θ_g + ω lead,
/// with ω the corrected rate of the step around it.
double absoluteHeading(const State &x, double gyroRate, double lead);
RowJacobian absoluteHeadingJacobian(const State &x, double gyroRate, double lead);

}  // namespace cairn::fusion
