#include "runtime/prior_map_file.h"

#include "maps/line_map.h"
#include "maps/line_map_format.h"

namespace cairn::slam {

PriorMap priorMapFromLineMap(const maps::LineMap &map, bool centreFrame, PriorMapOptions options) {
  const double dx = centreFrame ? 0.0 : map.cornerFrameOffset().x;
  const double dy = centreFrame ? 0.0 : map.cornerFrameOffset().y;
  std::vector<PriorLine> lines;
  lines.reserve(map.segments().size());
  for (const maps::LineMapSegment &s : map.segments()) {
    PriorLine p;
    p.line = Eigen::Vector2d(s.rho, s.theta);
    p.segment.a = Eigen::Vector2d(s.start.x, s.start.y);
    p.segment.b = Eigen::Vector2d(s.end.x, s.end.y);
    lines.push_back(p);
  }
  const PriorMap centred(std::move(lines), options);
  return centreFrame ? centred : centred.translated(Eigen::Vector2d(dx, dy));
}

std::optional<PriorMap> loadPriorMap(const std::string &path, std::string *error, bool centreFrame, PriorMapOptions options) {
  auto map = maps::readLineMapFile(path);
  if (!map) {
    if (error) *error = map.error();
    return std::nullopt;
  }
  if (map->segments().empty()) {
    if (error) *error = path + ": the line map holds no LINE elements: nothing to localize against";
    return std::nullopt;
  }
  return priorMapFromLineMap(map.value(), centreFrame, options);
}

}  // namespace cairn::slam
