#include "maps/line_extractor.h"

#include "maps/text_numbers.h"

#include <opencv2/imgproc.hpp>

#include <numbers>

namespace cairn::maps {

MapResult<LineExtractionStages> extractLineStages(const cv::Mat &plan, const LineExtractionOptions &o) {
  using Result = MapResult<LineExtractionStages>;
  if (plan.empty()) return Result::failure("plan: the image is empty");
  if (plan.type() != CV_8UC1) return Result::failure("plan: expected an 8-bit grayscale image");
  if (!(o.cmPerPixel > 0)) return Result::failure("cm per pixel: must be positive");
  if (o.blurKernelPx < 1 || o.blurKernelPx % 2 == 0)
    return Result::failure("blur: the kernel size must be odd and ≥ 1, got " + std::to_string(o.blurKernelPx));
  if (!(o.cannyLowThreshold >= 0) || !(o.cannyHighThreshold > o.cannyLowThreshold))
    return Result::failure("Canny: the high threshold (" + text::formatNumber(o.cannyHighThreshold) +
                           ") must be above the low one (" + text::formatNumber(o.cannyLowThreshold) + ")");
  if (!(o.houghRhoPx > 0) || !(o.houghThetaDeg > 0) || o.houghVotes < 1 || !(o.houghMinLengthPx >= 0) || !(o.houghMaxGapPx >= 0))
    return Result::failure("Hough: resolution, votes, minimum length and maximum gap must be positive");

  LineExtractionStages stages;
  cv::Mat blurred = plan;
  if (o.blurKernelPx > 1) cv::GaussianBlur(plan, blurred, cv::Size(o.blurKernelPx, o.blurKernelPx), o.blurSigmaPx);
  cv::Canny(blurred, stages.edges, o.cannyLowThreshold, o.cannyHighThreshold, 3, true);
  std::vector<cv::Vec4i> lines;
  cv::HoughLinesP(stages.edges, lines, o.houghRhoPx, o.houghThetaDeg * std::numbers::pi / 180.0, o.houghVotes, o.houghMinLengthPx,
                  o.houghMaxGapPx);
  stages.houghSegments.reserve(lines.size());
  // Hough returns pixel indices; +0.5 puts the points at pixel centres.
  for (const cv::Vec4i &l : lines) stages.houghSegments.push_back({{l[0] + 0.5, l[1] + 0.5}, {l[2] + 0.5, l[3] + 0.5}});
  stages.mergedSegments = SegmentMerger(o.merge, plan).merge(stages.houghSegments);
  return stages;
}

MapResult<LineMap> extractLineMap(const cv::Mat &plan, const LineExtractionOptions &options) {
  auto stages = extractLineStages(plan, options);
  if (!stages) return MapResult<LineMap>::failure(stages.error());
  LineMap map(plan.cols, plan.rows, options.cmPerPixel);
  for (const PixelSegment &s : stages->mergedSegments)
    map.add(LineMapSegment::fromEndPoints(map.pixelToFrame({s.a.x, s.a.y}), map.pixelToFrame({s.b.x, s.b.y})));
  return map;
}

}  // namespace cairn::maps
