#include "slam/internal/jcbb_association.h"

#include "slam/chi_square.h"
#include "slam/internal/gating.h"

namespace cairn::slam::internal {

namespace {

// Joint compatibility branch and bound (Neira & Tardós 2001): the largest set of pairings
// that is jointly inside the χ² gate; ties go to the smaller joint distance.
class JointCompatibility {
 public:
  JointCompatibility(const EkfState &state, const std::vector<std::vector<Candidate>> &candidates, double probability)
      : state_(state),
        candidates_(candidates),
        probability_(probability),
        current_(candidates.size(), -1),
        best_(candidates.size(), -1) {}

  std::vector<int> solve() {
    recurse(0, 0);
    return best_;
  }

 private:
  void recurse(size_t i, int pairs) {
    if (i == candidates_.size()) {
      const double d2 = pairs > 0 ? jointDistance() : 0.0;
      if (pairs > bestPairs_ || (pairs == bestPairs_ && d2 < bestD2_)) {
        bestPairs_ = pairs;
        bestD2_ = d2;
        best_ = current_;
      }
      return;
    }
    for (size_t c = 0; c < candidates_[i].size(); ++c) {
      const int fid = candidates_[i][c].featureId;
      bool used = false;
      for (size_t k = 0; k < i; ++k)
        used = used || (current_[k] >= 0 && candidates_[k][static_cast<size_t>(current_[k])].featureId == fid);
      if (used) continue;
      current_[i] = static_cast<int>(c);
      if (jointlyCompatible()) recurse(i + 1, pairs + 1);
      current_[i] = -1;
    }
    const int remaining = static_cast<int>(candidates_.size() - i - 1);
    if (pairs + remaining >= bestPairs_) recurse(i + 1, pairs);
  }

  std::vector<LinearisedObservation> stack(int &dof) const {
    std::vector<LinearisedObservation> s;
    dof = 0;
    for (size_t k = 0; k < current_.size(); ++k)
      if (current_[k] >= 0) {
        s.push_back(candidates_[k][static_cast<size_t>(current_[k])].obs);
        dof += s.back().dimension();
      }
    return s;
  }
  double jointDistance() const {
    int dof = 0;
    return jointMahalanobis2(state_, stack(dof));
  }
  bool jointlyCompatible() const {
    int dof = 0;
    const auto s = stack(dof);
    return jointMahalanobis2(state_, s) < chiSquareQuantile(dof, probability_);
  }

  const EkfState &state_;
  const std::vector<std::vector<Candidate>> &candidates_;
  double probability_;
  std::vector<int> current_;
  std::vector<int> best_;
  int bestPairs_ = -1;
  double bestD2_ = kInfinity;
};

}  // namespace

std::vector<int> chooseJointlyCompatible(const EkfState &state, const std::vector<std::vector<Candidate>> &candidates,
                                         double probability) {
  return JointCompatibility(state, candidates, probability).solve();
}

}  // namespace cairn::slam::internal
