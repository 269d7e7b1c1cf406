#pragma once
// Observation of a global line (ρ, α) from a robot (SPEC §7 Line observation):
// α_L = α − θ, ρ_L = ρ − (x cos α + y sin α); if ρ_L < 0 it is negated and π added to α_L
// (the ρ row of the Jacobians is negated with it). The inverse keeps global ρ ≥ 0 the same way.

#include <Eigen/Core>

namespace cairn::slam {

class LineModel {
 public:
  static constexpr int MeasurementDim = 2;
  static constexpr int FeatureDim = 2;
  using Measurement = Eigen::Vector2d;  ///< (ρ_L, α_L) in the robot frame
  using Feature = Eigen::Vector2d;      ///< (ρ, α) in the global frame

  struct Prediction {
    Measurement z;
    Eigen::Matrix<double, 2, 3> Hr;
    Eigen::Matrix2d Hf;
    bool flipped = false;  ///< the normalisation rule negated ρ_L
  };
  struct Inverse {
    Feature feature;
    Eigen::Matrix<double, 2, 3> Gr;
    Eigen::Matrix2d Gz;
  };

  static Prediction predict(const Eigen::Vector3d &robot, const Feature &line);
  static Inverse inverse(const Eigen::Vector3d &robot, const Measurement &z);
  static Measurement residual(const Measurement &z, const Measurement &predicted);
  /// Brings any (ρ, α) to ρ ≥ 0, α ∈ (−π, π].
  static Feature normalise(const Feature &line);
};

}  // namespace cairn::slam
