#pragma once
// Association by nearest neighbour: candidates are the features the KD index finds around a
// measurement's inverse-model position; the best pairs are taken first, one measurement per
// feature. The joint consistency test then drops pairings that disagree with the rest of the
// scan (also applied after JCBB).

#include "slam/internal/association.h"
#include "slam/internal/feature_map.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cairn::slam::internal {

/// Candidates of every measurement from the KD index of Traits::kind (refreshed by the caller).
/// A failed match with a feature within lostSearchRadius marks the measurement `near`.
template <class Traits>
void searchFeatureIndex(const SearchContext &ctx, FeatureMap &map, const Traits &traits,
                        const std::vector<typename Traits::Observation> &obs, const Eigen::Vector3d &pose, int robotOffset,
                        double newGate, ScanAssociation &a) {
  const auto &ao = ctx.options;
  const FeatureIndex &index = map.index(Traits::kind);
  for (size_t i = 0; i < obs.size(); ++i) {
    const auto &o = obs[i];
    const InverseResult g = traits.inverse(pose, o);
    const Eigen::MatrixXd C = g.Gr * ctx.state.covarianceBlock(robotOffset, 3, robotOffset, 3) * g.Gr.transpose() + g.GzRGzT;
    double q[4] = {0, 0, 0, 0};
    Traits::embed(g.feature, q);
    const double radius = std::max(std::sqrt(newGate * (C.trace() + map.maxFeatureVariance(Traits::kind))), ao.lostSearchRadius) +
                          map.shiftSinceBuild(Traits::kind);
    for (const int fid : index.within(q, radius)) {
      const auto &f = map.byId(fid);
      double e[4] = {0, 0, 0, 0};
      map.embed(f, e);
      double dist2 = 0.0;
      for (int k = 0; k < index.dimension(); ++k) dist2 += (e[k] - q[k]) * (e[k] - q[k]);
      const bool close = dist2 < ao.lostSearchRadius * ao.lostSearchRadius;
      if (considerFeature(ctx, traits, f, o, pose, robotOffset, i, a) && close) a.near[i] = true;
    }
  }
}

/// Greedy nearest neighbour: best pairs first, one measurement per feature. Returns the choice
/// of every measurement (index into its candidates, −1 = none).
std::vector<int> chooseNearestNeighbours(const std::vector<std::vector<Candidate>> &candidates);

/// Scan consistency: pairings that each pass the gate can still disagree about where the robot
/// is (one wall taken for its neighbour). While the joint distance of the chosen set fails the
/// χ² test, drops the pairing whose removal lowers it most (marked `inconsistent`, counted as a
/// rejection in `stats`).
void dropJointlyInconsistent(const EkfState &state, double gateProbability, ScanAssociation &a, SlamStatistics &stats);

}  // namespace cairn::slam::internal
