#pragma once
// Offline runner on a CARMEN corrected log (issue #4): the corrected laser poses are the
// ground truth, odometry is synthesised from their increments with a seeded drift, and the
// filter maps the walls as line features extracted from the real scans (SPEC Table 6.1:
// odometry → predict; scan → segment, fit lines, associate, update or queue as tentative).

#include "slam/carmen_log.h"
#include "slam/ekf_slam_options.h"
#include "slam/laser_line_extractor.h"
#include "eval/run_report.h"
#include "slam/slam_snapshot.h"

#include <optional>
#include <string>
#include <vector>

namespace cairn::eval {

/// The drift added to the true increments, text form "σ_s,σ_θ[,k_s,k_θ]":
/// per sub-step of Δs metres and Δθ radians,
///   Δs' = (1 + k_s) Δs + N(0, σ_s² |Δs|)           σ_s in m/√m
///   Δθ' = Δθ + k_θ Δs + N(0, σ_θ² (|Δθ| + |Δs|))    σ_θ in rad/√rad and rad/√m
/// so the random part grows like a random walk (independent of the odometry rate) and
/// k_s (scale error) and k_θ (heading drift in rad per metre, unequal wheels) are systematic.
struct OdometryNoiseSpec {
  double distanceSigma = 0.05;
  double headingSigma = 0.02;
  double distanceBias = 0.0;
  double headingBias = 0.0;

  /// Parses the text form; error text on failure.
  static std::optional<OdometryNoiseSpec> parse(const std::string &text, std::string *error = nullptr);
  std::string toString() const;
};

/// Filter settings for line maps from a laser (see README in this folder).
slam::EkfSlamOptions defaultCarmenFilterOptions();
slam::LineExtractionOptions defaultCarmenLineOptions();

struct CarmenOptions {
  std::string logPath;
  OdometryNoiseSpec noise;
  unsigned seed = 1;
  slam::LineExtractionOptions lines = defaultCarmenLineOptions();
  double rhoSigmaFloor = slam::kLineRhoSigmaFloor;      ///< [m] added to every line's fit σ_ρ (walls are not straight)
  double alphaSigmaFloor = slam::kLineAlphaSigmaFloor;  ///< [rad] added to σ_α
  double motionNoiseInflation = 2.0;                    ///< filter motion variance = this × the drift's random part …
  double biasAllowance = 1.0;                           ///< … plus this × the variance a systematic part adds over 1 m
  double initialPoseSigma = 0.01;                       ///< [m, rad]
  double duplicateCheckPeriod = 10.0;                   ///< [s] periodic fusion of duplicate lines
  double duplicateRho = 0.1;                            ///< [m] |Δρ| of two overlapping map lines counted as duplicates …
  double duplicateAlpha = 3.0 * 3.14159265358979323846 / 180.0;  ///< … and |Δα| [rad]
  int maxScans = 0;                                              ///< stop after this many scans when > 0 (tests)
  double rpeWindow = 1.0;                                        ///< [s]
  slam::EkfSlamOptions filter = defaultCarmenFilterOptions();
};

/// Pairs of map lines that overlap as segments with |Δρ| < rho and |Δα| < alpha.
int countDuplicateLines(const std::vector<slam::SlamSnapshot::Line> &lines, double rho, double alpha);

RunReport runCarmen(const CarmenOptions &options);
RunReport runCarmen(const slam::CarmenLog &log, const CarmenOptions &options);

}  // namespace cairn::eval
