#include "widgets/view3d/synthetic_office.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cairn::view3d::testing {

SyntheticOffice SyntheticOffice::rectangular(double width, double depth, int roomsPerSide) {
  SyntheticOffice o;
  o.minX = 0;
  o.minY = 0;
  o.maxX = width;
  o.maxY = depth;
  // Walls are 12 cm thick boxes: both faces and the ends, as a laser sees them.
  const auto wall = [&o](double x0, double y0, double x1, double y1) {
    const double t = 0.06;
    const Eigen::Vector2d a(x0, y0), b(x1, y1);
    const Eigen::Vector2d d = (b - a).normalized(), n(-d.y(), d.x());
    const Eigen::Vector2d a0 = a - t * d - t * n, a1 = a - t * d + t * n;
    const Eigen::Vector2d b0 = b + t * d - t * n, b1 = b + t * d + t * n;
    o.walls.push_back({a0, b0});
    o.walls.push_back({b1, a1});
    o.walls.push_back({b0, b1});
    o.walls.push_back({a1, a0});
  };
  wall(0, 0, width, 0);
  wall(width, 0, width, depth);
  wall(width, depth, 0, depth);
  wall(0, depth, 0, 0);
  const double corridor = std::min(2.0, depth / 4);
  const double y0 = depth / 2 - corridor / 2, y1 = depth / 2 + corridor / 2;
  const double room = width / roomsPerSide;
  const double door = std::min(0.9, room / 3);
  for (int i = 0; i < roomsPerSide; ++i) {
    const double xa = i * room, xb = (i + 1) * room;
    const double doorX = xa + room * 0.5;
    // Corridor walls with a door into each room, on both sides.
    for (double y : {y0, y1}) {
      wall(xa, y, doorX - door / 2, y);
      wall(doorX + door / 2, y, xb, y);
    }
    if (i > 0) {  // partitions between rooms
      wall(xa, 0, xa, y0);
      wall(xa, y1, xa, depth);
    }
  }
  return o;
}

double SyntheticOffice::cast(const Eigen::Vector2d &origin, double angle, double maxRange) const {
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  double best = std::numeric_limits<double>::infinity();
  for (const auto &w : walls) {
    const Eigen::Vector2d e = w.b - w.a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const Eigen::Vector2d f = w.a - origin;
    const double t = (f.x() * e.y() - f.y() * e.x()) / den;  // along the ray
    const double u = (f.x() * d.y() - f.y() * d.x()) / den;  // along the wall
    if (t > 1e-6 && u >= 0 && u <= 1) best = std::min(best, t);
  }
  return best <= maxRange ? best : std::numeric_limits<double>::quiet_NaN();
}

LaserScan SyntheticOffice::scan(uint8_t robot, const Eigen::Vector3d &pose, int beams, double fieldOfView, double maxRange,
                                uint16_t scanId) const {
  LaserScan s;
  s.robot = robot;
  s.scanId = scanId;
  s.angleMin = -fieldOfView / 2;
  s.angleStep = beams > 1 ? fieldOfView / (beams - 1) : 0.0;
  s.ranges.resize(static_cast<std::size_t>(beams));
  for (int i = 0; i < beams; ++i)
    s.ranges[static_cast<std::size_t>(i)] = cast(pose.head<2>(), pose(2) + s.angleMin + i * s.angleStep, maxRange);
  return s;
}

FloorGrid SyntheticOffice::grid(double cellSize) const {
  FloorGrid g;
  const double margin = 1.0;
  g.cellSize = cellSize;
  g.originX = minX - margin;
  g.originY = minY - margin;
  g.width = static_cast<int>(std::ceil((maxX - minX + 2 * margin) / cellSize));
  g.height = static_cast<int>(std::ceil((maxY - minY + 2 * margin) / cellSize));
  g.cells.assign(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height), -1);
  for (int j = 0; j < g.height; ++j) {
    for (int i = 0; i < g.width; ++i) {
      const double x = g.originX + (i + 0.5) * cellSize, y = g.originY + (j + 0.5) * cellSize;
      if (x > minX && x < maxX && y > minY && y < maxY)
        g.cells[static_cast<std::size_t>(j) * static_cast<std::size_t>(g.width) + static_cast<std::size_t>(i)] = 0;
    }
  }
  for (const auto &w : walls) {
    const double length = (w.b - w.a).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / (cellSize / 2))));
    for (int k = 0; k <= steps; ++k) {
      const Eigen::Vector2d p = w.a + (w.b - w.a) * (static_cast<double>(k) / steps);
      const int i = static_cast<int>(std::floor((p.x() - g.originX) / cellSize));
      const int j = static_cast<int>(std::floor((p.y() - g.originY) / cellSize));
      if (i >= 0 && j >= 0 && i < g.width && j < g.height)
        g.cells[static_cast<std::size_t>(j) * static_cast<std::size_t>(g.width) + static_cast<std::size_t>(i)] = 100;
    }
  }
  return g;
}

Eigen::Vector3d loopPose(double x0, double y0, double x1, double y1, double s) {
  const double w = x1 - x0, h = y1 - y0;
  const double perimeter = 2 * (w + h);
  s = std::fmod(s, perimeter);
  if (s < 0) s += perimeter;
  if (s < w) return {x0 + s, y0, 0.0};
  s -= w;
  if (s < h) return {x1, y0 + s, std::numbers::pi / 2};
  s -= h;
  if (s < w) return {x1 - s, y1, std::numbers::pi};
  s -= w;
  return {x0, y1 - s, -std::numbers::pi / 2};
}

}  // namespace cairn::view3d::testing
