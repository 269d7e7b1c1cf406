#pragma once
// What every association strategy works on: the candidate pairings of one scan's
// measurements with map features, and the choice made among them. The strategies are
// known_ids_association.h, nearest_neighbour_association.h and jcbb_association.h, with
// ambiguity.h between candidate search and choice.

#include "slam/ekf_slam_options.h"
#include "slam/ekf_state.h"
#include "slam/internal/feature_record.h"
#include "slam/internal/gating.h"
#include "slam/linearised_observation.h"
#include "slam/slam_snapshot.h"

#include <Eigen/Core>

#include <algorithm>
#include <vector>

namespace cairn::slam::internal {

struct Candidate {
  int featureId = 0;
  double d2 = kInfinity;
  LinearisedObservation obs;
};

/// The χ² quantiles of one scan's measurement dimension.
struct Gates {
  double gate;     ///< AssociationOptions::gateProbability: a pairing
  double newGate;  ///< AssociationOptions::newFeatureProbability: beyond it of every feature, new
};

/// One scan's association, measurement by measurement (index i of the valid measurements).
struct ScanAssociation {
  std::vector<std::vector<Candidate>> candidates;  ///< pairings inside the gate, best first
  std::vector<int> choice;                         ///< index into candidates[i], −1 = unmatched
  std::vector<double> minD2;                       ///< smallest χ² distance to any feature compared
  std::vector<bool> near;                          ///< a mapped feature was close (counts towards "lost")
  std::vector<bool> unseenSignature;               ///< known IDs: no feature has this signature yet
  std::vector<bool> inconsistent;                  ///< dropped by the joint consistency test
  std::vector<bool> ambiguous;                     ///< fits features apart about equally well

  size_t size() const { return candidates.size(); }
  /// Fresh candidate lists for `m` measurements (choice, ambiguity and consistency are reset
  /// by the steps that fill them).
  void resetCandidates(size_t m) {
    candidates.assign(m, {});
    minD2.assign(m, kInfinity);
    near.assign(m, false);
    unseenSignature.assign(m, false);
  }
  void sortCandidates() {
    for (auto &c : candidates) std::sort(c.begin(), c.end(), [](const auto &a, const auto &b) { return a.d2 < b.d2; });
  }
  bool anyMatch() const {
    return std::any_of(choice.begin(), choice.end(), [](int c) { return c >= 0; });
  }
};

/// What a candidate search reads and counts.
struct SearchContext {
  const EkfState &state;
  SlamStatistics &stats;
  const AssociationOptions &options;
  double gate;           ///< χ² gate of one measurement
  bool keepOutsideGate;  ///< known IDs without gating: every compared pairing is a candidate
};

/// Compares measurement `i` with feature `f`; a pairing inside the gate becomes a candidate.
/// Returns false when the feature cannot be the one seen (segments or boundaries apart).
template <class Traits>
bool considerFeature(const SearchContext &ctx, const Traits &traits, const FeatureRecord &f,
                     const typename Traits::Observation &o, const Eigen::Vector3d &pose, int robotOffset, size_t i,
                     ScanAssociation &a) {
  ++ctx.stats.candidatesConsidered;
  const Eigen::VectorXd params = ctx.state.mean().segment(f.offset, Traits::dim);
  if (!traits.extentCompatible(f, params, o, pose, ctx.options.segmentOverlapTolerance)) return false;
  Candidate c;
  c.featureId = f.id;
  c.obs = traits.linearise(pose, robotOffset, params, f.offset, o);
  c.d2 = mahalanobis2(ctx.state, c.obs);
  a.minD2[i] = std::min(a.minD2[i], c.d2);
  if (c.d2 < ctx.gate || ctx.keepOutsideGate) a.candidates[i].push_back(std::move(c));
  return true;
}

}  // namespace cairn::slam::internal
