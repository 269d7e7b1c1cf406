#pragma once
// One wall of a line map: the infinite line in Hessian normal form
// x·cos θ + y·sin θ = ρ (ρ ≥ 0, θ ∈ (−π, π], as the SLAM core's LineModel) and the
// visible extent as two end points. Metres, in the line map's frame (see line_map.h).

#include "maps/occupancy_grid.h"

namespace cairn::maps {

struct LineMapSegment {
  double rho = 0.0;    ///< metres, ≥ 0
  double theta = 0.0;  ///< radians, direction of the normal from the frame origin
  WorldPoint start;    ///< metres
  WorldPoint end;      ///< metres

  /// ρ, θ from the end points; a zero-length segment gets θ = 0, ρ = |x|.
  static LineMapSegment fromEndPoints(WorldPoint start, WorldPoint end);
  double length() const;
  /// Signed distance of p from the line (positive on the side the normal points to).
  double signedDistance(WorldPoint p) const;
  bool operator==(const LineMapSegment &) const = default;
};

}  // namespace cairn::maps
