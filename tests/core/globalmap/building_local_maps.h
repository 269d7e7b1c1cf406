#pragma once
// Local maps as three coordinators would map the building world: the true walls
// (resources/maps/building_lines.xml) inside a rectangular area, perturbed like an EKF map
// (seeded), with missed walls and spurious short lines, expressed in the coordinator's own
// frame. Shared by the globalmap tests and bench_map_alignment.

#include "common/segment_clip.h"
#include "eval/map_error.h"
#include "globalmap/map_transform.h"
#include "maps/line_map_format.h"
#include "slam/angle.h"
#include "slam/line_model.h"
#include "slam/pose_composition.h"
#include "slam/slam_snapshot.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace cairn::globalmap::testing {

inline std::vector<eval::Wall> buildingWalls(const std::string &sourceDir) {
  std::vector<eval::Wall> walls;
  const auto map = maps::readLineMapFile(sourceDir + "/resources/maps/building_lines.xml");
  if (!map) return walls;
  for (const auto &s : map->segments()) walls.push_back({Eigen::Vector2d(s.start.x, s.start.y), Eigen::Vector2d(s.end.x, s.end.y)});
  return walls;
}

struct Region {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  /// The first `share` of the region along x (a map that has grown that far).
  Region grown(double share) const { return {x0, y0, x0 + share * (x1 - x0), y1}; }
};

/// Three areas of the building (x from −30 to 30 m, y from −20 to 20 m): the west wing, the
/// south-east and the north-east, each overlapping its neighbours by 5.5–8.5 m — three
/// coordinators × two robots. The building is nearly symmetric under a half turn and full of
/// collinear walls, so some pairs are truly ambiguous for some noise draws (alignMaps says so,
/// and the global map then aligns against the union).
inline std::vector<Region> buildingRegions() {
  return {{-30.5, -20.5, 0.5, 20.5}, {-8.0, -20.5, 30.5, 2.5}, {-8.0, -3.0, 30.5, 20.5}};
}

struct NoiseModel {
  double perpendicularSigma = 0.015;  ///< [m] a wall's offset at its middle
  /// [m] the error at a wall's ends from its direction: the direction of a long wall seen
  /// along its length is known far better than that of a short one, so σ_α = this / (L/2),
  /// bounded to [minAngleSigmaDeg, maxAngleSigmaDeg].
  double endSigma = 0.02;
  double minAngleSigmaDeg = 0.05;
  double maxAngleSigmaDeg = 0.5;
  double endJitter = 0.05;  ///< [m] how far each end point may stop short or run on
  double missedShare = 0.1;
  int spurious = 3;
  double minLength = 0.5;  ///< [m] shorter clipped pieces are not mapped
};

/// The world pose (x, y, θ) of a coordinator's frame: its first robot's start, somewhere in
/// its area, any heading.
inline Eigen::Vector3d randomFrame(const Region &r, std::mt19937 &rng) {
  std::uniform_real_distribution<double> ux(r.x0 + 2, r.x1 - 2), uy(r.y0 + 2, r.y1 - 2), uh(-std::numbers::pi, std::numbers::pi);
  return {ux(rng), uy(rng), uh(rng)};
}

/// A line feature from its end points in the map frame, perturbed about its middle.
inline slam::SlamSnapshot::Line noisyLine(Eigen::Vector2d a, Eigen::Vector2d b, const NoiseModel &nm, std::mt19937 &rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const double len = (b - a).norm();
  const double sigmaA = std::clamp(nm.endSigma / (0.5 * len), nm.minAngleSigmaDeg * std::numbers::pi / 180.0,
                                   nm.maxAngleSigmaDeg * std::numbers::pi / 180.0);
  const Eigen::Vector2d mid = 0.5 * (a + b);
  const Eigen::Vector2d dir = (b - a) / len;
  Eigen::Vector2d n(-dir.y(), dir.x());
  if (n.dot(mid) < 0) n = -n;
  const double alpha = std::atan2(n.y(), n.x()) + sigmaA * g(rng);
  const Eigen::Vector2d n2(std::cos(alpha), std::sin(alpha));
  const Eigen::Vector2d onLine = mid + nm.perpendicularSigma * g(rng) * n;
  slam::SlamSnapshot::Line l;
  l.params << n2.dot(onLine), alpha;
  // Covariance of (offset at the middle, direction) carried to (ρ, α): ∂ρ/∂α = t·m.
  const Eigen::Vector2d t(-n2.y(), n2.x());
  Eigen::Matrix2d J;
  J << 1.0, t.dot(mid), 0.0, 1.0;
  l.covariance = J * Eigen::Vector2d(nm.perpendicularSigma * nm.perpendicularSigma, sigmaA * sigmaA).asDiagonal() * J.transpose();
  l.params = slam::LineModel::normalise(l.params);
  std::uniform_real_distribution<double> jitter(-nm.endJitter, nm.endJitter);
  slam::LineSegment s;
  s.a = a - dir * jitter(rng);
  s.b = b + dir * jitter(rng);
  l.segment = s.projectedOnto(l.params(0), l.params(1));
  l.observations = 20;
  return l;
}

/// The walls inside `region`, as a coordinator with its frame at `frame` (world) maps them.
inline slam::SlamSnapshot makeLocalMap(const std::vector<eval::Wall> &walls, const Region &region, const Eigen::Vector3d &frame,
                                       std::mt19937 &rng, const NoiseModel &nm = {}) {
  slam::SlamSnapshot map;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto toLocal = [&](const Eigen::Vector2d &w) {
    const Eigen::Vector3d p = slam::relativePose(frame, Eigen::Vector3d(w.x(), w.y(), 0.0));
    return Eigen::Vector2d(p.x(), p.y());
  };
  for (const auto &w : walls) {
    double t0 = 0.0, t1 = 1.0;
    const Eigen::Vector2d d = w.b - w.a;
    if (!clipSegmentToBox(w.a.x(), w.a.y(), d.x(), d.y(), region.x0, region.y0, region.x1, region.y1, t0, t1)) continue;
    if ((t1 - t0) * d.norm() < nm.minLength) continue;
    if (u(rng) < nm.missedShare) continue;
    auto l = noisyLine(toLocal(w.a + t0 * d), toLocal(w.a + t1 * d), nm, rng);
    l.id = int(map.lines.size());
    map.lines.push_back(l);
  }
  std::uniform_real_distribution<double> ux(region.x0, region.x1), uy(region.y0, region.y1), uh(-std::numbers::pi, std::numbers::pi),
      ul(0.3, 0.8);
  for (int i = 0; i < nm.spurious; ++i) {
    const Eigen::Vector2d c(ux(rng), uy(rng));
    const double h = uh(rng), len = ul(rng);
    const Eigen::Vector2d half = 0.5 * len * Eigen::Vector2d(std::cos(h), std::sin(h));
    auto l = noisyLine(toLocal(c - half), toLocal(c + half), nm, rng);
    l.id = int(map.lines.size());
    map.lines.push_back(l);
  }
  slam::SlamSnapshot::Robot r;
  r.id = 1;
  r.pose = slam::relativePose(frame, Eigen::Vector3d(0.5 * (region.x0 + region.x1), 0.5 * (region.y0 + region.y1), 0.3));
  r.covariance = Eigen::Vector3d(0.01, 0.01, 1e-4).asDiagonal();
  map.robots.push_back(r);
  return map;
}

/// Walls a coordinator of one of `regions` could have mapped: at least minLength inside.
inline std::vector<bool> wallsInRegions(const std::vector<eval::Wall> &walls, const std::vector<Region> &regions, double minLength) {
  std::vector<bool> seen(walls.size(), false);
  for (size_t i = 0; i < walls.size(); ++i)
    for (const auto &r : regions) {
      double t0 = 0.0, t1 = 1.0;
      const Eigen::Vector2d d = walls[i].b - walls[i].a;
      if (clipSegmentToBox(walls[i].a.x(), walls[i].a.y(), d.x(), d.y(), r.x0, r.y0, r.x1, r.y1, t0, t1) &&
          (t1 - t0) * d.norm() >= minLength)
        seen[i] = true;
    }
  return seen;
}

/// A map in the frame whose world pose is `frame`, against the true walls.
inline eval::MapFigures evaluateInWorld(const slam::SlamSnapshot &map, const Eigen::Vector3d &frame,
                                        const std::vector<eval::Wall> &walls, const std::vector<bool> &seen) {
  return eval::evaluateMap(transformSnapshot(map, frame), walls, seen, eval::MapMatchOptions{});
}

/// T, the pose of `other`'s frame in `reference`'s, from both world poses.
inline Eigen::Vector3d trueTransform(const Eigen::Vector3d &reference, const Eigen::Vector3d &other) {
  return slam::relativePose(reference, other);
}

}  // namespace cairn::globalmap::testing
