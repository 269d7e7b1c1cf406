#pragma once
// Loader of the UTIAS MRCLAM datasets (Leung et al. 2011): per robot odometry (t v ω),
// measurements (t barcode range bearing) and ground truth (t x y θ), plus the landmark
// positions and the barcode table. Bad lines are skipped and counted, never fatal.

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cairn::slam {

struct MrclamOdometry {
  double time = 0.0;
  double v = 0.0;      ///< forward velocity [m/s]
  double omega = 0.0;  ///< angular velocity [rad/s]
};

struct MrclamMeasurement {
  double time = 0.0;
  int subject = 0;  ///< subject number from the barcode table: 1–5 robots, 6+ landmarks
  double range = 0.0;
  double bearing = 0.0;
};

struct MrclamPose {
  double time = 0.0;
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

struct MrclamRobotLog {
  int robot = 0;
  std::vector<MrclamOdometry> odometry;
  std::vector<MrclamMeasurement> measurements;
  std::vector<MrclamPose> groundTruth;
};

struct MrclamDataset {
  std::vector<MrclamRobotLog> robots;        ///< in the order requested
  std::map<int, Eigen::Vector2d> landmarks;  ///< subject → ground-truth position
  std::map<int, int> barcodeToSubject;
  std::map<std::string, long> rejected;  ///< reason → number of skipped lines

  /// Ground-truth pose at `time` by linear interpolation; nullopt outside or across a gap.
  static std::optional<MrclamPose> interpolate(const std::vector<MrclamPose> &truth, double time, double maxGap = 0.25);
};

struct MrclamLoadResult {
  std::optional<MrclamDataset> dataset;
  std::string error;  ///< set when the folder or a required file is missing
};

/// Reads robots `robots` (1–5) from `directory`.
MrclamLoadResult loadMrclam(const std::string &directory, const std::vector<int> &robots);

}  // namespace cairn::slam
