#pragma once
// A line feature map extracted from a floor plan (SPEC §6): walls as segments in a frame
// whose origin is the plan image's centre, x to the right, y up, in metres (the scale
// converts plan pixels). The image size and scale are kept so segments can be drawn
// back over the plan. File format: line_map_format.h.

#include "maps/line_map_segment.h"

#include <vector>

namespace cairn::maps {

/// A point in plan-image pixels: u right, v down, pixel (i, j) covers [i, i+1) × [j, j+1).
struct PlanPixel {
  double u = 0.0;
  double v = 0.0;
};

class LineMap {
 public:
  LineMap() = default;
  LineMap(int imageWidth, int imageHeight, double cmPerPixel);

  int imageWidth() const { return imageWidth_; }
  int imageHeight() const { return imageHeight_; }
  double cmPerPixel() const { return cmPerPixel_; }

  const std::vector<LineMapSegment> &segments() const { return segments_; }
  std::vector<LineMapSegment> &segments() { return segments_; }
  void add(const LineMapSegment &s) { segments_.push_back(s); }

  WorldPoint pixelToFrame(PlanPixel p) const;
  /// The image centre seen from its lower-left corner [m]. The map's frame is centred on the
  /// image; worlds and scenarios (sim::World) put their origin at the corner: add this to a
  /// map point to get world coordinates.
  WorldPoint cornerFrameOffset() const { return {imageWidth_ * cmPerPixel_ / 200.0, imageHeight_ * cmPerPixel_ / 200.0}; }
  PlanPixel frameToPixel(WorldPoint p) const;

  bool operator==(const LineMap &) const = default;

 private:
  int imageWidth_ = 0;
  int imageHeight_ = 0;
  double cmPerPixel_ = 1.0;
  std::vector<LineMapSegment> segments_;
};

}  // namespace cairn::maps
