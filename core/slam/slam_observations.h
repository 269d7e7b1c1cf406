#pragma once
// Measurement inputs of the filter, one struct per kind of sighting. Noise is per measurement
// because sensors report range-dependent accuracy.

#include "slam/line_segment.h"

#include <Eigen/Core>

#include <vector>

namespace cairn::slam {

struct PointObservation {
  Eigen::Vector2d z;      ///< (range [m], bearing [rad])
  Eigen::Matrix2d noise;  ///< R
  int signature = -1;     ///< landmark ID (barcode) when known, −1 otherwise
};

/// One robot seeing another. RangeBearing: z = (range, bearing), as MRCLAM's robots see
/// each other's markers. RelativePosition: z = (x, y) of the target in the observer's frame,
/// as a downward camera sees a ground robot (issue 18) — well defined right above the
/// target, where a bearing is not; with hasHeading also the target's heading minus the
/// observer's (a heading marker), of variance headingVariance.
struct RobotObservation {
  enum class Kind { RangeBearing, RelativePosition };
  int targetRobot = -1;  ///< ID of the robot that was seen
  Eigen::Vector2d z;
  Eigen::Matrix2d noise;
  Kind kind = Kind::RangeBearing;
  bool hasHeading = false;
  double heading = 0.0;  ///< rad
  double headingVariance = 0.0;
};

struct LineObservation {
  Eigen::Vector2d z;      ///< (ρ_L, α_L) in the robot frame
  Eigen::Matrix2d noise;  ///< covariance of the line fit
  LineSegment segment;    ///< end points in the robot frame
};

struct PlaneObservation {
  Eigen::Vector3d z;  ///< (ρ_L, θ_L, φ_L)
  Eigen::Matrix3d noise;
  /// Convex polygon of the inliers in the sensor frame (PlaneExtractor's boundary); empty
  /// = extent unknown, then only the χ² gate decides.
  std::vector<Eigen::Vector3d> boundary = {};
};

/// What happened to one batch of observations.
struct ObservationOutcome {
  int matched = 0;    ///< used in the update
  int augmented = 0;  ///< became new map features
  int tentative = 0;  ///< queued or counted towards the validation gate
  int rejected = 0;   ///< failed the χ² gate / ambiguous / unknown robot
  bool updateFailed = false;
  bool recovered = false;  ///< the observing robot's covariance was inflated
};

}  // namespace cairn::slam
