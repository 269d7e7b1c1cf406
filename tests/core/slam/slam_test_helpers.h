#pragma once
// Shared helpers for the SLAM tests: central-difference Jacobians (angles of the output
// wrapped so a jump across ±π does not show up as a huge derivative) and random SPD matrices.

#include "slam/angle.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <functional>
#include <random>
#include <vector>

namespace cairn::slam::test {

/// ∂f/∂x by central differences; outputs listed in angleRows are wrapped before dividing.
inline Eigen::MatrixXd numericJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd &)> &f, const Eigen::VectorXd &x,
                                       const std::vector<int> &angleRows = {}, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (int j = 0; j < x.size(); ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    Eigen::VectorXd d = f(xp) - f(xm);
    for (const int r : angleRows) d(r) = normaliseAngle(d(r));
    J.col(j) = d / (2 * h);
  }
  return J;
}

inline Eigen::MatrixXd randomSpd(int n, std::mt19937 &rng, double scale = 1.0) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd A(n, n + 3);
  for (int i = 0; i < A.rows(); ++i)
    for (int j = 0; j < A.cols(); ++j) A(i, j) = g(rng);
  return scale * (A * A.transpose() / (n + 3) + 0.05 * Eigen::MatrixXd::Identity(n, n));
}

inline double minEigenvalue(const Eigen::MatrixXd &P) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P, Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

}  // namespace cairn::slam::test
