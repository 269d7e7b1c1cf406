#pragma once
// Automatic occupancy grid from a floor plan (SPEC §6): plan → black/white, then per
// cell the percentage p of white pixels: p ≥ free → free; unknown ≤ p < free → unknown;
// p < unknown → occupied. A partial cell at the plan's right or top edge counts as a
// cell and is judged on the pixels it has. The plan's bottom-left corner sits at the
// origin, so the grid (y up) shows the plan the right way round.

#include "maps/map_result.h"
#include "maps/occupancy_grid.h"

#include <opencv2/core.hpp>

namespace cairn::maps {

struct AutomaticGridOptions {
  double cellWidthCm = 50.0;  ///< thesis Table 2.1 example: 50 × 50 cm
  double cellHeightCm = 50.0;
  double freePercent = 90.0;     ///< p ≥ this → free
  double unknownPercent = 50.0;  ///< this ≤ p < free → unknown; below → occupied
  double cmPerPixel = 1.0;       ///< plan scale
  int whiteThreshold = 128;      ///< gray ≥ this is white (free space)
  WorldPoint origin;             ///< world position of the plan's bottom-left corner, metres
};

/// Largest grid automaticGridFromPlan builds (one byte a cell: 400 MB), as the MAPINFO reader.
inline constexpr double kMaxAutomaticGridCells = 4.0e8;

/// `plan` is CV_8UC1 (see loadPlanImage). Errors name the bad option; a cell size or scale
/// that gives fewer than 1 × 1 or more than kMaxAutomaticGridCells cells is refused.
MapResult<OccupancyGrid> automaticGridFromPlan(const cv::Mat &plan, const AutomaticGridOptions &options = {});

}  // namespace cairn::maps
