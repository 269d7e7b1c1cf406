#include "maps/plan_image.h"

#include "maps/image_header.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>

namespace cairn::maps {

cv::Mat toGrayscale8(const cv::Mat &image) {
  if (image.empty()) return {};
  cv::Mat eight;
  if (image.depth() == CV_8U)
    eight = image;
  else if (image.depth() == CV_16U)
    image.convertTo(eight, CV_8U, 1.0 / 257.0);
  else
    return {};
  cv::Mat gray;
  switch (eight.channels()) {
    case 1: gray = eight; break;
    case 3: cv::cvtColor(eight, gray, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(eight, gray, cv::COLOR_BGRA2GRAY); break;
    default: return {};
  }
  return gray;
}

MapResult<cv::Mat> loadPlanImage(const std::string &path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return MapResult<cv::Mat>::failure(path + ": no such file");
  std::string why;
  if (readImageHeader(path, &why).format.empty()) return MapResult<cv::Mat>::failure(path + ": " + why);
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception &e) { return MapResult<cv::Mat>::failure(path + ": " + e.what()); }
  if (image.empty()) return MapResult<cv::Mat>::failure(path + ": not an image OpenCV can read (PNG, JPEG, BMP, TIFF, PGM)");
  cv::Mat gray = toGrayscale8(image);
  if (gray.empty()) return MapResult<cv::Mat>::failure(path + ": unsupported pixel format (need 8- or 16-bit gray, RGB or RGBA)");
  return gray;
}

}  // namespace cairn::maps
