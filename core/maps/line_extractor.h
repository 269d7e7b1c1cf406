#pragma once
// Line map from a floor plan (SPEC §6): grayscale → Gaussian blur → Canny (hysteresis,
// high > low) → probabilistic Hough → SegmentMerger (collinear overlapping segments and
// the two faces of a wall become one segment) → LineMap in the image-centre frame.

#include "maps/line_map.h"
#include "maps/map_result.h"
#include "maps/segment_merger.h"

#include <opencv2/core.hpp>

namespace cairn::maps {

struct LineExtractionOptions {
  double cmPerPixel = 1.0;  ///< plan scale; SPEC §6 calibrates plan pixels to cm
  int blurKernelPx = 5;     ///< odd; 1 turns the blur off
  double blurSigmaPx = 1.2;
  double cannyLowThreshold = 50.0;    ///< T2: weak edges kept next to strong ones
  double cannyHighThreshold = 150.0;  ///< T1 > T2: strong edges
  double houghRhoPx = 1.0;
  double houghThetaDeg = 1.0;
  int houghVotes = 30;
  double houghMinLengthPx = 25.0;
  double houghMaxGapPx = 5.0;
  SegmentMergeOptions merge;  ///< its minLengthPx drops short merged segments
};

/// `plan` is CV_8UC1 (see loadPlanImage). Errors name the bad option.
MapResult<LineMap> extractLineMap(const cv::Mat &plan, const LineExtractionOptions &options = {});
/// The stages before merging, for live previews: the Canny edge image and raw Hough segments.
struct LineExtractionStages {
  cv::Mat edges;
  std::vector<PixelSegment> houghSegments;
  std::vector<PixelSegment> mergedSegments;
};
MapResult<LineExtractionStages> extractLineStages(const cv::Mat &plan, const LineExtractionOptions &options = {});

}  // namespace cairn::maps
