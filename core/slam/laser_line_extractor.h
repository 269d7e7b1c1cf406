#pragma once
// Laser line pipeline (SPEC §7 Segmentation, Line fit; Table 6.1 "scan → segment, fit"):
// invalid beams are skipped with a counted reason, consecutive returns are cut into
// clusters by one of three break rules (successive edge following), each cluster is
// split into lines by one of three algorithms, and every line gets the weighted fit of
// line_fit.h with its (ρ, α) covariance. Not thread-safe: one extractor per thread; it
// keeps its buffers between scans so extraction does not allocate in the steady state.

#include "slam/line_fit.h"
#include "slam/slam_observations.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace cairn::slam {

/// When consecutive returns i, i+1 (distance D) belong to different objects.
enum class BreakRule {
  Dietmayer,           ///< D > C_0 + C_1 min(r_i, r_{i+1}), C_1 = √(2(1 − cos Δα))
  Lee,                 ///< |(r_i − r_{i+1}) / (r_i + r_{i+1})| > threshold
  AdaptiveBreakpoint,  ///< D > r_i sin Δα / sin(λ − Δα) + 3σ_r (Borges & Aldon)
};

/// How a cluster of returns becomes lines.
enum class LineAlgorithm {
  SuccessiveEdgeFollowing,  ///< one line per cluster; rejected when it fits badly
  LineTracking,             ///< grow a line point by point, start a new one past the distance threshold
  SplitAndMerge,            ///< iterative end-point fit: split at the farthest point, merge collinear neighbours
};

const char *toString(BreakRule rule);
const char *toString(LineAlgorithm algorithm);

struct LineExtractionOptions {
  BreakRule breakRule = BreakRule::AdaptiveBreakpoint;
  LineAlgorithm algorithm = LineAlgorithm::SplitAndMerge;
  double minRange = 0.05;                                           ///< [m] closer returns are invalid (the sensor's own body)
  double maxRange = 40.0;                                           ///< [m] returns at or beyond are "no echo"
  double rangeSigma = 0.01;                                         ///< [m] σ_r of a return at 0 m …
  double rangeSigmaPerMetre = 0.0;                                  ///< … growing by this much per metre of range
  double bearingSigma = 0.0;                                        ///< [rad] angular noise of a beam
  double dietmayerC0 = 0.10;                                        ///< [m] C_0 of Dietmayer's rule
  double leeThreshold = 0.10;                                       ///< Lee's relative range jump
  double breakpointLambda = 10.0 * 3.14159265358979323846 / 180.0;  ///< λ of Borges & Aldon [rad]
  int maxBeamGap = 3;                                               ///< more invalid beams in a row than this always break
  bool dropIsolatedReturns = true;   ///< a single return off both neighbours is an outlier, not a cluster
  double splitDistance = 0.05;       ///< [m] IEPF split / tracking distance threshold
  double mergeDistance = 0.05;       ///< [m] two neighbours merge when the joint fit stays within this
  double maxRms = 0.03;              ///< [m] a line fitting worse is rejected (successive edge following)
  int minPoints = 6;                 ///< a line needs this many returns …
  double minLength = 0.3;            ///< … and this extent [m]
  double outlierSigma = 3.0;         ///< after the fit, points farther than this many σ⊥ …
  double outlierMinDistance = 0.03;  ///< … and this many metres are dropped and the line refitted once
  double maxOutlierFraction = 0.2;   ///< a piece with more outliers than this is not a line (poor fit)
};

/// What happened to the beams and candidate lines of the scans seen so far.
struct LineExtractionStats {
  long scans = 0;
  long beams = 0;
  long validBeams = 0;
  long notFinite = 0;  ///< NaN or infinite range
  long belowMinRange = 0;
  long beyondMaxRange = 0;   ///< no echo
  long isolatedReturns = 0;  ///< single returns dropped as outliers
  long outlierPoints = 0;    ///< dropped by the residual test of a fit
  long smallClusters = 0;    ///< clusters or pieces with too few points or too short
  long poorFits = 0;         ///< rejected for their RMS distance or a failed fit
  long emptyScans = 0;       ///< scans without a single valid beam
  long lines = 0;
};

struct ExtractedLine {
  Eigen::Vector2d params = Eigen::Vector2d::Zero();  ///< (ρ, α), sensor frame
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  LineSegment segment;
  int firstBeam = 0;
  int lastBeam = 0;
  int points = 0;
  double chi2 = 0.0;
  int dof = 0;
  double rms = 0.0;
};

class LaserLineExtractor {
 public:
  explicit LaserLineExtractor(LineExtractionOptions options = {});

  const LineExtractionOptions &options() const { return options_; }
  void setOptions(const LineExtractionOptions &options) { options_ = options; }

  /// Lines of one scan: beam i at angle angleMin + i·angleStep. The returned reference
  /// stays valid until the next call.
  const std::vector<ExtractedLine> &extract(const double *ranges, int count, double angleMin, double angleStep);
  const std::vector<ExtractedLine> &extract(const std::vector<double> &ranges, double angleMin, double angleStep) {
    return extract(ranges.data(), static_cast<int>(ranges.size()), angleMin, angleStep);
  }

  /// The break rule between two returns Δα apart (exposed for tests).
  bool isBreak(double r0, double r1, double dAlpha) const;

  const LineExtractionStats &stats() const { return stats_; }
  void resetStats() { stats_ = {}; }

 private:
  void prepareTrig(int count, double angleMin, double angleStep);
  void processCluster(int begin, int end);
  void emitLine(int begin, int end);
  void splitRecursive(int begin, int end);
  void trackLines(int begin, int end);
  double rangeVariance(double r) const;

  LineExtractionOptions options_;
  LineExtractionStats stats_;
  std::vector<ScanPoint> points_;            ///< valid returns of the current scan
  std::vector<ScanPoint> scratch_;           ///< a line's points after outlier removal
  std::vector<std::pair<int, int>> pieces_;  ///< [begin, end) of the current cluster's pieces
  std::vector<ExtractedLine> lines_;
  std::vector<double> cos_, sin_;
  int trigCount_ = -1;
  double trigMin_ = 0.0, trigStep_ = 0.0;
};

/// The floors the live SLAM worker and the runners add to a laser line's fit σ (walls
/// that are not straight, a sensor not quite level).
inline constexpr double kLineRhoSigmaFloor = 0.05;    ///< [m]
inline constexpr double kLineAlphaSigmaFloor = 0.03;  ///< [rad]

/// The filter's input for one extracted line: its fit covariance widened by a floor that
/// stands for what the fit cannot see (walls that are not straight, a sensor not quite level).
LineObservation toLineObservation(const ExtractedLine &line, double rhoSigmaFloor = 0.0, double alphaSigmaFloor = 0.0);
/// A line seen by a scanner mounted at `mount` (x, y [m], yaw [rad] in the robot frame) in
/// the robot frame: α_r = α_s + yaw, ρ_r = ρ_s + (x, y)·n(α_r) (normal flipped when ρ_r < 0),
/// its covariance through that Jacobian, the segment moved alike. Exact: lines move rigidly.
LineObservation lineInRobotFrame(const LineObservation &sensorFrame, const Eigen::Vector3d &mount);

}  // namespace cairn::slam
