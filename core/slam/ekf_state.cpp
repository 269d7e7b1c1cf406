#include "slam/ekf_state.h"

#include "slam/angle.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace cairn::slam {

namespace {

// The distinct state blocks a stack of measurements touches, packed side by side so that
// H becomes a small dense m × c matrix (c = a few robot and feature columns).
struct CompactStack {
  struct Block {
    int offset = 0;
    int dim = 0;
    int compactStart = 0;
  };
  std::vector<Block> blocks;
  Eigen::MatrixXd H;   // m × c
  Eigen::VectorXd nu;  // m
  Eigen::MatrixXd R;   // m × m
  int columns = 0;
};

CompactStack stack(const std::vector<LinearisedObservation> &observations) {
  CompactStack s;
  int m = 0;
  for (const auto &obs : observations) {
    m += obs.dimension();
    for (int b = 0; b < obs.blockCount; ++b) {
      const auto &jb = obs.blocks[static_cast<size_t>(b)];
      const bool known = std::any_of(s.blocks.begin(), s.blocks.end(), [&](const auto &x) { return x.offset == jb.offset; });
      if (!known) {
        s.blocks.push_back({jb.offset, static_cast<int>(jb.H.cols()), s.columns});
        s.columns += static_cast<int>(jb.H.cols());
      }
    }
  }
  s.H = Eigen::MatrixXd::Zero(m, s.columns);
  s.nu.resize(m);
  s.R = Eigen::MatrixXd::Zero(m, m);
  int row = 0;
  for (const auto &obs : observations) {
    const int mk = obs.dimension();
    s.nu.segment(row, mk) = obs.innovation;
    s.R.block(row, row, mk, mk) = obs.noise;
    for (int b = 0; b < obs.blockCount; ++b) {
      const auto &jb = obs.blocks[static_cast<size_t>(b)];
      const auto it = std::find_if(s.blocks.begin(), s.blocks.end(), [&](const auto &x) { return x.offset == jb.offset; });
      s.H.block(row, it->compactStart, mk, it->dim) += jb.H;
    }
    row += mk;
  }
  return s;
}

}  // namespace

void EkfState::reserve(int capacity) { ensureCapacity(capacity); }

void EkfState::ensureCapacity(int needed) {
  if (needed <= P_.rows()) return;
  const int capacity = std::max<int>(needed, static_cast<int>(P_.rows()) * 3 / 2 + 16);
  Eigen::MatrixXd grown(capacity, capacity);
  grown.topLeftCorner(size_, size_).triangularView<Eigen::Lower>() = P_.topLeftCorner(size_, size_);
  P_.swap(grown);
}

int EkfState::appendUncorrelated(const Eigen::VectorXd &value, const Eigen::MatrixXd &covariance) {
  const int n = size_;
  const int d = static_cast<int>(value.size());
  ensureCapacity(n + d);
  P_.block(n, 0, d, n).setZero();
  P_.block(n, n, d, d) = 0.5 * (covariance + covariance.transpose());
  mean_.conservativeResize(n + d);
  mean_.tail(d) = value;
  size_ = n + d;
  return n;
}

int EkfState::appendFromObservation(const Eigen::VectorXd &value, int robotOffset, const Eigen::MatrixXd &Gr,
                                    const Eigen::MatrixXd &GzRGzT) {
  const int n = size_;
  const int d = static_cast<int>(value.size());
  const Eigen::MatrixXd Pr = covarianceColumns(robotOffset, 3);  // n × 3
  const Eigen::Matrix3d Prr = Pr.middleRows(robotOffset, 3);
  ensureCapacity(n + d);
  P_.block(n, 0, d, n).noalias() = Gr * Pr.transpose();
  const Eigen::MatrixXd Pff = Gr * Prr * Gr.transpose() + GzRGzT;
  P_.block(n, n, d, d) = 0.5 * (Pff + Pff.transpose());
  mean_.conservativeResize(n + d);
  mean_.tail(d) = value;
  size_ = n + d;
  return n;
}

void EkfState::removeBlock(int offset, int dim) {
  const int n = size_;
  const int rest = n - offset - dim;
  if (rest > 0) {
    P_.block(offset, 0, rest, offset) = P_.block(offset + dim, 0, rest, offset).eval();
    P_.block(offset, offset, rest, rest) = P_.block(offset + dim, offset + dim, rest, rest).eval();
    mean_.segment(offset, rest) = mean_.tail(rest).eval();
  }
  mean_.conservativeResize(n - dim);
  size_ = n - dim;
}

void EkfState::transformBlock(int o, const Eigen::Matrix3d &F, const Eigen::Matrix3d &Q) {
  const int n = size_;
  // Blocks left of the robot are stored in its rows, blocks below it in its columns.
  if (o > 0) P_.block(o, 0, 3, o) = (F * P_.block(o, 0, 3, o)).eval();
  const int below = n - o - 3;
  if (below > 0) P_.block(o + 3, o, below, 3) = (P_.block(o + 3, o, below, 3) * F.transpose()).eval();
  const Eigen::Matrix3d Pii = P_.block(o, o, 3, 3).selfadjointView<Eigen::Lower>();
  const Eigen::Matrix3d updated = F * Pii * F.transpose() + Q;
  P_.block(o, o, 3, 3) = 0.5 * (updated + updated.transpose());
}

void EkfState::negateEntry(int i) {
  mean_(i) = -mean_(i);
  P_.block(i, 0, 1, i) *= -1.0;
  P_.block(i + 1, i, size_ - i - 1, 1) *= -1.0;
}

void EkfState::addToDiagonalBlock(int offset, const Eigen::MatrixXd &Q) {
  const int d = static_cast<int>(Q.rows());
  P_.block(offset, offset, d, d).triangularView<Eigen::Lower>() += Q;
}

Eigen::MatrixXd EkfState::covarianceBlock(int row, int rows, int col, int cols) const {
  Eigen::MatrixXd out(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) out(i, j) = covariance(row + i, col + j);
  return out;
}

Eigen::MatrixXd EkfState::covarianceColumns(int o, int dim) const {
  const int n = size_;
  Eigen::MatrixXd out(n, dim);
  // Rows above the block live in the block's rows (lower triangle), rows below in its columns.
  if (o > 0) out.topRows(o) = P_.block(o, 0, dim, o).transpose();
  out.middleRows(o, dim) = covarianceBlock(o, dim, o, dim);
  const int below = n - o - dim;
  if (below > 0) out.bottomRows(below) = P_.block(o + dim, o, below, dim);
  return out;
}

Eigen::MatrixXd EkfState::fullCovariance() const {
  Eigen::MatrixXd full = P_.topLeftCorner(size_, size_).selfadjointView<Eigen::Lower>();
  return full;
}

Eigen::MatrixXd EkfState::innovationCovariance(const std::vector<LinearisedObservation> &observations) const {
  const CompactStack s = stack(observations);
  Eigen::MatrixXd Pcc(s.columns, s.columns);
  for (const auto &a : s.blocks)
    for (const auto &b : s.blocks)
      Pcc.block(a.compactStart, b.compactStart, a.dim, b.dim) = covarianceBlock(a.offset, a.dim, b.offset, b.dim);
  Eigen::MatrixXd S = s.H * Pcc * s.H.transpose() + s.R;
  return 0.5 * (S + S.transpose());
}

UpdateResult EkfState::update(const std::vector<LinearisedObservation> &observations, CovarianceUpdateForm form,
                              const std::vector<int> &angleIndices) {
  UpdateResult result;
  if (observations.empty()) {
    result.ok = true;
    return result;
  }
  const int n = size_;
  const CompactStack s = stack(observations);
  const int m = static_cast<int>(s.nu.size());
  if (!s.nu.allFinite() || !s.H.allFinite() || !s.R.allFinite()) {
    result.error = "measurement or Jacobian is not finite";
    return result;
  }

  // P Hᵀ needs only the columns of P that H touches: O(n·m) instead of O(n²·m).
  Eigen::MatrixXd PC(n, s.columns);
  for (const auto &b : s.blocks) PC.middleCols(b.compactStart, b.dim) = covarianceColumns(b.offset, b.dim);
  const Eigen::MatrixXd PHt = PC * s.H.transpose();  // n × m
  Eigen::MatrixXd PHtC(s.columns, m);
  for (const auto &b : s.blocks) PHtC.middleRows(b.compactStart, b.dim) = PHt.middleRows(b.offset, b.dim);
  Eigen::MatrixXd S = s.H * PHtC + s.R;
  S = 0.5 * (S + S.transpose());

  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) {
    result.error = "innovation covariance is not positive definite";
    return result;
  }
  const Eigen::VectorXd y = llt.matrixL().solve(s.nu);
  result.mahalanobis2 = y.squaredNorm();

  auto Pn = P_.topLeftCorner(n, n);
  if (form == CovarianceUpdateForm::Cholesky) {
    // W = P Hᵀ L⁻ᵀ, so K ν = W L⁻¹ν and K S Kᵀ = W Wᵀ.
    const Eigen::MatrixXd W = llt.matrixL().solve(PHt.transpose()).transpose();
    const Eigen::VectorXd dx = W * y;
    if (!dx.allFinite()) {
      result.error = "state correction is not finite";
      return result;
    }
    mean_ += dx;
    result.maxCorrection = dx.lpNorm<Eigen::Infinity>();
    Pn.selfadjointView<Eigen::Lower>().rankUpdate(W, -1.0);
  } else {
    // Joseph: P − K H P − P Hᵀ Kᵀ + K (H P Hᵀ + R) Kᵀ, every term computed on the lower half.
    const Eigen::MatrixXd K = llt.solve(PHt.transpose()).transpose();  // n × m
    const Eigen::VectorXd dx = K * s.nu;
    if (!dx.allFinite()) {
      result.error = "state correction is not finite";
      return result;
    }
    mean_ += dx;
    result.maxCorrection = dx.lpNorm<Eigen::Infinity>();
    const Eigen::MatrixXd KS = K * S;
    Pn.triangularView<Eigen::Lower>() -= K * PHt.transpose();
    Pn.triangularView<Eigen::Lower>() -= PHt * K.transpose();
    Pn.triangularView<Eigen::Lower>() += KS * K.transpose();
  }
  for (const int i : angleIndices) mean_(i) = normaliseAngle(mean_(i));
  result.ok = true;
  return result;
}

}  // namespace cairn::slam
