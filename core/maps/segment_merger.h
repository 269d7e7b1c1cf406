#pragma once
// Merges collinear, overlapping segments found by the Hough transform so each wall is
// one segment. Two segments join when their directions agree within the angle
// tolerance, they overlap or leave a gap ≤ maxGapPx along the line, and either
//  - they lie on the same edge (all end points within duplicateDistancePx of one line), or
//  - they are the two faces of one wall: at most maxWallThicknessPx apart with dark plan
//    pixels between them. Canny finds both faces of a drawn wall; in the default
//    WallFaces::MergeIntoCentreLine mode the pair becomes the wall's centre line.
//    WallFaces::KeepBoth keeps the pair (the faces a laser actually sees), each once.
// Walls thicker than maxWallThicknessPx always keep both faces.

#include <opencv2/core.hpp>

#include <vector>

namespace cairn::maps {

/// A segment in plan pixels (continuous: pixel (i, j) covers [i, i+1) × [j, j+1)).
struct PixelSegment {
  cv::Point2d a;
  cv::Point2d b;
  double length() const { return cv::norm(b - a); }
};

enum class WallFaces { MergeIntoCentreLine, KeepBoth };

struct SegmentMergeOptions {
  double angleToleranceDeg = 3.0;
  double duplicateDistancePx = 2.5;
  double maxWallThicknessPx = 24.0;
  double maxGapPx = 6.0;
  double minLengthPx = 25.0;  ///< merged segments shorter than this are dropped
  WallFaces wallFaces = WallFaces::MergeIntoCentreLine;
  int whiteThreshold = 128;  ///< plan gray ≥ this is free space (for the dark-between test)
};

class SegmentMerger {
 public:
  /// `plan` (CV_8UC1) is needed for merging wall faces; without it only duplicates merge.
  explicit SegmentMerger(SegmentMergeOptions options = {}, cv::Mat plan = {});
  std::vector<PixelSegment> merge(const std::vector<PixelSegment> &segments) const;

 private:
  struct Cluster;
  bool mergeable(const Cluster &a, const Cluster &b) const;
  bool darkBetween(const Cluster &a, double offsetB, double t0, double t1) const;

  SegmentMergeOptions options_;
  cv::Mat plan_;
};

}  // namespace cairn::maps
