#pragma once
// A whole local map moved into another frame by T = (x, y, θ), the pose of the map's frame
// B in frame A, with T's 3×3 covariance added to every feature through its Jacobian (the
// features stay independent of each other: the snapshot keeps no cross-covariances).

#include "slam/slam_snapshot.h"

#include <Eigen/Core>

namespace cairn::globalmap {

/// A feature's parameters in frame A and their Jacobians wrt the parameters in B and wrt T.
template <int N>
struct Moved {
  Eigen::Matrix<double, N, 1> params;
  Eigen::Matrix<double, N, N> wrtFeature;
  Eigen::Matrix<double, N, 3> wrtTransform;
  bool flipped = false;  ///< ρ came out negative and the normal was turned round
};

/// Line (ρ, α): α' = α + θ, ρ' = ρ + x cos α' + y sin α', kept at ρ' ≥ 0.
Moved<2> moveLine(const Eigen::Vector3d &T, const Eigen::Vector2d &line);
/// Point p' = R p + t.
Moved<2> movePoint(const Eigen::Vector3d &T, const Eigen::Vector2d &point);
/// Plane (ρ, θ, φ) rotated about z: θ' = θ + θ_T, φ' = φ, ρ' = ρ + sin φ (x cos θ' + y sin θ').
Moved<3> movePlane(const Eigen::Vector3d &T, const Eigen::Vector3d &plane);
/// Pose p' = T ⊕ p.
Moved<3> movePose(const Eigen::Vector3d &T, const Eigen::Vector3d &pose);

/// J_f C J_fᵀ + J_T Σ_T J_Tᵀ.
template <int N>
Eigen::Matrix<double, N, N> movedCovariance(const Moved<N> &m, const Eigen::Matrix<double, N, N> &featureCov,
                                            const Eigen::Matrix3d &transformCov) {
  return m.wrtFeature * featureCov * m.wrtFeature.transpose() + m.wrtTransform * transformCov * m.wrtTransform.transpose();
}

/// Every line, point, plane and robot of `map` (given in frame B) in frame A; ids, signatures
/// and counts are kept. Segments and plane boundaries move rigidly.
slam::SlamSnapshot transformSnapshot(const slam::SlamSnapshot &map, const Eigen::Vector3d &T,
                                     const Eigen::Matrix3d &transformCov = Eigen::Matrix3d::Zero());

/// Composition of two uncertain transforms, a ⊕ b, with the first-order covariance of the
/// result (a and b independent).
void composeUncertain(const Eigen::Vector3d &a, const Eigen::Matrix3d &covA, const Eigen::Vector3d &b,
                      const Eigen::Matrix3d &covB, Eigen::Vector3d &out, Eigen::Matrix3d &outCov);

/// The difference of two lines (ρ, α) − (ρ_r, α_r) in the representation of the second: a
/// line through the origin can come out with the opposite normal, (−ρ, α + π).
struct LineResidual {
  Eigen::Vector2d r = Eigen::Vector2d::Zero();
  Eigen::Matrix2d sign = Eigen::Matrix2d::Identity();  ///< applied to the first line's Jacobian rows
};
LineResidual lineResidual(const Eigen::Vector2d &line, const Eigen::Vector2d &ref);

/// Overlap length of `segment` and `ref` once both are projected on ref's line (negative: the
/// gap between them).
double overlapAlong(const slam::LineSegment &ref, const slam::LineSegment &segment);

/// Counts of what `sanitise` removed.
struct SanitiseCounts {
  int lines = 0;
  int points = 0;
  int planes = 0;
  int robots = 0;
  int total() const { return lines + points + planes + robots; }
};

/// `map` without features whose numbers cannot be used: a non-finite parameter or
/// covariance, a covariance that is not positive definite, a line with a zero-length or
/// non-finite segment. A map from the network or a file can carry any of these, and one NaN
/// would spread through every sum it enters.
slam::SlamSnapshot sanitise(const slam::SlamSnapshot &map, SanitiseCounts *removed = nullptr);

}  // namespace cairn::globalmap
