#pragma once
// Observation of a global plane (ρ, θ, φ) — x cos θ sin φ + y sin θ sin φ + z cos φ = ρ —
// from a robot whose sensor sits at height z_r (SPEC §7 Plane). Like lines, a negative ρ_L
// is normalised by flipping the normal: ρ → −ρ, θ → θ + π, φ → π − φ.

#include <Eigen/Core>

namespace cairn::slam {

class PlaneModel {
 public:
  static constexpr int MeasurementDim = 3;
  static constexpr int FeatureDim = 3;
  using Measurement = Eigen::Vector3d;  ///< (ρ_L, θ_L, φ_L) in the robot frame
  using Feature = Eigen::Vector3d;      ///< (ρ, θ, φ) in the global frame

  struct Prediction {
    Measurement z;
    Eigen::Matrix3d Hr;
    Eigen::Matrix3d Hf;
    bool flipped = false;
  };
  struct Inverse {
    Feature feature;
    Eigen::Matrix3d Gr;
    Eigen::Matrix3d Gz;
  };

  explicit PlaneModel(double sensorHeight = 0.0) : sensorHeight_(sensorHeight) {}
  double sensorHeight() const { return sensorHeight_; }

  Prediction predict(const Eigen::Vector3d &robot, const Feature &plane) const;
  Inverse inverse(const Eigen::Vector3d &robot, const Measurement &z) const;
  static Measurement residual(const Measurement &z, const Measurement &predicted);

 private:
  double sensorHeight_;
};

}  // namespace cairn::slam
