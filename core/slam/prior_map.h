#pragma once
// Localization against a fixed line map (issue 7, SPEC §6: "the SLAM core can load such a
// file as a prior map and localize a robot against it"): the map's walls are known
// landmarks, the robot poses are estimated. Each observed line is paired with the prior
// line of smallest Mahalanobis distance inside the χ² gate whose extent overlaps it, and the
// robot pose is corrected through EkfSlam::applyLinearised with H on the robot block only.
//
// Why the prior lines stay out of the filter's state (instead of features with zero
// covariance and zero process noise): a zero block makes P singular, which the Cholesky
// form of the update and the consistency check (positive diagonal) refuse, and the filter's
// duplicate fusion and association would still touch such features. Outside the state,
// the update is the ordinary EKF localization update: the lines cannot move, no
// correlation with them is built, and P keeps its meaning. The map's own error (a plan is
// not the building) enters as a floor on R (mapRhoSigma, mapAlphaSigma), so the pose
// covariance stays consistent instead of collapsing.
//
// Observations that match no prior line are left out (the map is fixed); the caller may
// give them to EkfSlam::observeLines to map what the plan lacks. Not thread-safe: the
// thread that owns the filter calls localize().

#include "slam/ekf_slam.h"
#include "slam/line_segment.h"
#include "slam/slam_observations.h"

#include <Eigen/Core>

#include <vector>

namespace cairn::slam {

/// One wall of the prior map in the filter's global frame.
struct PriorLine {
  Eigen::Vector2d line = Eigen::Vector2d::Zero();  ///< (ρ, α), ρ ≥ 0, α ∈ (−π, π]
  LineSegment segment;                             ///< its extent, global frame
};

struct PriorMapOptions {
  double gateProbability = 0.95;  ///< χ² gate of a pairing, 2 dof
  double overlapTolerance = 0.3;  ///< [m] the observed extent may fall this far outside the wall's
  double mapRhoSigma = 0.02;      ///< [m] error of the map's ρ (plan and extraction), added to R
  double mapAlphaSigma = 0.01;    ///< [rad] error of the map's α
};

/// What one call of localize() did.
struct PriorMapOutcome {
  int matched = 0;    ///< observations paired with a prior line and used
  int unmatched = 0;  ///< no prior line inside the gate with an overlapping extent
  bool updated = false;
  std::string error;  ///< the filter refused the update (S not positive definite) or the robot is unknown
};

class PriorMap {
 public:
  PriorMap() = default;
  explicit PriorMap(std::vector<PriorLine> lines, PriorMapOptions options = {});

  const std::vector<PriorLine> &lines() const { return lines_; }
  const PriorMapOptions &options() const { return options_; }
  PriorMapOptions &options() { return options_; }
  bool empty() const { return lines_.empty(); }

  /// The same walls in a frame whose origin lies at −shift of this one (every point moves
  /// by +shift): ρ grows by shift·n, the extents move along.
  PriorMap translated(const Eigen::Vector2d &shift) const;

  /// Pairs the robot's line observations (robot frame) with the prior lines and corrects
  /// the robot's pose (and, through P, what is correlated with it) in one update.
  PriorMapOutcome localize(EkfSlam &slam, int robotId, const std::vector<LineObservation> &observations) const;

  /// The prior line for one observation from `pose` with covariance `poseCovariance`, or −1;
  /// `mahalanobis2` gets the pairing's νᵀ S⁻¹ ν.
  int associate(const Eigen::Vector3d &pose, const Eigen::Matrix3d &poseCovariance, const LineObservation &observation,
                double *mahalanobis2 = nullptr) const;

 private:
  std::vector<PriorLine> lines_;
  PriorMapOptions options_;
};

}  // namespace cairn::slam
