#pragma once
// Loader of CARMEN logs (plain text or gzip), the format of the Radish "corrected" logs:
// `FLASER n r1 … rn x y θ odom_x odom_y odom_θ timestamp host logger_timestamp`, where
// (x, y, θ) is the laser's pose after correction. ODOM and PARAM lines are counted; other
// messages are skipped. Malformed lines are counted with a reason, never fatal.

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cairn::slam {

struct CarmenScan {
  double time = 0.0;           ///< the message's timestamp [s]
  Eigen::Vector3d pose;        ///< corrected laser pose (x, y, θ)
  Eigen::Vector3d odometry;    ///< the log's odometry pose
  std::vector<double> ranges;  ///< [m]
};

struct CarmenLog {
  std::vector<CarmenScan> scans;  ///< FLASER messages in file order
  double angleMin = 0.0;          ///< [rad] of beam 0, robot frame
  double angleStep = 0.0;         ///< [rad]
  long odometryMessages = 0;
  long otherMessages = 0;
  std::map<std::string, std::string> params;
  std::map<std::string, long> skipped;  ///< reason → lines
};

/// Beam geometry of an n-beam front laser over 180°: 181 / 361 beams include both ends
/// (step π/(n−1)); 180 / 360 beams step π/n. The first beam looks to the right (−π/2).
void carmenBeamGeometry(int beams, double &angleMin, double &angleStep);

/// Reads `path` (.gz through zlib, or plain text). Error text on failure.
std::optional<std::string> loadCarmenLog(const std::string &path, CarmenLog &log);

}  // namespace cairn::slam
