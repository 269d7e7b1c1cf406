#pragma once
// Mean and covariance of the joint SLAM state with the linear-algebra kernels that need to
// know how P is stored. Only the lower triangle of P is kept up to date: every kernel reads
// the upper half through symmetry, which halves the work of an update.

#include "slam/linearised_observation.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace cairn::slam {

/// How the covariance is corrected after a measurement. Both keep P exactly symmetric.
enum class CovarianceUpdateForm {
  Cholesky,  ///< P −= W Wᵀ with W = P Hᵀ L⁻ᵀ, S = L Lᵀ: one rank-m update, fastest
  Joseph,    ///< (I−KH) P (I−KH)ᵀ + K R Kᵀ expanded with the sparse H: robust to errors in K
};

struct UpdateResult {
  bool ok = false;             ///< false: S was not positive definite, nothing was changed
  std::string error;           ///< why the update was refused
  double mahalanobis2 = 0.0;   ///< νᵀ S⁻¹ ν of the stacked measurement
  double maxCorrection = 0.0;  ///< ‖K ν‖∞, used to decide when search indices are stale
};

class EkfState {
 public:
  int size() const { return size_; }
  const Eigen::VectorXd &mean() const { return mean_; }
  Eigen::VectorXd &mean() { return mean_; }

  /// Pre-allocates room for a state of `capacity` entries (avoids regrowth copies).
  void reserve(int capacity);

  /// Appends a block with the given mean and covariance, uncorrelated with the rest.
  /// Returns the offset of the new block.
  int appendUncorrelated(const Eigen::VectorXd &value, const Eigen::MatrixXd &covariance);

  /// Appends a feature computed by an inverse model g(robot, z) (SPEC §7 augmentation):
  /// P_ff = G_r P_rr G_rᵀ + G_z R G_zᵀ, P_fx = G_r P_r·. Returns the offset.
  int appendFromObservation(const Eigen::VectorXd &value, int robotOffset, const Eigen::MatrixXd &Gr,
                            const Eigen::MatrixXd &GzRGzT);

  /// Removes the block [offset, offset + dim) from mean and covariance (O(n²)).
  void removeBlock(int offset, int dim);

  /// Prediction of one 3-entry block: P_ii ← F P_ii Fᵀ + Q, P_ij ← F P_ij. O(n).
  void transformBlock(int offset, const Eigen::Matrix3d &F, const Eigen::Matrix3d &Q);

  /// Negates one state entry and its row and column of P (a reparametrisation such as
  /// flipping a line's normal). O(n).
  void negateEntry(int index);

  /// Adds a symmetric positive semi-definite matrix to one diagonal block.
  void addToDiagonalBlock(int offset, const Eigen::MatrixXd &Q);

  /// Applies a stack of measurements in one pass over P. Angles of the block `angleIndices`
  /// (state indices) are normalised after the mean correction.
  UpdateResult update(const std::vector<LinearisedObservation> &observations, CovarianceUpdateForm form,
                      const std::vector<int> &angleIndices);

  /// Innovation covariance S = H P Hᵀ + R of a stack of measurements (no state change).
  Eigen::MatrixXd innovationCovariance(const std::vector<LinearisedObservation> &observations) const;

  double covariance(int i, int j) const { return i >= j ? P_(i, j) : P_(j, i); }
  /// Full rows × cols block of P starting at (row, col), read through symmetry.
  Eigen::MatrixXd covarianceBlock(int row, int rows, int col, int cols) const;
  /// Columns [offset, offset + dim) of P over all n rows.
  Eigen::MatrixXd covarianceColumns(int offset, int dim) const;
  /// The whole covariance as a dense symmetric matrix (tests, snapshots of small maps).
  Eigen::MatrixXd fullCovariance() const;

 private:
  void ensureCapacity(int needed);

  int size_ = 0;
  Eigen::VectorXd mean_;
  Eigen::MatrixXd P_;  ///< capacity × capacity; lower triangle of the top-left size_ block is valid
};

}  // namespace cairn::slam
