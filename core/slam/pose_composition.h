#pragma once
// SE(2) pose composition (x, y, θ) in one place, for every layer that puts a pose given in
// one frame into another: dead reckoning into the world by a start pose, a SLAM pose moved
// on by a dead-reckoning delta, a map→odometry correction, waypoints sent in a robot's
// odometry frame. Header only; angles normalised to (−π, π] as everywhere in SLAM.

#include "slam/angle.h"

#include <Eigen/Core>

#include <cmath>

namespace cairn::slam {

/// a ⊕ b: pose b, given in the frame of pose a, in a's parent frame.
inline Eigen::Vector3d composePoses(const Eigen::Vector3d &a, const Eigen::Vector3d &b) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  return {a.x() + c * b.x() - s * b.y(), a.y() + s * b.x() + c * b.y(), normaliseAngle(a.z() + b.z())};
}

/// a⁻¹: the parent frame's origin seen from pose a.
inline Eigen::Vector3d invertPose(const Eigen::Vector3d &a) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  return {-c * a.x() - s * a.y(), s * a.x() - c * a.y(), normaliseAngle(-a.z())};
}

/// a⁻¹ ⊕ b (b ⊖ a): pose b seen from pose a.
inline Eigen::Vector3d relativePose(const Eigen::Vector3d &a, const Eigen::Vector3d &b) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  return {c * dx + s * dy, -s * dx + c * dy, normaliseAngle(b.z() - a.z())};
}

}  // namespace cairn::slam
