#pragma once
// A plain copy of what the filter knows, for drawing and reports: no pointers into the
// filter, so the UI can hold it on another thread while the filter runs on.

#include "slam/line_segment.h"

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace cairn::slam {

struct SlamStatistics {
  long predictions = 0;
  long updates = 0;  ///< calls of the covariance update (each one P pass)
  long measurementsUsed = 0;
  long featuresAugmented = 0;
  long tentativesDropped = 0;
  long duplicatesMerged = 0;
  long recoveries = 0;
  long failedUpdates = 0;
  long consistencyFailures = 0;
  long candidatesConsidered = 0;         ///< map features a measurement was compared with (KD-tree hits)
  long indexRebuilds = 0;                ///< KD-tree rebuilds (new features or accumulated corrections)
  long observeCalls = 0;                 ///< observe* calls that reached association
  double associationSeconds = 0.0;       ///< [s] thread CPU time in association (candidates, gates, pairing)
  double updateSeconds = 0.0;            ///< [s] in the covariance update of matched measurements
  double observeSeconds = 0.0;           ///< [s] whole observe* calls (also tentatives and augmentation)
  std::map<std::string, long> rejected;  ///< reason → count
  std::string lastError;                 ///< last failed update or consistency check
};

struct SlamSnapshot {
  struct Robot {
    int id = 0;
    Eigen::Vector3d pose = Eigen::Vector3d::Zero();
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  };
  struct Point {
    int id = 0;
    int signature = -1;
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    int observations = 0;
  };
  struct Line {
    int id = 0;
    Eigen::Vector2d params = Eigen::Vector2d::Zero();  ///< (ρ, α)
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    LineSegment segment;
    int observations = 0;
  };
  struct Plane {
    int id = 0;
    Eigen::Vector3d params = Eigen::Vector3d::Zero();  ///< (ρ, θ, φ)
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    int observations = 0;
    /// Convex polygon on the plane (global frame, counter-clockwise around the normal);
    /// empty when the plane was added without an extent.
    std::vector<Eigen::Vector3d> boundary;
  };
  /// A robot-to-robot observation the filter used (issue 18): who saw whom, and when.
  struct RobotSighting {
    int observer = 0;
    int target = 0;
    double time = 0.0;
  };
  double time = 0.0;
  std::vector<Robot> robots;
  /// The sightings used within EkfSlam::kRecentSightingSeconds before `time` (the 3D view
  /// draws each as a line between the two robots).
  std::vector<RobotSighting> robotSightings;
  std::vector<Point> points;
  std::vector<Line> lines;
  std::vector<Plane> planes;
  int tentativeFeatures = 0;
  SlamStatistics statistics;
};

}  // namespace cairn::slam
