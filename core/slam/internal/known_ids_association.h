#pragma once
// Association by known IDs: a measurement carries the signature of the feature it saw
// (MRCLAM barcodes). The one candidate is that feature, still checked against the χ² gate
// unless EkfSlamOptions::gateKnownIds is off; an unseen signature is a new feature.

#include "slam/internal/association.h"
#include "slam/internal/feature_map.h"

#include <Eigen/Core>

#include <vector>

namespace cairn::slam::internal {

template <class Traits>
void searchKnownIds(const SearchContext &ctx, FeatureMap &map, const Traits &traits,
                    const std::vector<typename Traits::Observation> &obs, const Eigen::Vector3d &pose, int robotOffset,
                    ScanAssociation &a) {
  for (size_t i = 0; i < obs.size(); ++i) {
    const FeatureRecord *f = map.bySignature(Traits::signature(obs[i]));
    if (!f) {
      a.unseenSignature[i] = true;
      continue;
    }
    a.near[i] = true;
    considerFeature(ctx, traits, *f, obs[i], pose, robotOffset, i, a);
  }
}

}  // namespace cairn::slam::internal
