#pragma once
// Line-map XML, read by the localization module at start-up (SPEC §6):
//
//   <?xml version="1.0" encoding="UTF-8"?>
//   <LINEMAP version="1">
//     <FRAME origin="image-centre" units="m" imageWidth="800" imageHeight="600" cmPerPixel="1"/>
//     <LINE rho="2.5" theta="1.5707963267948966" x1="-3.4" y1="2.5" x2="3.4" y2="2.5"/>
//     …
//   </LINEMAP>
//
// FRAME: the origin is the plan image's centre, x right, y up, metres; the image size in
// pixels and the scale let tools draw the lines over the plan. LINE: Hessian normal form
// x cos θ + y sin θ = ρ with ρ ≥ 0 m, θ ∈ (−π, π] rad, and the segment's end points
// (x1, y1) → (x2, y2) in metres, which must lie on the line (within 1 cm). Numbers are
// written in their shortest exact form, so a write → read → write round trip is identical.

#include "maps/line_map.h"
#include "maps/map_result.h"

#include <string>

namespace cairn::maps {

/// Errors read "SOURCE: line N: LINE: …".
MapResult<LineMap> parseLineMapXml(const std::string &xml, const std::string &sourceName = "LINEMAP");
MapResult<LineMap> readLineMapFile(const std::string &path);
std::string lineMapXml(const LineMap &map);
MapStatus writeLineMapFile(const LineMap &map, const std::string &path);

}  // namespace cairn::maps
