#pragma once
// A coordinator as the control center sees one, played by a test on a loopback UDP socket:
// hello, poses, its local map through the real map transfer, and answers to commands —
// without a team behind it. Plus the building's real local maps (tests/core/center/data:
// the final SLAM maps of `cairn run --scenario building-west|building-south|building-east`)
// put into each coordinator's own frame. Thread affinity: the test's thread.

#include "center/center_messages.h"
#include "center/grid_transfer.h"
#include "center/map_transfer.h"
#include "center/message_socket.h"
#include "center/secure_datagram.h"
#include "slam/slam_snapshot.h"

#include <Eigen/Core>

#include <QString>

#include <functional>
#include <memory>
#include <variant>
#include <vector>

namespace cairn::testing {

/// Each building coordinator's frame (its first robot's start pose) in the world.
inline const Eigen::Vector3d kWestFrame(7.2, 10.0, 1.57079633), kSouthFrame(10.0, 7.2, 0.0), kEastFrame(51.0, 20.0, 3.14159265);

/// The final SLAM map of building-NAME ("west", "south", "east"), in the frame `frame`.
slam::SlamSnapshot buildingLocalMap(const QString &name, const Eigen::Vector3d &frame);

/// A room of 6 × 4 m (0.1 m cells, corner (−1, −2)) seen up to x = 3 m: walls west, south
/// and north, free inside, the east half unknown — a frontier at x = 3 m.
maps::OccupancyGrid halfSeenRoom();

/// Spins the event loop until `done` or `ms` pass; returns `done()`.
bool waitFor(const std::function<bool()> &done, int ms = 8000);

/// A fixed key, different per seed.
center::DeploymentKey testKey(uint8_t seed);

struct FakeCoordinator {
  int id;
  uint32_t epoch;
  center::Peer center;
  std::unique_ptr<center::MessageSocket> socket;
  center::LocalMapSender sender;
  center::GridTileSender gridSender;
  uint64_t session = 0;
  std::vector<center::CenterMessage> received;
  bool ackCommands = true;  ///< answer Waypoints and Stop with an Accepted CommandAck

  FakeCoordinator(int id, uint32_t epoch, quint16 centerPort, const center::DeploymentKey &key);
  void send(const center::CenterMessage &m);
  void hello(const std::vector<int> &robots);
  /// Hello, then waits for the center's HelloAck.
  bool join(const std::vector<int> &robots);
  void sendPose(int robot, const Eigen::Vector3d &pose);
  /// Sends the map and keeps resending until the center holds it.
  bool sendMap(const slam::SlamSnapshot &map);
  /// Sends the grid (its axes = the coordinator's frame) in tiles until the center holds them all.
  bool sendGrid(const maps::OccupancyGrid &grid);
  template <class T>
  int count() const {
    int n = 0;
    for (const auto &m : received) n += std::holds_alternative<T>(m);
    return n;
  }
  /// The newest message of type T received, or null.
  template <class T>
  const T *last() const {
    for (auto it = received.rbegin(); it != received.rend(); ++it)
      if (const auto *x = std::get_if<T>(&*it)) return x;
    return nullptr;
  }
};

}  // namespace cairn::testing
