#include "slam/plane_boundary.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cairn::slam {

namespace {

double cross2(const Eigen::Vector2d &o, const Eigen::Vector2d &a, const Eigen::Vector2d &b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

Eigen::Vector3d normalOf(const Eigen::Vector3d &p) {
  return {std::cos(p(1)) * std::sin(p(2)), std::sin(p(1)) * std::sin(p(2)), std::cos(p(2))};
}

std::vector<Eigen::Vector2d> project(const std::vector<Eigen::Vector3d> &poly, const Eigen::Vector3d &e1,
                                     const Eigen::Vector3d &e2) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(poly.size());
  for (const auto &p : poly) out.emplace_back(e1.dot(p), e2.dot(p));
  return out;
}

// Separated along one of a's edge normals?
bool separated(const std::vector<Eigen::Vector2d> &a, const std::vector<Eigen::Vector2d> &b, double tolerance) {
  for (size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector2d e = a[(i + 1) % a.size()] - a[i];
    const double len = e.norm();
    if (len < 1e-12) continue;
    const Eigen::Vector2d n(e.y() / len, -e.x() / len);
    double amin = std::numeric_limits<double>::infinity(), amax = -amin, bmin = amin, bmax = -amin;
    for (const auto &p : a) {
      amin = std::min(amin, n.dot(p));
      amax = std::max(amax, n.dot(p));
    }
    for (const auto &p : b) {
      bmin = std::min(bmin, n.dot(p));
      bmax = std::max(bmax, n.dot(p));
    }
    if (bmin > amax + tolerance || amin > bmax + tolerance) return true;
  }
  return false;
}

}  // namespace

void planeBasis(const Eigen::Vector3d &n, Eigen::Vector3d &e1, Eigen::Vector3d &e2) {
  const Eigen::Vector3d ref = std::abs(n.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  e1 = ref.cross(n).normalized();
  e2 = n.cross(e1);
}

std::vector<Eigen::Vector2d> convexHull2d(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(),
            [](const auto &a, const auto &b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {  // lower chain
    while (k >= 2 && cross2(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {  // upper chain
    while (k >= t && cross2(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

std::vector<Eigen::Vector3d> transformBoundary(const std::vector<Eigen::Vector3d> &poly, const Eigen::Vector3d &robot,
                                               double sensorHeight) {
  const double c = std::cos(robot(2)), s = std::sin(robot(2));
  std::vector<Eigen::Vector3d> out;
  out.reserve(poly.size());
  for (const auto &p : poly)
    out.emplace_back(robot(0) + c * p.x() - s * p.y(), robot(1) + s * p.x() + c * p.y(), sensorHeight + p.z());
  return out;
}

bool boundariesOverlap(const std::vector<Eigen::Vector3d> &a, const std::vector<Eigen::Vector3d> &b, const Eigen::Vector3d &plane,
                       double tolerance) {
  if (a.size() < 3 || b.size() < 3) return true;
  Eigen::Vector3d e1, e2;
  planeBasis(normalOf(plane), e1, e2);
  const auto pa = project(a, e1, e2), pb = project(b, e1, e2);
  return !separated(pa, pb, tolerance) && !separated(pb, pa, tolerance);
}

std::vector<Eigen::Vector3d> mergedBoundary(const std::vector<Eigen::Vector3d> &a, const std::vector<Eigen::Vector3d> &b,
                                            const Eigen::Vector3d &plane) {
  const Eigen::Vector3d n = normalOf(plane);
  Eigen::Vector3d e1, e2;
  planeBasis(n, e1, e2);
  auto pts = project(a, e1, e2);
  const auto pb = project(b, e1, e2);
  pts.insert(pts.end(), pb.begin(), pb.end());
  std::vector<Eigen::Vector3d> out;
  for (const auto &h : convexHull2d(std::move(pts))) out.push_back(plane(0) * n + h.x() * e1 + h.y() * e2);
  return out;
}

double boundaryArea(const std::vector<Eigen::Vector3d> &polygon, const Eigen::Vector3d &plane) {
  if (polygon.size() < 3) return 0.0;
  Eigen::Vector3d e1, e2;
  planeBasis(normalOf(plane), e1, e2);
  const auto p = project(polygon, e1, e2);
  double area = 0.0;
  for (size_t i = 0; i < p.size(); ++i) area += p[i].x() * p[(i + 1) % p.size()].y() - p[(i + 1) % p.size()].x() * p[i].y();
  return 0.5 * std::abs(area);
}

}  // namespace cairn::slam
