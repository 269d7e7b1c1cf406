#include "maps/planning_grid.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace cairn::maps {

PlanningGrid::PlanningGrid(int sizeX, int sizeY, int sizeZ)
    : sizeX_(std::max(sizeX, 0)), sizeY_(std::max(sizeY, 0)), sizeZ_(std::max(sizeZ, 0)) {
  if (sizeX_ == 0 || sizeY_ == 0 || sizeZ_ == 0) sizeX_ = sizeY_ = sizeZ_ = 0;
  blocked_.assign(static_cast<std::size_t>(sizeX_) * static_cast<std::size_t>(sizeY_) * static_cast<std::size_t>(sizeZ_), 0);
}

GridCell PlanningGrid::cellOfIndex(std::size_t i) const {
  const std::size_t sx = static_cast<std::size_t>(sizeX_), sy = static_cast<std::size_t>(sizeY_);
  return {static_cast<int>(i % sx), static_cast<int>((i / sx) % sy), static_cast<int>(i / (sx * sy))};
}

PlanningGrid planningGridFromOccupancy(const OccupancyGrid &grid, const PlanningGridOptions &options) {
  PlanningGrid out(grid.cols(), grid.rows(), 1);
  if (out.empty()) return out;
  cv::Mat blocked(grid.rows(), grid.cols(), CV_8UC1);
  for (int r = 0; r < grid.rows(); ++r) {
    uint8_t *row = blocked.ptr<uint8_t>(r);
    for (int c = 0; c < grid.cols(); ++c) {
      const CellState s = grid.at(c, r);
      row[c] = (s == CellState::Occupied || (s == CellState::Unknown && !options.unknownIsTraversable)) ? 1 : 0;
    }
  }
  const double r = options.robotRadiusMetres;
  if (r > 0) {
    // Kernel: offsets (i, j) whose cell's nearest point lies within r of the centre cell's centre.
    const int hx = static_cast<int>(std::ceil(r / grid.cellWidth() + 0.5)),
              hy = static_cast<int>(std::ceil(r / grid.cellHeight() + 0.5));
    cv::Mat kernel(2 * hy + 1, 2 * hx + 1, CV_8UC1, cv::Scalar(0));
    for (int j = -hy; j <= hy; ++j) {
      for (int i = -hx; i <= hx; ++i) {
        const double dx = std::max(std::abs(i) - 0.5, 0.0) * grid.cellWidth(),
                     dy = std::max(std::abs(j) - 0.5, 0.0) * grid.cellHeight();
        if (std::hypot(dx, dy) < r) kernel.at<uint8_t>(j + hy, i + hx) = 1;
      }
    }
    cv::dilate(blocked, blocked, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  auto &mask = out.blockedMask();
  for (int y = 0; y < grid.rows(); ++y)
    std::copy_n(blocked.ptr<uint8_t>(y), grid.cols(), mask.begin() + static_cast<std::ptrdiff_t>(y) * grid.cols());
  return out;
}

}  // namespace cairn::maps
