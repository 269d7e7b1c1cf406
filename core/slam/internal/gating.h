#pragma once
// χ² distances of linearised measurements against the state, and the filter's own clock.

#include "slam/ekf_state.h"
#include "slam/linearised_observation.h"

#include <limits>
#include <vector>

namespace cairn::slam::internal {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// CPU time of the calling thread [s]: the filter's own timing is not inflated by other load.
double threadSeconds();

/// Squared Mahalanobis distance of one measurement's innovation (∞ when S is not positive).
double mahalanobis2(const EkfState &state, const LinearisedObservation &obs);

/// Joint squared Mahalanobis distance of a stack of measurements.
double jointMahalanobis2(const EkfState &state, const std::vector<LinearisedObservation> &stack);

}  // namespace cairn::slam::internal
