#pragma once
// A coordinator's side of the link to the control center (SPEC §10): says hello, sends its
// robots' SLAM poses and its local map (versioned deltas resent until acknowledged), in the
// coordinator's own frame — its first robot's start pose — and carries out the center's
// commands (a tour for a robot, stop) through the team runtime. Its occupancy grid goes
// in tiles (grid_transfer.h), for the center's fused grid and its exploration. The team keeps mapping on
// its own whether the center answers or not; a silent center is greeted again until it is
// back (it may have started again), and then gets the whole map.
// Lives on the runtime's thread (the caller's, with an event loop).

#include "center/grid_transfer.h"
#include "center/map_transfer.h"
#include "center/message_socket.h"
#include "runtime/team_runtime.h"

#include <QObject>
#include <QTimer>

#include <Eigen/Core>

#include <optional>
#include <set>

namespace cairn::center {

struct CoordinatorUplinkOptions {
  int coordinatorId = 1;
  Peer center;
  DeploymentKey key;
  /// The coordinator's frame (its first robot's start pose) in the team runtime's frame:
  /// what it sends is expressed in it, what it is sent is taken from it.
  Eigen::Vector3d frame = Eigen::Vector3d::Zero();
  double poseInterval = 0.5;       ///< [s] between pose reports
  double mapInterval = 1.0;        ///< [s] between local-map versions (when the map changed)
  double helloInterval = 1.0;      ///< [s] between hellos until the center answers
  double centerSilentAfter = 5.0;  ///< [s] no datagram from the center this long: greet it again
  double gridInterval = 1.0;       ///< [s] between read-outs of the team grid for the center
  GridTransferOptions grid;        ///< its tiles' resolution, pacing and byte budget
};

struct UplinkCounters {
  uint64_t hellos = 0;
  uint64_t sessions = 0;  ///< hello acknowledgements with a new center session
  uint64_t posesSent = 0;
  uint64_t commandsTaken = 0;     ///< tours and stops carried out
  uint64_t commandsRepeated = 0;  ///< a command already carried out, sent again (its ack was lost)
  uint64_t commandsRefused = 0;
};

/// The options from a command line: `centerUri` "udp:HOST:PORT" (a numeric address or
/// localhost), the coordinator ID (1–249), the key file, and the frame — the first robot's
/// start pose of `scenario`, or the runtime's own frame without one. Nothing, with the
/// reason, when any of it is wrong.
std::optional<CoordinatorUplinkOptions> uplinkOptions(const QString &centerUri, int coordinatorId, const QString &keyPath,
                                                      const runtime::Scenario *scenario, QString *error);

class CoordinatorUplink : public QObject {
  Q_OBJECT
 public:
  CoordinatorUplink(runtime::TeamRuntime &runtime, CoordinatorUplinkOptions options, QObject *parent = nullptr);
  ~CoordinatorUplink() override;  ///< sends what is left of the map one last time

  /// Opens the socket and starts greeting the center. Empty on success, else why not.
  QString start();
  bool connected() const { return session_ != 0; }
  const UplinkCounters &counters() const { return counters_; }
  const SenderCounters &mapCounters() const { return sender_.counters(); }
  const GridSenderCounters &gridCounters() const { return gridSender_.counters(); }
  const SocketCounters &socketCounters() const { return socket_->counters(); }
  const DatagramCounters &datagramCounters() const { return socket_->datagramCounters(); }

 private:
  void onSnapshot(const slam::SlamSnapshot &snapshot);
  void onMessage(const ReceivedMessage &m);
  void onCommand(uint32_t commandId, const CenterMessage &command);
  void tick();
  void sendPoses();
  void send(const CenterMessage &message);
  double now() const;

  runtime::TeamRuntime &runtime_;
  CoordinatorUplinkOptions options_;
  MessageSocket *socket_;
  LocalMapSender sender_;
  GridTileSender gridSender_;
  std::optional<slam::SlamSnapshot> latest_;  ///< in the coordinator's frame
  bool mapDirty_ = false;
  uint64_t session_ = 0;  ///< the center's nonce, 0 until it answered our hello
  double lastFromCenter_ = -1e9, lastHello_ = -1e9, lastPoses_ = -1e9, lastMap_ = -1e9, lastGrid_ = -1e9;
  std::set<uint32_t> done_;  ///< command IDs carried out (this center session)
  UplinkCounters counters_;
  QTimer timer_;
  qint64 startMs_ = 0;
};

}  // namespace cairn::center
