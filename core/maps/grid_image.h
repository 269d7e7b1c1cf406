#pragma once
// Grids as 8-bit images, the top image row being the grid's highest row (north up), with
// ROS map_saver's trinary values: free 254, occupied 0, unknown 205. Used by the
// map_server writer and the PNG export.

#include "maps/map_result.h"
#include "maps/occupancy_grid.h"

#include <opencv2/core.hpp>

#include <string>

namespace cairn::maps {

struct GridImageValues {
  uint8_t free = 254;
  uint8_t occupied = 0;
  uint8_t unknown = 205;
};

/// One pixel per cell, CV_8UC1.
cv::Mat gridToImage(const OccupancyGrid &grid, const GridImageValues &values = {});
/// PNG export; the path's extension picks the codec (.png, .pgm, .bmp …).
MapStatus writeGridImage(const OccupancyGrid &grid, const std::string &path, const GridImageValues &values = {});

}  // namespace cairn::maps
