#pragma once
// A synthetic world for the 3D view's tests, benchmark and demo: rectangular rooms of wall
// segments, a ray-cast laser, robots driving loops, and the occupancy grid of the walls.

#include "protocol/laser_scan_assembler.h"
#include "widgets/view3d/scene_types.h"

#include <Eigen/Core>

#include <vector>

namespace cairn::view3d::testing {

struct Wall {
  Eigen::Vector2d a, b;
};

struct SyntheticOffice {
  std::vector<Wall> walls;
  double minX = 0, minY = 0, maxX = 0, maxY = 0;

  /// A rectangular office `width` × `depth` metres from (0, 0): outer walls, a corridor
  /// along y = depth/2 with rooms either side, a door gap into every room. Every wall is
  /// a 12 cm thick box (four segments: both faces and the ends).
  static SyntheticOffice rectangular(double width, double depth, int roomsPerSide);

  /// First hit of a ray, or NaN beyond maxRange.
  double cast(const Eigen::Vector2d &origin, double angle, double maxRange) const;
  /// A scan from a robot at `pose` with the laser at its origin.
  LaserScan scan(uint8_t robot, const Eigen::Vector3d &pose, int beams, double fieldOfView, double maxRange,
                 uint16_t scanId = 0) const;
  /// The walls rasterised: occupied cells on walls, free inside the outline, unknown outside.
  FloorGrid grid(double cellSize) const;
};

/// A pose on a rounded-rectangle loop inside [x0, x1] × [y0, y1], at arc length s.
Eigen::Vector3d loopPose(double x0, double y0, double x1, double y1, double s);

}  // namespace cairn::view3d::testing
