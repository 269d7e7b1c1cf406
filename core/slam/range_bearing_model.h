#pragma once
// Range-bearing observation of a point landmark (SPEC §7, [2.2.1]):
// r = √(Δx² + Δy²), b = atan2(Δy, Δx) − θ, with its inverse for augmentation.

#include <Eigen/Core>

#include <optional>

namespace cairn::slam {

class RangeBearingModel {
 public:
  static constexpr int MeasurementDim = 2;
  static constexpr int FeatureDim = 2;
  using Measurement = Eigen::Vector2d;  ///< (range, bearing)
  using Feature = Eigen::Vector2d;      ///< (x, y) in the global frame

  struct Prediction {
    Measurement z;
    Eigen::Matrix<double, 2, 3> Hr;  ///< ∂h/∂robot
    Eigen::Matrix2d Hf;              ///< ∂h/∂feature
  };
  struct Inverse {
    Feature feature;
    Eigen::Matrix<double, 2, 3> Gr;  ///< ∂g/∂robot
    Eigen::Matrix2d Gz;              ///< ∂g/∂z
  };

  static Prediction predict(const Eigen::Vector3d &robot, const Feature &point);
  static Inverse inverse(const Eigen::Vector3d &robot, const Measurement &z);
  /// z − ẑ with the bearing normalised.
  static Measurement residual(const Measurement &z, const Measurement &predicted);

  struct OnRobot {
    Measurement z;
    Eigen::Matrix2d noise;
  };
  /// A sighting by a sensor mounted at `mount` (x, y [m], yaw [rad] on the robot) as seen
  /// from the robot's origin: the same point (inverse at the mount, predict from the
  /// origin), its noise carried through ∂z'/∂z = Hf · Gz. Nothing when the point lies at
  /// the robot's origin, where it has no bearing.
  static std::optional<OnRobot> fromMount(const Eigen::Vector3d &mount, const Measurement &z, const Eigen::Matrix2d &noise);
};

}  // namespace cairn::slam
