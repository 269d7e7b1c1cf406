#include "eval/map_error.h"

#include "slam/angle.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace cairn::eval {

namespace {

constexpr double kPi = 3.14159265358979323846;
// The firmware laser's defaults (firmware/core/modules/mod_laser.c): 180°, 0.5°, 20 m.
constexpr double kLaserFov = kPi;
constexpr double kLaserStep = 0.5 * kPi / 180.0;
constexpr double kLaserRange = 20.0;
constexpr double kVisibilityPeriod = 0.5;  // [s] of truth between the scans cast to find the walls seen

/// Direction difference of two undirected lines, in [0, π/2].
double lineAngle(const Eigen::Vector2d &d1, const Eigen::Vector2d &d2) {
  const double a = std::abs(slam::normaliseAngle(std::atan2(d1.y(), d1.x()) - std::atan2(d2.y(), d2.x())));
  return std::min(a, kPi - a);
}

/// A map line on a wall.
struct Along {
  std::size_t wall;
  double u0, u1;  ///< the map line's extent along the wall
  double cost;
};

/// Every map line's walls (alongOf), matched and spurious counts, line and angle RMSE.
std::vector<std::vector<Along>> matchLines(const slam::SlamSnapshot &snapshot, const std::vector<Wall> &walls,
                                           const MapMatchOptions &o, MapFigures &m) {
  std::vector<std::vector<Along>> alongOf(snapshot.lines.size());
  double sumD2 = 0.0, sumA2 = 0.0;
  for (std::size_t i = 0; i < snapshot.lines.size(); ++i) {
    const auto &line = snapshot.lines[i];
    const slam::LineSegment s = line.segment.projectedOnto(line.params(0), line.params(1));
    if (s.length() < 1e-6) continue;
    const Eigen::Vector2d dir = (s.b - s.a).normalized();
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const Wall &wall = walls[w];
      const double da = wall.distance(s.a), db = wall.distance(s.b);
      const double angle = lineAngle(dir, wall.direction());
      if (std::max(da, db) > o.matchDistance || angle > o.matchAngleDeg * kPi / 180.0) continue;
      const double u0 = std::min(wall.along(s.a), wall.along(s.b)), u1 = std::max(wall.along(s.a), wall.along(s.b));
      const double overlap = std::min(u1, wall.length()) - std::max(u0, 0.0);
      if (overlap < 0.1) continue;
      alongOf[i].push_back({w, u0, u1, (da + db) / 2.0});
    }
    if (alongOf[i].empty()) {
      ++m.spuriousLines;
      continue;
    }
    ++m.matchedLines;
    const Along &best =
        *std::min_element(alongOf[i].begin(), alongOf[i].end(), [](const Along &x, const Along &y) { return x.cost < y.cost; });
    const Wall &wall = walls[best.wall];
    sumD2 += (std::pow(wall.distance(s.a), 2) + std::pow(wall.distance(s.b), 2)) / 2.0;
    sumA2 += std::pow(lineAngle(dir, wall.direction()) * 180.0 / kPi, 2);
  }
  if (m.matchedLines) {
    m.lineRmse = std::sqrt(sumD2 / m.matchedLines);
    m.angleRmseDeg = std::sqrt(sumA2 / m.matchedLines);
  }
  return alongOf;
}

/// Per wall whether map lines cover it; duplicates: two map lines on one true wall whose
/// extents along it overlap (> 20 cm).
std::vector<bool> mappedWalls(const slam::SlamSnapshot &snapshot, const std::vector<Wall> &walls,
                              const std::vector<std::vector<Along>> &alongOf, MapFigures &m) {
  std::set<std::pair<std::size_t, std::size_t>> duplicatePairs;
  std::vector<bool> mapped(walls.size(), false);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    std::vector<std::pair<std::size_t, Along>> on;
    double covered = 0.0;
    for (std::size_t i = 0; i < alongOf.size(); ++i)
      for (const Along &a : alongOf[i])
        if (a.wall == w) {
          on.push_back({i, a});
          covered = std::max(covered, std::min(a.u1, walls[w].length()) - std::max(a.u0, 0.0));
        }
    mapped[w] = covered >= std::min(0.3 * walls[w].length(), 1.0);
    for (std::size_t x = 0; x < on.size(); ++x)
      for (std::size_t y = x + 1; y < on.size(); ++y) {
        const double lo = std::max({on[x].second.u0, on[y].second.u0, 0.0});
        const double hi = std::min({on[x].second.u1, on[y].second.u1, walls[w].length()});
        if (hi - lo > 0.2) duplicatePairs.insert({on[x].first, on[y].first});
      }
  }
  m.duplicates = int(duplicatePairs.size());
  for (const auto &[a, b] : duplicatePairs) m.duplicatePairs.push_back({snapshot.lines[a].id, snapshot.lines[b].id});
  return mapped;
}

}  // namespace

double Wall::distance(const Eigen::Vector2d &p) const {
  const Eigen::Vector2d d = direction();
  return std::abs(d.x() * (p.y() - a.y()) - d.y() * (p.x() - a.x()));
}

double Wall::segmentDistance(const Eigen::Vector2d &p) const {
  const double u = std::clamp((p - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-12), 0.0, 1.0);
  return (a + u * (b - a) - p).norm();
}

std::vector<bool> wallsSeen(const std::vector<Wall> &walls, const std::map<int, std::vector<TruthSample>> &truth,
                            const RayCast &castRay, int minBeamsSeen) {
  std::vector<bool> seen(walls.size(), false);
  std::vector<int> hits(walls.size());
  for (const auto &[id, samples] : truth) {
    double next = -1e9;
    for (const TruthSample &t : samples) {
      if (t.time < next) continue;
      next = t.time + kVisibilityPeriod;
      std::fill(hits.begin(), hits.end(), 0);
      for (double b = -kLaserFov / 2; b <= kLaserFov / 2 + 1e-9; b += kLaserStep) {
        const double angle = t.pose.z() + b;
        const double r = castRay(t.pose.x(), t.pose.y(), angle, kLaserRange);
        if (r <= 0.0) continue;
        const Eigen::Vector2d p(t.pose.x() + r * std::cos(angle), t.pose.y() + r * std::sin(angle));
        for (std::size_t w = 0; w < walls.size(); ++w)
          if (walls[w].segmentDistance(p) < 0.02) ++hits[w];
      }
      for (std::size_t w = 0; w < walls.size(); ++w)
        if (hits[w] >= minBeamsSeen) seen[w] = true;
    }
  }
  return seen;
}

MapFigures evaluateMap(const slam::SlamSnapshot &snapshot, const std::vector<Wall> &walls, const std::vector<bool> &seen,
                       const MapMatchOptions &o) {
  MapFigures m;
  m.lines = int(snapshot.lines.size());
  m.matchDistance = o.matchDistance;
  m.matchAngleDeg = o.matchAngleDeg;
  const std::vector<bool> mapped = mappedWalls(snapshot, walls, matchLines(snapshot, walls, o, m), m);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (walls[w].length() < o.minWallLength) continue;
    ++m.walls;
    if (!seen[w]) continue;
    ++m.wallsSeen;
    m.seenWalls.push_back(int(w));
    if (mapped[w])
      ++m.wallsMapped;
    else
      ++m.missedWalls;
  }
  m.lineFeatures = mapLines(snapshot);
  return m;
}

std::vector<MapLine> mapLines(const slam::SlamSnapshot &snapshot) {
  std::vector<MapLine> lines;
  for (const auto &l : snapshot.lines)
    lines.push_back({l.id, l.params(0), l.params(1), l.segment.a, l.segment.b, l.observations});
  return lines;
}

}  // namespace cairn::eval
