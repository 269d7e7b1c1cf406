#include "slam/internal/ambiguity.h"

namespace cairn::slam::internal {

namespace {

bool fitsFeaturesApart(FeatureMap &map, const AssociationOptions &ao, const std::vector<Candidate> &c) {
  const auto &best = map.byId(c.front().featureId);
  double eb[4] = {0, 0, 0, 0};
  map.embed(best, eb);
  for (size_t k = 1; k < c.size() && c[k].d2 - c.front().d2 < ao.ambiguityMargin; ++k) {
    const auto &f = map.byId(c[k].featureId);
    double e[4] = {0, 0, 0, 0};
    map.embed(f, e);
    double d2 = 0.0;
    for (int j = 0; j < 4; ++j) d2 += (e[j] - eb[j]) * (e[j] - eb[j]);
    if (d2 > ao.ambiguityDistance * ao.ambiguityDistance) return true;
  }
  return false;
}

}  // namespace

void dropAmbiguous(FeatureMap &map, const AssociationOptions &options, ScanAssociation &a) {
  for (size_t i = 0; i < a.size(); ++i) {
    if (a.candidates[i].size() < 2) continue;
    if (fitsFeaturesApart(map, options, a.candidates[i])) a.ambiguous[i] = true;
    if (a.ambiguous[i]) {
      a.candidates[i].clear();
      a.near[i] = false;  // not lost: it fits too much, not too little
    }
  }
}

}  // namespace cairn::slam::internal
