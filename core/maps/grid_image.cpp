#include "maps/grid_image.h"

#include <opencv2/imgcodecs.hpp>

namespace cairn::maps {

cv::Mat gridToImage(const OccupancyGrid &grid, const GridImageValues &values) {
  cv::Mat image(grid.rows(), grid.cols(), CV_8UC1);
  for (int row = 0; row < grid.rows(); ++row) {
    uint8_t *out = image.ptr<uint8_t>(grid.rows() - 1 - row);
    for (int col = 0; col < grid.cols(); ++col) {
      const CellState s = grid.at(col, row);
      out[col] = s == CellState::Free ? values.free : s == CellState::Occupied ? values.occupied : values.unknown;
    }
  }
  return image;
}

MapStatus writeGridImage(const OccupancyGrid &grid, const std::string &path, const GridImageValues &values) {
  if (grid.empty()) return MapStatus::failure(path + ": the grid is empty");
  try {
    if (!cv::imwrite(path, gridToImage(grid, values))) return MapStatus::failure(path + ": cannot write the image");
  } catch (const cv::Exception &e) {
    // OpenCV throws for an extension it has no codec for.
    return MapStatus::failure(path + ": " + e.what());
  }
  return MapStatus::success();
}

}  // namespace cairn::maps
