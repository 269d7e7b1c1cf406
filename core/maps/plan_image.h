#pragma once
// Loading building floor plans (PNG, JPEG, BMP, TIFF, PGM …) as 8-bit grayscale for the
// automatic grid and the line extractor. Plan pixel (u, v), v down, covers
// [u, u+1) × [v, v+1); the scale is centimetres per pixel (SPEC §6: "plan pixels
// calibrated to cm", so 1 cm per pixel unless told otherwise).

#include "maps/map_result.h"

#include <opencv2/core.hpp>

#include <string>

namespace cairn::maps {

/// CV_8UC1; colour and 16-bit plans are converted. Errors name the file and the problem.
MapResult<cv::Mat> loadPlanImage(const std::string &path);
/// Any 1/3/4-channel 8- or 16-bit image → CV_8UC1, or an empty Mat if it cannot be.
cv::Mat toGrayscale8(const cv::Mat &image);

}  // namespace cairn::maps
