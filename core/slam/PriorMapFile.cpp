#include "PriorMapFile.h"

#include "LineModel.h"

#include "maps/line_map.h"
#include "maps/line_map_format.h"

namespace cairn::slam {

PriorMap priorMapFromLineMap(const maps::LineMap &map, bool centreFrame, PriorMapOptions options)
{
    const double dx = centreFrame ? 0.0 : map.imageWidth() * map.cmPerPixel() / 200.0;
    const double dy = centreFrame ? 0.0 : map.imageHeight() * map.cmPerPixel() / 200.0;
    std::vector<PriorLine> lines;
    lines.reserve(map.segments().size());
    for (const maps::LineMapSegment &s : map.segments()) {
        // (ρ, θ) after the shift: the normal keeps its direction, ρ moves by the shift along it.
        const double rho = s.rho + dx * std::cos(s.theta) + dy * std::sin(s.theta);
        PriorLine p;
        p.line = LineModel::normalise(Eigen::Vector2d(rho, s.theta));
        p.segment.a = Eigen::Vector2d(s.start.x + dx, s.start.y + dy);
        p.segment.b = Eigen::Vector2d(s.end.x + dx, s.end.y + dy);
        lines.push_back(p);
    }
    return PriorMap(std::move(lines), options);
}

std::optional<PriorMap> loadPriorMap(const std::string &path, std::string *error, bool centreFrame,
                                     PriorMapOptions options)
{
    auto map = maps::readLineMapFile(path);
    if (!map) {
        if (error)
            *error = map.error();
        return std::nullopt;
    }
    if (map->segments().empty()) {
        if (error)
            *error = path + ": the line map holds no LINE elements: nothing to localize against";
        return std::nullopt;
    }
    return priorMapFromLineMap(map.value(), centreFrame, options);
}

} // namespace cairn::slam
