#pragma once
// Cuts a segment to an axis-aligned box (Liang–Barsky): the online grid clips rays to its
// cells with it, the 2D map clips features to the view. Plain C++.

#include <algorithm>
#include <utility>

namespace cairn {

/// The segment (x, y) + t·(dx, dy), t in [t0, t1], cut to x in [xMin, xMax), y in [yMin, yMax):
/// narrows [t0, t1] and returns false when nothing of it lies inside.
inline bool clipSegmentToBox(double x, double y, double dx, double dy, double xMin, double yMin, double xMax, double yMax,
                             double &t0, double &t1) {
  auto clip = [&](double p, double d, double lo, double hi) {
    if (d == 0.0) return p >= lo && p < hi;
    double a = (lo - p) / d, b = (hi - p) / d;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 < t1;
  };
  return t1 > 0.0 && clip(x, dx, xMin, xMax) && clip(y, dy, yMin, yMax);
}

}  // namespace cairn
