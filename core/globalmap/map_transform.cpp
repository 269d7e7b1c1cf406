#include "globalmap/map_transform.h"

#include "slam/angle.h"
#include "slam/line_model.h"
#include "slam/pose_composition.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cairn::globalmap {

namespace {

Eigen::Matrix2d rotation(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R;
}

/// ∂(R p)/∂θ.
Eigen::Vector2d rotationDerivative(double theta, const Eigen::Vector2d &p) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {-s * p.x() - c * p.y(), c * p.x() - s * p.y()};
}

template <typename M>
bool finite(const M &m) {
  return m.allFinite();
}

template <int N>
bool positiveDefinite(const Eigen::Matrix<double, N, N> &C) {
  if (!C.allFinite()) return false;
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(0.5 * (C + C.transpose()));
  return llt.info() == Eigen::Success;
}

}  // namespace

Moved<2> moveLine(const Eigen::Vector3d &T, const Eigen::Vector2d &line) {
  // The same algebra as a robot's line measurement put into the map: T plays the robot.
  const auto g = slam::LineModel::inverse(T, line);
  Moved<2> m;
  m.params = g.feature;
  m.wrtFeature = g.Gz;
  m.wrtTransform = g.Gr;
  m.flipped = g.Gz(0, 0) < 0.0;
  return m;
}

Moved<2> movePoint(const Eigen::Vector3d &T, const Eigen::Vector2d &point) {
  Moved<2> m;
  const Eigen::Matrix2d R = rotation(T.z());
  m.params = R * point + T.head<2>();
  m.wrtFeature = R;
  m.wrtTransform.leftCols<2>().setIdentity();
  m.wrtTransform.col(2) = rotationDerivative(T.z(), point);
  return m;
}

Moved<3> movePlane(const Eigen::Vector3d &T, const Eigen::Vector3d &plane) {
  const double theta = plane(1) + T.z(), phi = plane(2);
  const double c = std::cos(theta), s = std::sin(theta), sp = std::sin(phi), cp = std::cos(phi);
  const double along = c * T.x() + s * T.y(), across = -s * T.x() + c * T.y();
  Moved<3> m;
  m.params << plane(0) + sp * along, theta, phi;
  m.wrtFeature << 1.0, sp * across, cp * along, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0;
  m.wrtTransform << sp * c, sp * s, sp * across, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;
  if (m.params(0) < 0.0) {  // the plane model's rule: ρ → −ρ, θ → θ + π, φ → π − φ
    m.params << -m.params(0), m.params(1) + std::numbers::pi, std::numbers::pi - phi;
    m.wrtFeature.row(0) *= -1.0;
    m.wrtTransform.row(0) *= -1.0;
    m.wrtFeature.row(2) *= -1.0;
    m.wrtTransform.row(2) *= -1.0;
    m.flipped = true;
  }
  m.params(1) = slam::normaliseAngle(m.params(1));
  return m;
}

Moved<3> movePose(const Eigen::Vector3d &T, const Eigen::Vector3d &pose) {
  Moved<3> m;
  m.params = slam::composePoses(T, pose);
  m.wrtFeature.setIdentity();
  m.wrtFeature.topLeftCorner<2, 2>() = rotation(T.z());
  m.wrtTransform.setIdentity();
  m.wrtTransform.block<2, 1>(0, 2) = rotationDerivative(T.z(), pose.head<2>());
  return m;
}

slam::SlamSnapshot transformSnapshot(const slam::SlamSnapshot &map, const Eigen::Vector3d &T,
                                     const Eigen::Matrix3d &transformCov) {
  slam::SlamSnapshot out = map;
  const Eigen::Matrix2d R = rotation(T.z());
  const Eigen::Vector2d t = T.head<2>();
  for (auto &l : out.lines) {
    const auto m = moveLine(T, l.params);
    l.params = m.params;
    l.covariance = movedCovariance<2>(m, l.covariance, transformCov);
    l.segment.a = R * l.segment.a + t;
    l.segment.b = R * l.segment.b + t;
  }
  for (auto &p : out.points) {
    const auto m = movePoint(T, p.position);
    p.position = m.params;
    p.covariance = movedCovariance<2>(m, p.covariance, transformCov);
  }
  const Eigen::Vector3d t3(T.x(), T.y(), 0.0);
  Eigen::Matrix3d R3 = Eigen::Matrix3d::Identity();
  R3.topLeftCorner<2, 2>() = R;
  for (auto &pl : out.planes) {
    const auto m = movePlane(T, pl.params);
    pl.params = m.params;
    pl.covariance = movedCovariance<3>(m, pl.covariance, transformCov);
    for (auto &v : pl.boundary) v = R3 * v + t3;
  }
  for (auto &r : out.robots) {
    const auto m = movePose(T, r.pose);
    r.pose = m.params;
    r.covariance = movedCovariance<3>(m, r.covariance, transformCov);
  }
  return out;
}

void composeUncertain(const Eigen::Vector3d &a, const Eigen::Matrix3d &covA, const Eigen::Vector3d &b,
                      const Eigen::Matrix3d &covB, Eigen::Vector3d &out, Eigen::Matrix3d &outCov) {
  const auto m = movePose(a, b);
  out = m.params;
  outCov = movedCovariance<3>(m, covB, covA);
}

LineResidual lineResidual(const Eigen::Vector2d &line, const Eigen::Vector2d &ref) {
  LineResidual out;
  const double dAlpha = slam::normaliseAngle(line(1) - ref(1));
  if (std::abs(dAlpha) <= std::numbers::pi / 2) {
    out.r << line(0) - ref(0), dAlpha;
  } else {
    out.r << -line(0) - ref(0), slam::normaliseAngle(line(1) + std::numbers::pi - ref(1));
    out.sign(0, 0) = -1.0;
  }
  return out;
}

double overlapAlong(const slam::LineSegment &ref, const slam::LineSegment &segment) {
  const double len = ref.length();
  if (!(len > 0.0)) return -std::numeric_limits<double>::infinity();
  const Eigen::Vector2d d = (ref.b - ref.a) / len;
  double m0 = d.dot(segment.a - ref.a), m1 = d.dot(segment.b - ref.a);
  if (m0 > m1) std::swap(m0, m1);
  return std::min(len, m1) - std::max(0.0, m0);
}

slam::SlamSnapshot sanitise(const slam::SlamSnapshot &map, SanitiseCounts *removed) {
  slam::SlamSnapshot out = map;
  SanitiseCounts n;
  std::erase_if(out.lines, [&](const slam::SlamSnapshot::Line &l) {
    const bool bad = !finite(l.params) || !positiveDefinite<2>(l.covariance) || !finite(l.segment.a) ||
                     !finite(l.segment.b) || !(l.segment.length() > 0.0);
    n.lines += bad;
    return bad;
  });
  std::erase_if(out.points, [&](const slam::SlamSnapshot::Point &p) {
    const bool bad = !finite(p.position) || !positiveDefinite<2>(p.covariance);
    n.points += bad;
    return bad;
  });
  std::erase_if(out.planes, [&](const slam::SlamSnapshot::Plane &p) {
    bool bad = !finite(p.params) || !positiveDefinite<3>(p.covariance);
    for (const auto &v : p.boundary) bad = bad || !finite(v);
    n.planes += bad;
    return bad;
  });
  std::erase_if(out.robots, [&](const slam::SlamSnapshot::Robot &r) {
    const bool bad = !finite(r.pose) || !finite(r.covariance);
    n.robots += bad;
    return bad;
  });
  if (removed) *removed = n;
  return out;
}

}  // namespace cairn::globalmap
