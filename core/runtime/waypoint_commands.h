#pragma once
// The Waypoints and Mode commands of the layout (docs/protocol.md) as field inputs.
// One Waypoints packet holds 25 waypoints (2 + 25 × 10 = 252 payload bytes); a longer
// tour goes as a replacing packet followed by appending ones. No widget code: the
// headless team runtime sends scenario tours with it too.

#include "protocol/payload_codec.h"

#include <QList>

#include <algorithm>
#include <vector>

namespace cairn::runtime {

constexpr int kWaypointsPerPacket = 25;

/// The inputs of the Waypoints packets for a tour of any waypoint type with x, y, theta,
/// in sending order; an empty tour is one packet that clears the robot's list.
template <typename Waypoint>
std::vector<FieldInputs> waypointPackets(const QList<Waypoint> &tour, int perPacket = kWaypointsPerPacket) {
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

enum class ControlMode { Manual = 0, SemiAutonomous = 1, Autonomous = 2 };
FieldInputs modeInputs(ControlMode mode);

}  // namespace cairn::runtime
