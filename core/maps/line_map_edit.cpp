#include "maps/line_map_edit.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace cairn::maps {

double distanceToSegment(const LineMapSegment &s, WorldPoint p) {
  const double dx = s.end.x - s.start.x, dy = s.end.y - s.start.y;
  const double length2 = dx * dx + dy * dy;
  const double t = length2 > 0 ? std::clamp(((p.x - s.start.x) * dx + (p.y - s.start.y) * dy) / length2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - (s.start.x + t * dx), p.y - (s.start.y + t * dy));
}

int nearestSegment(const LineMap &map, WorldPoint p, double maxDistance) {
  int best = -1;
  double bestDistance = maxDistance;
  for (std::size_t i = 0; i < map.segments().size(); ++i) {
    const double d = distanceToSegment(map.segments()[i], p);
    if (d <= bestDistance) {
      bestDistance = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

LineMapSegment joinSegments(const LineMapSegment &a, const LineMapSegment &b) {
  const std::array<WorldPoint, 4> ends{a.start, a.end, b.start, b.end};
  std::size_t bi = 0, bj = 1;
  double best = -1;
  for (std::size_t i = 0; i < ends.size(); ++i)
    for (std::size_t j = i + 1; j < ends.size(); ++j) {
      const double d = std::hypot(ends[j].x - ends[i].x, ends[j].y - ends[i].y);
      if (d > best) {
        best = d;
        bi = i;
        bj = j;
      }
    }
  return LineMapSegment::fromEndPoints(ends[bi], ends[bj]);
}

LineMapSegment movedSegment(const LineMapSegment &s, double dx, double dy) {
  return LineMapSegment::fromEndPoints({s.start.x + dx, s.start.y + dy}, {s.end.x + dx, s.end.y + dy});
}

}  // namespace cairn::maps
