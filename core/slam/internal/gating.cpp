#include "slam/internal/gating.h"

#include <Eigen/Cholesky>

#include <ctime>

namespace cairn::slam::internal {

double threadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double mahalanobis2(const EkfState &state, const LinearisedObservation &obs) {
  const Eigen::MatrixXd S = state.innovationCovariance({obs});
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return kInfinity;
  return llt.matrixL().solve(obs.innovation).squaredNorm();
}

double jointMahalanobis2(const EkfState &state, const std::vector<LinearisedObservation> &stack) {
  const Eigen::MatrixXd S = state.innovationCovariance(stack);
  Eigen::VectorXd nu(S.rows());
  int row = 0;
  for (const auto &o : stack) {
    nu.segment(row, o.dimension()) = o.innovation;
    row += o.dimension();
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return kInfinity;
  return llt.matrixL().solve(nu).squaredNorm();
}

}  // namespace cairn::slam::internal
