#include "slam/slam_report.h"

#include "common/json_text.h"

#include <cmath>
#include <cstdio>

namespace cairn::slam {

namespace {

std::string number(double v, int digits = 6)
{
    if (!std::isfinite(v))
        return "null";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

std::string fixed(double v, int decimals)
{
    if (!std::isfinite(v))
        return "null";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

} // namespace

std::string toJson(const SlamReport &r, bool withTrajectories)
{
    std::string j = "{\n  \"robots\": {";
    bool first = true;
    for (const auto &[id, rr] : r.robots) {
        j += first ? "\n" : ",\n";
        first = false;
        j += "    " + cairn::jsonQuoted(std::to_string(id)) + ": {\"ate_rmse\": " + number(rr.ateRmse) +
             ", \"ate_rmse_unaligned\": " + number(rr.ateRmseUnaligned) + ", \"rpe\": " + number(rr.rpe) +
             ", \"dead_reckoning_ate_rmse\": " + number(rr.deadReckoningAteRmse) +
             ", \"nees_mean\": " + number(rr.neesMean) + ", \"trajectory\": [";
        if (withTrajectories) {
            for (size_t k = 0; k < rr.trajectory.size(); ++k) {
                const auto &p = rr.trajectory[k];
                j += (k ? ", [" : "[") + fixed(p[0], 3) + ", " + fixed(p[1], 4) + ", " + fixed(p[2], 4) +
                     ", " + fixed(p[3], 4) + "]";
            }
        }
        j += "]}";
    }
    j += "\n  },\n";
    j += "  \"landmarks\": {\"rmse\": " + number(r.landmarkRmse) + ", \"count\": " +
         std::to_string(r.landmarkCount) + "},\n";
    j += "  \"features\": {\"lines\": " + std::to_string(r.lines) + ", \"planes\": " +
         std::to_string(r.planes) + ", \"points\": " + std::to_string(r.points) +
         ", \"duplicates\": " + std::to_string(r.duplicates) + "},\n";
    j += "  \"timing\": {\"wall_s\": " + number(r.wallSeconds) + ", \"update_us_mean\": " +
         number(r.updateMicrosMean) + "},\n";
    j += "  \"diagnostics\": {\"mode\": " + cairn::jsonQuoted(r.mode) + ", \"recoveries\": " +
         std::to_string(r.recoveries) + ", \"consistency_failures\": " +
         std::to_string(r.consistencyFailures) + ", \"rejected\": {";
    first = true;
    for (const auto &[reason, count] : r.rejected) {
        j += (first ? "" : ", ") + cairn::jsonQuoted(reason) + ": " + std::to_string(count);
        first = false;
    }
    j += "}";
    if (!r.counters.empty()) {
        j += ", \"counters\": {";
        first = true;
        for (const auto &[name, count] : r.counters) {
            j += (first ? "" : ", ") + cairn::jsonQuoted(name) + ": " + std::to_string(count);
            first = false;
        }
        j += "}";
    }
    j += "}\n}\n";
    return j;
}

} // namespace cairn::slam
