#include "runtime/map_frame.h"

#include "slam/angle.h"
#include "maps/line_map_format.h"

#include <QString>

#include <cmath>
#include <limits>

namespace cairn::runtime {

Eigen::Vector2d originAwayFromWalls(const WallSegments &walls) {
  if (walls.empty()) return Eigen::Vector2d::Zero();
  Eigen::Vector2d lo = walls.front().first, hi = lo;
  for (const auto &[a, b] : walls) {
    lo = lo.cwiseMin(a).cwiseMin(b);
    hi = hi.cwiseMax(a).cwiseMax(b);
  }
  Eigen::Vector2d best = (lo + hi) / 2.0;
  double bestClearance = -1.0;
  const double step = std::max((hi - lo).maxCoeff() / 200.0, 0.05);
  for (double x = lo.x(); x <= hi.x(); x += step)
    for (double y = lo.y(); y <= hi.y(); y += step) {
      double clearance = std::numeric_limits<double>::infinity();
      for (const auto &[a, b] : walls) {
        const Eigen::Vector2d d = b - a;
        const double n = d.norm();
        if (n < 1e-9) continue;
        clearance = std::min(clearance, std::abs(d.x() * (y - a.y()) - d.y() * (x - a.x())) / n);
      }
      if (clearance > bestClearance) {
        bestClearance = clearance;
        best = {x, y};
      }
    }
  return best;
}

WallSegments wallsOfLineMapFile(const QString &path) {
  WallSegments walls;
  const auto map = maps::readLineMapFile(path.toStdString());
  if (!map) return walls;
  const Eigen::Vector2d shift(map->cornerFrameOffset().x, map->cornerFrameOffset().y);
  for (const auto &w : map->segments())
    walls.push_back({Eigen::Vector2d(w.start.x, w.start.y) + shift, Eigen::Vector2d(w.end.x, w.end.y) + shift});
  return walls;
}

namespace {

void lineToWorld(slam::SlamSnapshot::Line &l, const Eigen::Vector2d &o) {
  const double alpha = l.params(1);
  double rho = l.params(0) + o.x() * std::cos(alpha) + o.y() * std::sin(alpha);
  Eigen::Matrix2d J;
  J << 1.0, -o.x() * std::sin(alpha) + o.y() * std::cos(alpha), 0.0, 1.0;
  double a = alpha;
  if (rho < 0) {  // keep ρ ≥ 0: the same line with the opposite normal
    rho = -rho;
    a = slam::normaliseAngle(alpha + M_PI);
    J.row(0) *= -1.0;
  }
  l.params = Eigen::Vector2d(rho, a);
  l.covariance = J * l.covariance * J.transpose();
  l.segment.a += o;
  l.segment.b += o;
}

// ρ grows by the origin's projection on the normal n = (cos θ sin φ, sin θ sin φ, cos φ);
// the boundary moves with the origin.
void planeToWorld(slam::SlamSnapshot::Plane &p, const Eigen::Vector2d &o) {
  const double th = p.params(1), ph = p.params(2);
  const double along = o.x() * std::cos(th) + o.y() * std::sin(th);
  double rho = p.params(0) + std::sin(ph) * along;
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J(0, 1) = std::sin(ph) * (-o.x() * std::sin(th) + o.y() * std::cos(th));
  J(0, 2) = std::cos(ph) * along;
  double t = th, f = ph;
  if (rho < 0) {  // keep ρ ≥ 0: the same plane with the opposite normal
    rho = -rho;
    t = slam::normaliseAngle(th + M_PI);
    f = M_PI - ph;
    J.row(0) *= -1.0;
    J.row(2) *= -1.0;
  }
  p.params = Eigen::Vector3d(rho, t, f);
  p.covariance = J * p.covariance * J.transpose();
  for (auto &b : p.boundary) b.head<2>() += o;
}

}  // namespace

slam::SlamSnapshot toWorldFrame(const slam::SlamSnapshot &filterFrame, const Eigen::Vector2d &origin) {
  slam::SlamSnapshot snapshot = filterFrame;
  if (origin.isZero()) return snapshot;
  for (auto &r : snapshot.robots) r.pose.head<2>() += origin;
  for (auto &p : snapshot.points) p.position += origin;
  for (auto &l : snapshot.lines) lineToWorld(l, origin);
  for (auto &p : snapshot.planes) planeToWorld(p, origin);
  return snapshot;
}

}  // namespace cairn::runtime
