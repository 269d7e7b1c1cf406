#pragma once
// Offline runner on UTIAS MRCLAM: all selected robots' odometry and measurements in time
// order through one cooperative filter (or one filter per robot with `alone`), initial
// poses from ground truth, and the error report of issue #4.

#include "slam/ekf_slam_options.h"
#include "slam/mrclam_dataset.h"
#include "eval/run_report.h"

#include <string>
#include <vector>

namespace cairn::eval {

/// Filter settings measured on MRCLAM dataset 6 (see docs/experiments/slam.md).
slam::EkfSlamOptions defaultMrclamFilterOptions();
struct MrclamOptions;
/// The filter settings a run of these options uses (its filter with its association).
slam::EkfSlamOptions mrclamFilterOptions(const MrclamOptions &options);

struct MrclamOptions {
  std::string dataDirectory;  ///< folder with RobotN_*.dat
  std::vector<int> robots = {1, 2, 3, 4, 5};
  slam::AssociationMethod association = slam::AssociationMethod::KnownIds;
  bool alone = false;          ///< one filter per robot, no robot sightings
  bool robotSightings = true;  ///< use robot-to-robot measurements
  double rangeSigma = 0.3;     ///< [m] MRCLAM ranges carry a range-dependent bias
  /// With unknown association a tighter gate keeps the 0.18 m landmark clusters apart
  /// better (measured: 0.3 fuses them and drags robots off).
  double rangeSigmaUnknownAssociation = 0.15;
  double rangeSigmaPerMetre = 0.0;  ///< range noise growing with distance
  double bearingSigma = 0.05;       ///< [rad]
  double robotRangeSigma = 0.2;     ///< sightings of robots (a wider, moving target)
  double robotBearingSigma = 0.06;
  double initialPoseSigma = 0.01;      ///< [m] and [rad] around the ground-truth start
  double trajectoryPeriod = 0.1;       ///< [s] sampling of the reported trajectory
  double rpeWindow = 1.0;              ///< [s]
  double duplicateCheckPeriod = 10.0;  ///< [s] periodic duplicate fusion (unknown association)
  double endTime = 0.0;                ///< [s after start] stop early when > 0 (tests)
  slam::EkfSlamOptions filter = defaultMrclamFilterOptions();
};

RunReport runMrclam(const MrclamOptions &options);
RunReport runMrclam(const slam::MrclamDataset &dataset, const MrclamOptions &options);

}  // namespace cairn::eval
