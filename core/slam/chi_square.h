#pragma once
// χ² quantiles for the Mahalanobis gates: exact for 1 and 2 degrees of freedom,
// Wilson–Hilferty beyond (within 1 % of the tables from 3 dof on, enough for a gate).

namespace cairn::slam {

/// Quantile of the standard normal distribution (Acklam's rational approximation).
double normalQuantile(double probability);
/// x such that P(χ²_dof ≤ x) = probability; e.g. (2, 0.95) → 5.99, (3, 0.95) → 7.81.
double chiSquareQuantile(int dof, double probability);

}  // namespace cairn::slam
