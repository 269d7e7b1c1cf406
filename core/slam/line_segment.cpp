#include "slam/line_segment.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace cairn::slam {

double LineSegment::projectionParameter(const Eigen::Vector2d &c) const {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return (c - a).squaredNorm() <= 0.0 ? 0.0 : -1.0;
  return (c - a).dot(ab) / len2;
}

bool LineSegment::projectsInside(const Eigen::Vector2d &c, double tolerance) const {
  const double len = length();
  const double slack = len > 0.0 ? tolerance / len : 0.0;
  const double u = projectionParameter(c);
  return u >= -slack && u <= 1.0 + slack;
}

bool LineSegment::overlaps(const LineSegment &other, double tolerance) const {
  return projectsInside(other.a, tolerance) || projectsInside(other.b, tolerance) || other.projectsInside(a, tolerance) ||
         other.projectsInside(b, tolerance);
}

LineSegment LineSegment::projectedOnto(double rho, double alpha) const {
  const Eigen::Vector2d normal(std::cos(alpha), std::sin(alpha));
  const Eigen::Vector2d foot = rho * normal;
  const Eigen::Vector2d dir(-normal(1), normal(0));
  LineSegment s;
  s.a = foot + dir * dir.dot(a - foot);
  s.b = foot + dir * dir.dot(b - foot);
  return s;
}

LineSegment LineSegment::merged(const LineSegment &first, const LineSegment &second, double rho, double alpha) {
  const Eigen::Vector2d normal(std::cos(alpha), std::sin(alpha));
  const Eigen::Vector2d foot = rho * normal;
  const Eigen::Vector2d dir(-normal(1), normal(0));
  const std::array<double, 4> t = {dir.dot(first.a - foot), dir.dot(first.b - foot), dir.dot(second.a - foot),
                                   dir.dot(second.b - foot)};
  const auto [lo, hi] = std::minmax_element(t.begin(), t.end());
  LineSegment s;
  s.a = foot + dir * *lo;
  s.b = foot + dir * *hi;
  return s;
}

LineSegment LineSegment::transformed(const Eigen::Vector3d &pose) const {
  const double c = std::cos(pose(2));
  const double s = std::sin(pose(2));
  Eigen::Matrix2d Rm;
  Rm << c, -s, s, c;
  LineSegment out;
  out.a = Rm * a + pose.head<2>();
  out.b = Rm * b + pose.head<2>();
  return out;
}

}  // namespace cairn::slam
