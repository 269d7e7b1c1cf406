#include "waypoint_commands.h"

#include <algorithm>

namespace cairn::console {

std::vector<FieldInputs> waypointPackets(const QList<widgets::Waypoint> &tour, int perPacket) {
  perPacket = std::max(1, perPacket);
  std::vector<FieldInputs> packets;
  qsizetype first = 0;
  do {
    const qsizetype n = std::min<qsizetype>(perPacket, tour.size() - first);
    FieldInputs in;
    in["append"] = {first == 0 ? 0.0 : 1.0};
    in["count"] = {double(n)};
    auto &xs = in["waypoint.x"], &ys = in["waypoint.y"], &ts = in["waypoint.theta"];
    for (qsizetype i = first; i < first + n; ++i) {
      xs.push_back(tour[i].x);
      ys.push_back(tour[i].y);
      ts.push_back(tour[i].theta);
    }
    packets.push_back(std::move(in));
    first += n;
  } while (first < tour.size());
  return packets;
}

FieldInputs modeInputs(ControlMode mode) { return {{"mode", {double(static_cast<int>(mode))}}}; }

}  // namespace cairn::console
