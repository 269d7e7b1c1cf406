#include "maps/line_map_segment.h"

#include <cmath>
#include <numbers>

namespace cairn::maps {

LineMapSegment LineMapSegment::fromEndPoints(WorldPoint a, WorldPoint b) {
  LineMapSegment s;
  s.start = a;
  s.end = b;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len = std::hypot(dx, dy);
  double nx = 1.0, ny = 0.0;
  if (len > 0.0) {
    nx = -dy / len;
    ny = dx / len;
  }
  double rho = nx * a.x + ny * a.y;
  if (rho < 0.0 || (rho == 0.0 && (nx < 0.0 || (nx == 0.0 && ny < 0.0)))) {
    rho = -rho;
    nx = -nx;
    ny = -ny;
  }
  s.rho = rho;
  s.theta = std::atan2(ny, nx);
  if (s.theta <= -std::numbers::pi) s.theta += 2.0 * std::numbers::pi;
  return s;
}

double LineMapSegment::length() const { return std::hypot(end.x - start.x, end.y - start.y); }

double LineMapSegment::signedDistance(WorldPoint p) const { return p.x * std::cos(theta) + p.y * std::sin(theta) - rho; }

}  // namespace cairn::maps
