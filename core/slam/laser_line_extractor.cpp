#include "slam/laser_line_extractor.h"

#include "slam/angle.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cairn::slam {

const char *toString(BreakRule rule) {
  switch (rule) {
    case BreakRule::Dietmayer: return "dietmayer";
    case BreakRule::Lee: return "lee";
    case BreakRule::AdaptiveBreakpoint: return "adaptive-breakpoint";
  }
  return "?";
}

const char *toString(LineAlgorithm algorithm) {
  switch (algorithm) {
    case LineAlgorithm::SuccessiveEdgeFollowing: return "successive-edge-following";
    case LineAlgorithm::LineTracking: return "line-tracking";
    case LineAlgorithm::SplitAndMerge: return "split-and-merge";
  }
  return "?";
}

LaserLineExtractor::LaserLineExtractor(LineExtractionOptions options) : options_(options) {}

double LaserLineExtractor::rangeVariance(double r) const {
  const double s = options_.rangeSigma + options_.rangeSigmaPerMetre * r;
  return std::max(s * s, 1e-12);
}

bool LaserLineExtractor::isBreak(double r0, double r1, double dAlpha) const {
  const double cosA = std::cos(dAlpha);
  const double D = std::sqrt(std::max(0.0, r0 * r0 + r1 * r1 - 2.0 * r0 * r1 * cosA));
  switch (options_.breakRule) {
    case BreakRule::Dietmayer: return D > options_.dietmayerC0 + std::sqrt(2.0 * (1.0 - cosA)) * std::min(r0, r1);
    case BreakRule::Lee: return std::abs((r0 - r1) / (r0 + r1)) > options_.leeThreshold;
    case BreakRule::AdaptiveBreakpoint: {
      const double denom = std::sin(options_.breakpointLambda - dAlpha);
      if (denom <= 0.0) return true;
      const double sigma = options_.rangeSigma + options_.rangeSigmaPerMetre * r0;
      return D > r0 * std::sin(dAlpha) / denom + 3.0 * sigma;
    }
  }
  return true;
}

void LaserLineExtractor::prepareTrig(int count, double angleMin, double angleStep) {
  if (count == trigCount_ && angleMin == trigMin_ && angleStep == trigStep_) return;
  cos_.resize(static_cast<size_t>(count));
  sin_.resize(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double a = angleMin + angleStep * i;
    cos_[static_cast<size_t>(i)] = std::cos(a);
    sin_[static_cast<size_t>(i)] = std::sin(a);
  }
  trigCount_ = count;
  trigMin_ = angleMin;
  trigStep_ = angleStep;
}

const std::vector<ExtractedLine> &LaserLineExtractor::extract(const double *ranges, int count, double angleMin,
                                                              double angleStep) {
  lines_.clear();
  points_.clear();
  ++stats_.scans;
  if (count <= 0 || !ranges || !std::isfinite(angleMin) || !std::isfinite(angleStep) || angleStep == 0.0) {
    ++stats_.emptyScans;
    return lines_;
  }
  stats_.beams += count;
  prepareTrig(count, angleMin, angleStep);
  points_.reserve(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double r = ranges[i];
    if (!std::isfinite(r)) {
      ++stats_.notFinite;
      continue;
    }
    if (r < options_.minRange) {
      ++stats_.belowMinRange;
      continue;
    }
    if (r >= options_.maxRange) {
      ++stats_.beyondMaxRange;
      continue;
    }
    ScanPoint p;
    p.cosBearing = cos_[static_cast<size_t>(i)];
    p.sinBearing = sin_[static_cast<size_t>(i)];
    p.x = r * p.cosBearing;
    p.y = r * p.sinBearing;
    p.range = r;
    p.rangeVariance = rangeVariance(r);
    p.beam = i;
    points_.push_back(p);
  }
  stats_.validBeams += static_cast<long>(points_.size());
  if (points_.empty()) {
    ++stats_.emptyScans;
    return lines_;
  }

  const double step = std::abs(angleStep);
  auto breaks = [&](const ScanPoint &a, const ScanPoint &b) {
    const int gap = std::abs(b.beam - a.beam);
    return gap - 1 > options_.maxBeamGap || isBreak(a.range, b.range, step * gap);
  };
  // A single return that breaks from both neighbours while they agree is a spurious echo
  // (dust, a glass edge): drop it rather than cut a wall in two.
  if (options_.dropIsolatedReturns && points_.size() >= 3) {
    size_t write = 1;
    for (size_t k = 1; k + 1 < points_.size(); ++k) {
      const ScanPoint &prev = points_[write - 1];
      if (breaks(prev, points_[k]) && breaks(points_[k], points_[k + 1]) && !breaks(prev, points_[k + 1])) {
        ++stats_.isolatedReturns;
        continue;
      }
      points_[write++] = points_[k];
    }
    points_[write++] = points_.back();
    points_.resize(write);
  }

  // Successive edge following: a cluster ends where the break rule fires.
  int clusterStart = 0;
  const int M = static_cast<int>(points_.size());
  for (int k = 1; k < M; ++k) {
    if (breaks(points_[static_cast<size_t>(k - 1)], points_[static_cast<size_t>(k)])) {
      processCluster(clusterStart, k);
      clusterStart = k;
    }
  }
  processCluster(clusterStart, M);
  stats_.lines += static_cast<long>(lines_.size());
  return lines_;
}

void LaserLineExtractor::processCluster(int begin, int end) {
  if (end - begin < options_.minPoints) {
    ++stats_.smallClusters;
    return;
  }
  switch (options_.algorithm) {
    case LineAlgorithm::SuccessiveEdgeFollowing: emitLine(begin, end); return;
    case LineAlgorithm::LineTracking: trackLines(begin, end); return;
    case LineAlgorithm::SplitAndMerge: break;
  }
  pieces_.clear();
  splitRecursive(begin, end);
  // Merge: neighbours whose joint fit stays within the merge distance become one line.
  size_t write = 0;
  for (size_t k = 0; k < pieces_.size(); ++k) {
    if (write > 0) {
      auto &prev = pieces_[write - 1];
      const int b = prev.first, e = pieces_[k].second;
      LineMoments m;
      for (int i = b; i < e; ++i) {
        const auto &p = points_[static_cast<size_t>(i)];
        m.add(p.x, p.y, 1.0 / p.rangeVariance);
      }
      double rho = 0, alpha = 0;
      bool merge = m.line(rho, alpha);
      if (merge) {
        const double c = std::cos(alpha), s = std::sin(alpha);
        for (int i = b; i < e && merge; ++i) {
          const auto &p = points_[static_cast<size_t>(i)];
          merge = std::abs(p.x * c + p.y * s - rho) <= options_.mergeDistance;
        }
      }
      if (merge) {
        prev.second = e;
        continue;
      }
    }
    pieces_[write++] = pieces_[k];
  }
  pieces_.resize(write);
  for (const auto &[b, e] : pieces_) emitLine(b, e);
}

void LaserLineExtractor::splitRecursive(int begin, int end) {
  const int n = end - begin;
  if (n < 3) {
    pieces_.emplace_back(begin, end);
    return;
  }
  // Iterative end-point fit: the farthest point from the chord splits the piece.
  const ScanPoint &a = points_[static_cast<size_t>(begin)];
  const ScanPoint &b = points_[static_cast<size_t>(end - 1)];
  double nx = -(b.y - a.y), ny = b.x - a.x;
  const double len = std::hypot(nx, ny);
  int far = -1;
  double farD = 0.0;
  if (len > 0.0) {
    nx /= len;
    ny /= len;
    for (int i = begin + 1; i < end - 1; ++i) {
      const auto &p = points_[static_cast<size_t>(i)];
      const double d = std::abs((p.x - a.x) * nx + (p.y - a.y) * ny);
      if (d > farD) {
        farD = d;
        far = i;
      }
    }
  }
  if (far < 0 || farD <= options_.splitDistance) {
    pieces_.emplace_back(begin, end);
    return;
  }
  // The corner point ends the first piece and starts the second.
  splitRecursive(begin, far + 1);
  splitRecursive(far, end);
}

void LaserLineExtractor::trackLines(int begin, int end) {
  const int seed = std::max(options_.minPoints, 3);
  int s = begin;
  while (end - s >= seed) {
    LineMoments m;
    for (int i = s; i < s + seed; ++i) {
      const auto &p = points_[static_cast<size_t>(i)];
      m.add(p.x, p.y, 1.0 / p.rangeVariance);
    }
    double rho = 0, alpha = 0;
    bool good = m.line(rho, alpha);
    double c = std::cos(alpha), sn = std::sin(alpha);
    for (int i = s; i < s + seed && good; ++i) {
      const auto &p = points_[static_cast<size_t>(i)];
      good = std::abs(p.x * c + p.y * sn - rho) <= options_.splitDistance;
    }
    if (!good) {
      ++s;  // the seed straddles a corner: slide it
      continue;
    }
    int j = s + seed;
    for (; j < end; ++j) {
      const auto &p = points_[static_cast<size_t>(j)];
      if (std::abs(p.x * c + p.y * sn - rho) > options_.splitDistance) break;
      m.add(p.x, p.y, 1.0 / p.rangeVariance);
      if (m.line(rho, alpha)) {
        c = std::cos(alpha);
        sn = std::sin(alpha);
      }
    }
    emitLine(s, j);
    s = j;
  }
  if (end - s > 0 && s > begin) ++stats_.smallClusters;
}

void LaserLineExtractor::emitLine(int begin, int end) {
  const int n = end - begin;
  if (n < options_.minPoints) {
    ++stats_.smallClusters;
    return;
  }
  const double bearingVar = options_.bearingSigma * options_.bearingSigma;
  const ScanPoint *pts = points_.data() + begin;
  LineFit fit = fitLine(pts, n, bearingVar);
  if (!fit.ok) {
    ++stats_.poorFits;
    return;
  }
  // Outliers: points far outside their own noise across the line; refit once without them.
  {
    const double c = std::cos(fit.params(1)), s = std::sin(fit.params(1));
    const double k2 = options_.outlierSigma * options_.outlierSigma;
    const double min2 = options_.outlierMinDistance * options_.outlierMinDistance;
    scratch_.clear();
    for (int i = 0; i < n; ++i) {
      const auto &p = pts[i];
      const double d = p.x * c + p.y * s - fit.params(0);
      const double cu = p.cosBearing * c + p.sinBearing * s;
      const double su = -p.sinBearing * c + p.cosBearing * s;
      const double perpVar = p.rangeVariance * cu * cu + bearingVar * p.range * p.range * su * su;
      if (d * d > std::max(k2 * perpVar, min2)) continue;
      scratch_.push_back(p);
    }
    const int kept = static_cast<int>(scratch_.size());
    if (kept < n) {
      if (n - kept > options_.maxOutlierFraction * n) {
        ++stats_.poorFits;
        return;
      }
      stats_.outlierPoints += n - kept;
      if (kept < options_.minPoints) {
        ++stats_.smallClusters;
        return;
      }
      fit = fitLine(scratch_.data(), kept, bearingVar);
      if (!fit.ok) {
        ++stats_.poorFits;
        return;
      }
    }
  }
  if (fit.rms > options_.maxRms) {
    ++stats_.poorFits;
    return;
  }
  if (fit.segment.length() < options_.minLength) {
    ++stats_.smallClusters;
    return;
  }
  ExtractedLine line;
  line.params = fit.params;
  line.covariance = fit.covariance;
  line.segment = fit.segment;
  line.firstBeam = points_[static_cast<size_t>(begin)].beam;
  line.lastBeam = points_[static_cast<size_t>(end - 1)].beam;
  line.points = fit.dof + 2;
  line.chi2 = fit.chi2;
  line.dof = fit.dof;
  line.rms = fit.rms;
  lines_.push_back(line);
}

LineObservation lineInRobotFrame(const LineObservation &s, const Eigen::Vector3d &mount) {
  const double yaw = mount.z();
  double alpha = s.z(1) + yaw;
  const double c = std::cos(alpha), sn = std::sin(alpha);
  double rho = s.z(0) + mount.x() * c + mount.y() * sn;
  Eigen::Matrix2d J;  // ∂(ρ_r, α_r) / ∂(ρ_s, α_s)
  J << 1.0, -mount.x() * sn + mount.y() * c, 0.0, 1.0;
  if (rho < 0.0) {  // the robot's origin lies on the other side: the normal turns round
    rho = -rho;
    alpha += std::numbers::pi;
    J.row(0) *= -1.0;
  }
  LineObservation r;
  r.z = Eigen::Vector2d(rho, normaliseAngle(alpha));
  r.noise = J * s.noise * J.transpose();
  const Eigen::Rotation2Dd R(yaw);
  const Eigen::Vector2d t(mount.x(), mount.y());
  r.segment.a = R * s.segment.a + t;
  r.segment.b = R * s.segment.b + t;
  return r;
}

LineObservation toLineObservation(const ExtractedLine &line, double rhoSigmaFloor, double alphaSigmaFloor) {
  LineObservation o;
  o.z = line.params;
  o.noise = line.covariance;
  o.noise(0, 0) += rhoSigmaFloor * rhoSigmaFloor;
  o.noise(1, 1) += alphaSigmaFloor * alphaSigmaFloor;
  o.segment = line.segment;
  return o;
}

}  // namespace cairn::slam
