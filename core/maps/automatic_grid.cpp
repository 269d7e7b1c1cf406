#include "maps/automatic_grid.h"

#include "maps/text_numbers.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace cairn::maps {

MapResult<OccupancyGrid> automaticGridFromPlan(const cv::Mat &plan, const AutomaticGridOptions &o) {
  using Result = MapResult<OccupancyGrid>;
  if (plan.empty()) return Result::failure("plan: the image is empty");
  if (plan.type() != CV_8UC1) return Result::failure("plan: expected an 8-bit grayscale image");
  if (!(o.cellWidthCm > 0) || !(o.cellHeightCm > 0))
    return Result::failure("cell size: width and height must be positive centimetres");
  if (!(o.cmPerPixel > 0)) return Result::failure("cm per pixel: must be positive");
  if (!(o.freePercent >= 0 && o.freePercent <= 100))
    return Result::failure("free threshold: must be 0–100 %, got " + text::formatNumber(o.freePercent));
  if (!(o.unknownPercent >= 0 && o.unknownPercent <= 100))
    return Result::failure("unknown threshold: must be 0–100 %, got " + text::formatNumber(o.unknownPercent));
  if (o.unknownPercent > o.freePercent)
    return Result::failure("thresholds: the unknown threshold (" + text::formatNumber(o.unknownPercent) +
                           " %) is above the free threshold (" + text::formatNumber(o.freePercent) + " %)");

  if (!std::isfinite(o.cellWidthCm) || !std::isfinite(o.cellHeightCm) || !std::isfinite(o.cmPerPixel))
    return Result::failure("cell size and cm per pixel: must be finite numbers");

  // Counted in double before any int conversion: an absurd cell size or scale must give an
  // error, not 0 columns (an out-of-bounds write below) or an int overflow.
  const double widthCm = plan.cols * o.cmPerPixel, heightCm = plan.rows * o.cmPerPixel;
  const double colsD = std::ceil(widthCm / o.cellWidthCm - 1e-9), rowsD = std::ceil(heightCm / o.cellHeightCm - 1e-9);
  if (!(colsD >= 1) || !(rowsD >= 1))
    return Result::failure("cell size: a " + text::formatNumber(o.cellWidthCm) + " x " + text::formatNumber(o.cellHeightCm) +
                           " cm cell on a " + text::formatNumber(widthCm) + " x " + text::formatNumber(heightCm) +
                           " cm plan gives no whole cell (check --cell and --cm-per-px)");
  if (colsD * rowsD > kMaxAutomaticGridCells)
    return Result::failure("cell size: the grid would have " + text::formatNumber(colsD) + " x " + text::formatNumber(rowsD) +
                           " cells, more than " + text::formatNumber(kMaxAutomaticGridCells) + " (check --cell and --cm-per-px)");
  const int cols = static_cast<int>(colsD), rows = static_cast<int>(rowsD);

  // Each pixel goes to the cell holding its centre; the column map is computed once.
  std::vector<int> cellCol(static_cast<std::size_t>(plan.cols));
  for (int x = 0; x < plan.cols; ++x)
    cellCol[static_cast<std::size_t>(x)] = std::min(cols - 1, static_cast<int>((x + 0.5) * o.cmPerPixel / o.cellWidthCm));
  std::vector<uint32_t> white(static_cast<std::size_t>(cols)), total(static_cast<std::size_t>(cols));

  OccupancyGrid grid(cols, rows, o.cellWidthCm / 100.0, o.cellHeightCm / 100.0, o.origin, CellState::Unknown);
  grid.setExtent(widthCm / 100.0, heightCm / 100.0);
  const uint8_t threshold = static_cast<uint8_t>(std::clamp(o.whiteThreshold, 0, 255));

  auto flush = [&](int row) {
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(c);
      CellState s = CellState::Unknown;  // a cell no pixel centre falls in stays unknown
      if (total[i] > 0) {
        const double p = 100.0 * white[i] / total[i];
        s = p >= o.freePercent ? CellState::Free : p >= o.unknownPercent ? CellState::Unknown : CellState::Occupied;
      }
      grid.set(c, row, s);
      white[i] = total[i] = 0;
    }
  };

  int currentRow = -1;
  // Walk the plan bottom-up so grid rows complete one after another.
  for (int y = plan.rows - 1; y >= 0; --y) {
    const int row = std::min(rows - 1, static_cast<int>((plan.rows - 1 - y + 0.5) * o.cmPerPixel / o.cellHeightCm));
    if (row != currentRow) {
      if (currentRow >= 0) flush(currentRow);
      currentRow = row;
    }
    const uint8_t *px = plan.ptr<uint8_t>(y);
    for (int x = 0; x < plan.cols; ++x) {
      const std::size_t c = static_cast<std::size_t>(cellCol[static_cast<std::size_t>(x)]);
      white[c] += px[x] >= threshold;
      ++total[c];
    }
  }
  if (currentRow >= 0) flush(currentRow);
  return grid;
}

}  // namespace cairn::maps
