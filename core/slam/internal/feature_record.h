#pragma once
// The filter's bookkeeping next to the state vector: what each block of EkfState is (a
// robot or a feature), and the tentative features waiting for validation.

#include "slam/feature_kind.h"
#include "slam/line_segment.h"

#include <Eigen/Core>

#include <vector>

namespace cairn::slam::internal {

struct FeatureRecord {
  int id = 0;
  FeatureKind kind = FeatureKind::Point;
  int offset = 0;
  int signature = -1;
  int observations = 0;
  LineSegment segment;                    ///< lines only, global frame
  std::vector<Eigen::Vector3d> boundary;  ///< planes only: convex polygon on the plane, global frame
};

struct RobotRecord {
  int id = 0;
  int offset = 0;
  int rejectedInARow = 0;
  double lastAccepted = 0.0;
  double firstRejected = 0.0;
};

struct TentativeFeature {
  FeatureKind kind = FeatureKind::Point;
  Eigen::VectorXd params;
  int observations = 0;
  double lastSeen = 0.0;
  LineSegment segment;
  std::vector<Eigen::Vector3d> boundary;
};

}  // namespace cairn::slam::internal
