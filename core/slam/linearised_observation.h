#pragma once
// The interface between an observation model and the filter skeleton: a model linearises
// h(X) at the current estimate and hands the filter the innovation and the few non-zero
// Jacobian blocks; the filter never sees the model itself.

#include <Eigen/Core>

#include <array>

namespace cairn::slam {

/// One non-zero column block of H: columns [offset, offset + H.cols()) of the state.
struct JacobianBlock {
  int offset = -1;    ///< first state index of the block (a robot or a feature)
  Eigen::MatrixXd H;  ///< m × dim Jacobian of the measurement with respect to the block
};

/// A measurement linearised at the current estimate. H touches at most two blocks:
/// the observing robot and a feature (or a second robot).
struct LinearisedObservation {
  Eigen::VectorXd innovation;           ///< ν = z − h(X), angles normalised
  Eigen::MatrixXd noise;                ///< R, m × m
  std::array<JacobianBlock, 2> blocks;  ///< the non-zero blocks of H
  int blockCount = 0;                   ///< how many entries of blocks are used

  int dimension() const { return static_cast<int>(innovation.size()); }
};

}  // namespace cairn::slam
