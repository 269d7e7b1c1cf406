#pragma once
// A line-map XML (SPEC §6, core/maps' line_map_format: the one reader of that format) as a
// PriorMap. The line map's frame has its origin at the plan image's centre; the filter's
// world frame is the plan's bottom-left corner (as sim::World::fromLineMap and the grids of
// resources/maps), so the walls are shifted by half the image size unless `centreFrame`.
// In cairn_slam_prior (cairn_slam itself does not link cairn_maps).

#include "slam/prior_map.h"

#include <optional>
#include <string>

namespace cairn::maps {
class LineMap;
}

namespace cairn::slam {

PriorMap priorMapFromLineMap(const maps::LineMap &map, bool centreFrame = false, PriorMapOptions options = {});

/// Errors (unreadable file, a broken LINE, no lines at all) name the file and the problem.
std::optional<PriorMap> loadPriorMap(const std::string &path, std::string *error, bool centreFrame = false,
                                     PriorMapOptions options = {});

}  // namespace cairn::slam
