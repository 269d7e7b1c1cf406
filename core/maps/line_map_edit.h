#pragma once
// Hand edits of a line map for the editor (issue 7): picking the segment under the
// cursor, moving one, joining two into one wall. Every result is a LineMapSegment with
// ρ, θ refitted from its end points, so an edited map is written as consistently as an
// extracted one (line_map_format.h checks the end points lie on the line).

#include "maps/line_map.h"

namespace cairn::maps {

/// Distance in metres from p to the segment (to the nearer end point beyond its ends).
double distanceToSegment(const LineMapSegment &segment, WorldPoint p);
/// The segment nearest to p within maxDistance metres, or −1.
int nearestSegment(const LineMap &map, WorldPoint p, double maxDistance);
/// One segment between the two end points of a and b farthest apart.
LineMapSegment joinSegments(const LineMapSegment &a, const LineMapSegment &b);
/// The segment shifted by (dx, dy) metres.
LineMapSegment movedSegment(const LineMapSegment &segment, double dx, double dy);

}  // namespace cairn::maps
