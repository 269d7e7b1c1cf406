#include "slam/internal/nearest_neighbour_association.h"

#include "slam/chi_square.h"
#include "slam/internal/gating.h"

namespace cairn::slam::internal {

std::vector<int> chooseNearestNeighbours(const std::vector<std::vector<Candidate>> &candidates) {
  struct Pair {
    size_t i;
    int c;
    double d2;
  };
  const size_t M = candidates.size();
  std::vector<int> choice(M, -1);
  std::vector<Pair> pairs;
  for (size_t i = 0; i < M; ++i)
    for (size_t c = 0; c < candidates[i].size(); ++c) pairs.push_back({i, static_cast<int>(c), candidates[i][c].d2});
  std::sort(pairs.begin(), pairs.end(), [](const auto &a, const auto &b) { return a.d2 < b.d2; });
  std::vector<int> usedFeatures;
  for (const auto &p : pairs) {
    const int fid = candidates[p.i][static_cast<size_t>(p.c)].featureId;
    if (choice[p.i] >= 0 || std::find(usedFeatures.begin(), usedFeatures.end(), fid) != usedFeatures.end()) continue;
    choice[p.i] = p.c;
    usedFeatures.push_back(fid);
  }
  return choice;
}

namespace {

// Joint distance of the chosen pairings without measurement `skip` (none when skip ≥ M).
double jointDistanceWithout(const EkfState &state, const ScanAssociation &a, const std::vector<size_t> &chosen, size_t skip,
                            int &dof) {
  std::vector<LinearisedObservation> st;
  dof = 0;
  for (const size_t i : chosen)
    if (i != skip) {
      st.push_back(a.candidates[i][static_cast<size_t>(a.choice[i])].obs);
      dof += st.back().dimension();
    }
  return jointMahalanobis2(state, st);
}

}  // namespace

void dropJointlyInconsistent(const EkfState &state, double gateProbability, ScanAssociation &a, SlamStatistics &stats) {
  const size_t M = a.size();
  for (;;) {
    std::vector<size_t> chosen;
    for (size_t i = 0; i < M; ++i)
      if (a.choice[i] >= 0) chosen.push_back(i);
    if (chosen.size() < 2) break;
    int dof = 0;
    const double all = jointDistanceWithout(state, a, chosen, M, dof);
    if (all < chiSquareQuantile(dof, gateProbability)) break;
    size_t worst = chosen.front();
    double bestRest = kInfinity;
    for (const size_t i : chosen) {
      int d = 0;
      const double rest = jointDistanceWithout(state, a, chosen, i, d);
      if (rest < bestRest) {
        bestRest = rest;
        worst = i;
      }
    }
    a.choice[worst] = -1;
    a.inconsistent[worst] = true;
    stats.rejected["jointly inconsistent with the scan"] += 1;
  }
}

}  // namespace cairn::slam::internal
