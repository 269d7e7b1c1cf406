#include "eval/carmen_runner.h"

#include "slam/angle.h"
#include "slam/differential_drive_model.h"
#include "slam/ekf_slam.h"
#include "eval/trajectory_metrics.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <sstream>

namespace cairn::eval {

using namespace cairn::slam;

std::optional<OdometryNoiseSpec> OdometryNoiseSpec::parse(const std::string &text, std::string *error) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    char *end = nullptr;
    const double d = std::strtod(part.c_str(), &end);
    if (part.empty() || end == part.c_str() || *end != '\0' || !std::isfinite(d)) {
      if (error) *error = "'" + part + "' in odometry noise '" + text + "' is not a number";
      return std::nullopt;
    }
    v.push_back(d);
  }
  if (v.size() != 2 && v.size() != 4) {
    if (error) *error = "odometry noise '" + text + "' needs 2 or 4 numbers: sigma_s,sigma_theta[,k_s,k_theta]";
    return std::nullopt;
  }
  if (v[0] < 0 || v[1] < 0) {
    if (error) *error = "odometry noise sigmas must not be negative";
    return std::nullopt;
  }
  OdometryNoiseSpec s;
  s.distanceSigma = v[0];
  s.headingSigma = v[1];
  if (v.size() == 4) {
    s.distanceBias = v[2];
    s.headingBias = v[3];
  }
  return s;
}

std::string OdometryNoiseSpec::toString() const {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%g,%g,%g,%g", distanceSigma, headingSigma, distanceBias, headingBias);
  return buf;
}

EkfSlamOptions defaultCarmenFilterOptions() {
  EkfSlamOptions o;
  o.association.method = AssociationMethod::NearestNeighbour;
  o.association.gateProbability = 0.99;
  // Collinear wall pieces separated by a door (≈ 1 m) are one wall: with 0.3 m every piece
  // became its own feature and a corridor gave no heading fix (seeds 1–40 on Intel: 34 of 40
  // within 5× of dead reckoning with 1.0 m, 28 with 0.3 m; see README).
  o.association.segmentOverlapTolerance = 1.0;
  o.association.tentativeTimeout = 30.0;
  o.association.lineDuplicateRho = 0.1;
  o.association.lineDuplicateAlpha = 3.0 * std::numbers::pi / 180.0;
  return o;
}

LineExtractionOptions defaultCarmenLineOptions() {
  LineExtractionOptions o;
  o.breakRule = BreakRule::AdaptiveBreakpoint;
  o.algorithm = LineAlgorithm::SplitAndMerge;
  o.maxRange = 40.0;    // the logs write 80+ for "no echo"
  o.rangeSigma = 0.02;  // SICK LMS, 1° beams
  o.minPoints = 8;
  o.minLength = 0.5;
  o.splitDistance = 0.06;
  o.mergeDistance = 0.06;
  o.maxRms = 0.04;
  return o;
}

int countDuplicateLines(const std::vector<SlamSnapshot::Line> &lines, double rho, double alpha) {
  int duplicates = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    for (size_t j = i + 1; j < lines.size(); ++j) {
      const auto &a = lines[i];
      const auto &b = lines[j];
      if (std::abs(a.params(0) - b.params(0)) >= rho || std::abs(normaliseAngle(a.params(1) - b.params(1))) >= alpha) continue;
      if (a.segment.projectedOnto(a.params(0), a.params(1)).overlaps(b.segment.projectedOnto(a.params(0), a.params(1))))
        ++duplicates;
    }
  }
  return duplicates;
}

RunReport runCarmen(const CarmenOptions &options) {
  CarmenLog log;
  if (const auto err = loadCarmenLog(options.logPath, log)) {
    RunReport r;
    r.error = *err;
    return r;
  }
  return runCarmen(log, options);
}

namespace {

// The motion noise the filter assumes for the synthesised drift of CarmenOptions::noise.
EkfSlamOptions carmenFilterOptions(const CarmenOptions &opt) {
  const auto &ns = opt.noise;
  EkfSlamOptions fo = opt.filter;
  const double infl = opt.motionNoiseInflation;
  fo.motion.distanceVariancePerMetre =
      infl * ns.distanceSigma * ns.distanceSigma + opt.biasAllowance * ns.distanceBias * ns.distanceBias;
  fo.motion.headingVariancePerRadian = infl * ns.headingSigma * ns.headingSigma;
  fo.motion.headingVariancePerMetre =
      infl * ns.headingSigma * ns.headingSigma + opt.biasAllowance * ns.headingBias * ns.headingBias;
  return fo;
}

std::map<std::string, long> extractionCounters(const LineExtractionStats &es, const SlamSnapshot &snap,
                                               int duplicatesBeforeFinalMerge) {
  return {{"scans", es.scans},
          {"beams", es.beams},
          {"beams_valid", es.validBeams},
          {"beams_not_finite", es.notFinite},
          {"beams_below_min_range", es.belowMinRange},
          {"beams_beyond_max_range", es.beyondMaxRange},
          {"isolated_returns", es.isolatedReturns},
          {"outlier_points", es.outlierPoints},
          {"small_pieces", es.smallClusters},
          {"poor_fits", es.poorFits},
          {"lines_extracted", es.lines},
          {"line_measurements_used", snap.statistics.measurementsUsed},
          {"duplicates_merged", snap.statistics.duplicatesMerged},
          {"duplicates_before_final_merge", duplicatesBeforeFinalMerge},
          {"tentative_lines_left", snap.tentativeFeatures}};
}

std::string carmenMode(const CarmenOptions &opt) {
  return "carmen, line features, nearest neighbour, " + std::string(toString(opt.lines.breakRule)) + " + " +
         toString(opt.lines.algorithm) + ", odometry noise " + opt.noise.toString() + ", seed " + std::to_string(opt.seed) +
         ", duplicates: overlapping map lines with |drho| < " + std::to_string(opt.duplicateRho) + " m and |dalpha| < " +
         std::to_string(opt.duplicateAlpha * 180.0 / std::numbers::pi) + " deg";
}

}  // namespace

RunReport runCarmen(const CarmenLog &log, const CarmenOptions &opt) {
  RunReport report;
  const auto wallStart = std::chrono::steady_clock::now();
  if (log.scans.empty()) {
    report.error = "the log holds no scans";
    return report;
  }
  const auto &ns = opt.noise;
  EkfSlam slam(carmenFilterOptions(opt));
  LaserLineExtractor extractor(opt.lines);

  std::mt19937_64 rng(opt.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto drift = [&](const OdometryIncrement &u) {
    OdometryIncrement n = u;
    const double ds = std::abs(u.distance), dt = std::abs(u.heading);
    n.distance = (1.0 + ns.distanceBias) * u.distance + ns.distanceSigma * std::sqrt(ds) * gauss(rng);
    n.heading = u.heading + ns.headingBias * u.distance + ns.headingSigma * std::sqrt(dt + ds) * gauss(rng);
    return n;
  };

  const size_t count = opt.maxScans > 0 ? std::min(log.scans.size(), static_cast<size_t>(opt.maxScans)) : log.scans.size();
  const double s0 = opt.initialPoseSigma;
  const CarmenScan &first = log.scans.front();
  const Eigen::Vector3d start(first.pose(0), first.pose(1), normaliseAngle(first.pose(2)));
  slam.addRobot(1, start, Eigen::Vector3d(s0 * s0, s0 * s0, s0 * s0).asDiagonal(), first.time);
  Eigen::Vector3d deadReckoning = start;
  std::vector<PoseSample> samples, drSamples;
  std::vector<LineObservation> observations;
  double observeSeconds = 0.0;
  long observeCalls = 0;
  double lastDuplicateCheck = first.time;
  for (size_t k = 0; k < count; ++k) {
    const CarmenScan &scan = log.scans[k];
    if (k > 0) {
      const CarmenScan &prev = log.scans[k - 1];
      for (const auto &u : incrementsBetween(prev.pose, scan.pose, scan.time - prev.time)) {
        const OdometryIncrement noisy = drift(u);
        slam.predict(1, noisy, scan.time);
        deadReckoning = DifferentialDriveModel::predict(deadReckoning, noisy);
        deadReckoning(2) = normaliseAngle(deadReckoning(2));
      }
    }
    const auto started = std::chrono::steady_clock::now();
    const auto &lines = extractor.extract(scan.ranges, log.angleMin, log.angleStep);
    observations.clear();
    for (const auto &l : lines) observations.push_back(toLineObservation(l, opt.rhoSigmaFloor, opt.alphaSigmaFloor));
    if (!observations.empty()) {
      slam.observeLines(1, scan.time, observations);
      ++observeCalls;
    }
    if (scan.time - lastDuplicateCheck > opt.duplicateCheckPeriod) {
      slam.mergeDuplicates();
      lastDuplicateCheck = scan.time;
    }
    observeSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const Eigen::Vector3d truth(scan.pose(0), scan.pose(1), normaliseAngle(scan.pose(2)));
    samples.push_back({scan.time, slam.robotPose(1), truth, slam.robotCovariance(1)});
    drSamples.push_back({scan.time, deadReckoning, truth, Eigen::Matrix3d::Zero()});
  }
  const int duplicatesBeforeFinalMerge = countDuplicateLines(slam.snapshot().lines, opt.duplicateRho, opt.duplicateAlpha);
  slam.mergeDuplicates();

  SlamSnapshot snap = slam.snapshot(log.scans[count - 1].time);
  if (const auto bad = slam.checkConsistency()) {
    ++snap.statistics.consistencyFailures;
    snap.statistics.lastError = *bad;
  }
  const TrajectoryErrors fe = evaluateTrajectory(samples, opt.rpeWindow);
  const TrajectoryErrors de = evaluateTrajectory(drSamples, opt.rpeWindow);
  RobotFigures rr;
  setSlamErrors(rr, fe);
  rr.deadReckoningAteRmse = de.ateAligned;
  for (const auto &s : samples) rr.trajectory.push_back({s.time, s.estimate(0), s.estimate(1), s.estimate(2)});
  report.robots[1] = rr;
  report.features.lines = static_cast<int>(snap.lines.size());
  report.features.planes = static_cast<int>(snap.planes.size());
  report.features.points = static_cast<int>(snap.points.size());
  report.features.duplicates = countDuplicateLines(snap.lines, opt.duplicateRho, opt.duplicateAlpha);
  report.landmarks.mapped = report.features.lines;
  report.rejected = snap.statistics.rejected;
  report.recoveries = snap.statistics.recoveries;
  report.consistencyFailures = snap.statistics.consistencyFailures;
  report.updateMicrosMean = observeCalls > 0 ? 1e6 * observeSeconds / static_cast<double>(observeCalls) : 0.0;
  report.counters = extractionCounters(extractor.stats(), snap, duplicatesBeforeFinalMerge);
  for (const auto &[reason, n] : log.skipped) report.counters["log: " + reason] = n;
  report.mode = carmenMode(opt);
  report.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  report.ok = true;
  return report;
}

}  // namespace cairn::eval
