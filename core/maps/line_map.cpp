#include "maps/line_map.h"

namespace cairn::maps {

LineMap::LineMap(int imageWidth, int imageHeight, double cmPerPixel)
    : imageWidth_(imageWidth), imageHeight_(imageHeight), cmPerPixel_(cmPerPixel) {}

WorldPoint LineMap::pixelToFrame(PlanPixel p) const {
  const double metresPerPixel = cmPerPixel_ / 100.0;
  return {(p.u - imageWidth_ / 2.0) * metresPerPixel, (imageHeight_ / 2.0 - p.v) * metresPerPixel};
}

PlanPixel LineMap::frameToPixel(WorldPoint p) const {
  const double pixelsPerMetre = 100.0 / cmPerPixel_;
  return {p.x * pixelsPerMetre + imageWidth_ / 2.0, imageHeight_ / 2.0 - p.y * pixelsPerMetre};
}

}  // namespace cairn::maps
