#pragma once
// Association by joint compatibility branch and bound (Neira & Tardós 2001): the largest set
// of pairings of a scan that is jointly inside the χ² gate; ties go to the smaller joint
// distance. Scans larger than AssociationOptions::jcbbMaxMeasurements use nearest neighbour.

#include "slam/ekf_state.h"
#include "slam/internal/association.h"

#include <vector>

namespace cairn::slam::internal {

/// The choice of every measurement (index into its candidates, −1 = none).
std::vector<int> chooseJointlyCompatible(const EkfState &state, const std::vector<std::vector<Candidate>> &candidates,
                                         double probability);

}  // namespace cairn::slam::internal
