#pragma once
// The control center (SPEC §10, thesis §5.1, Fig. 5.2): takes every coordinator of the
// deployment in over authenticated UDP, holds its robots' poses and its local map (versioned
// deltas, map_transfer.h), fuses the local maps into the global map (core/globalmap), and
// sends tours and stops to a robot through its coordinator, in that coordinator's frame.
// Headless (`cairn center`); the console's center window draws what it holds.
// Lives on one thread (the caller's, with an event loop). The periodic global-map update
// runs on a worker thread on a copy of the global map: aligning unknown frames costs up to
// seconds, during which the center must keep taking datagrams and answering them.

#include "center/deployment.h"
#include "center/grid_transfer.h"
#include "center/map_transfer.h"
#include "center/message_socket.h"
#include "globalmap/frontier_explorer.h"
#include "globalmap/global_map.h"

#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QJsonObject>
#include <QObject>
#include <QTimer>

#include <functional>
#include <map>
#include <optional>
#include <vector>

namespace cairn::center {

struct ControlCenterOptions {
  Deployment deployment;
  DeploymentKey key;
  quint16 port = 0;             ///< 0: the deployment's
  double updateInterval = 1.0;  ///< [s] between global-map updates (only when a local map changed)
  double silentAfter = 5.0;     ///< [s] a coordinator not heard this long is shown silent
  double commandResend = 1.0;   ///< [s] a command not acknowledged is sent again this often …
  int commandTries = 10;        ///< … this many times
  double gridResolution = 0.1;  ///< [m] the fused grid's cell (the coordinators send theirs at it)
  double gridInterval = 1.0;    ///< [s] between rebuilds of the fused grid (only when a tile or a placement changed)
  double explorePeriod = 3.0;   ///< [s] between exploration plans (sooner when a robot reached its goal)
  double stuckAfter = 10.0;     ///< [s] a robot with a goal that has not moved this long gets a new plan
  /// The planner keeps the simulated body (0.2 m radius) plus a cell's diagonal off the
  /// walls, as bench_explore does: a path that grazes a wall cell makes the firmware's
  /// obstacle avoidance stop the robot there.
  globalmap::ExplorerOptions explorer = [] {
    globalmap::ExplorerOptions o;
    o.robotRadius = 0.2 + 0.1 * 1.41421356;
    return o;
  }();
};

/// What the center knows of one coordinator of the deployment.
struct CoordinatorState {
  int id = 0;
  bool joined = false;     ///< said hello (this center start)
  Peer peer;               ///< where its datagrams come from
  uint32_t epoch = 0;      ///< its boot epoch
  int restarts = 0;        ///< hellos with a newer epoch after the first
  double lastHeard = -1;   ///< [s] center time, −1: never
  double firstHeard = -1;  ///< [s] center time of its first datagram (this start of the center)
  std::vector<Hello::Robot> robots;
  std::map<int, RobotPose> poses;  ///< its frame
  double posesTime = 0.0;
  LocalMapReceiver receiver;
  GridTileReceiver grid;                ///< its occupancy grid, in tiles
  std::vector<GridAck::Tile> gridAcks;  ///< to send at the next tick
  int mapVersionsFused = 0;             ///< local-map versions handed to the global map
  uint64_t bytesReceived = 0;           ///< authentic datagrams from it
  uint64_t messages = 0;
};

struct CenterCommand {
  uint32_t id = 0;
  int coordinator = 0;
  CenterMessage message;
  int tries = 0;
  double lastSent = -1e9;
  std::optional<CommandStatus> status;  ///< from its CommandAck
};

/// "Explore area" across coordinators: the center plans on the fused grid and sends each
/// robot its tour through its coordinator, again every explorePeriod, until no reachable
/// frontier is left.
struct ExploreMission {
  bool active = false;
  bool done = false;                       ///< the explorer said so (reason)
  std::vector<int> robots;                 ///< asked for; empty: every robot of every placed coordinator
  std::optional<globalmap::AreaBox> area;  ///< none: the whole fused grid
  double started = 0.0;                    ///< [s] center time
  double ended = -1.0;
  double lastPlan = -1e9;
  int plans = 0;
  int toursSent = 0;
  std::map<int, maps::WorldPoint> goals;               ///< per robot, global frame
  std::map<int, std::vector<maps::WorldPoint>> tours;  ///< the last tour sent to each robot, global frame
  /// The last plan's frontiers (global frame: the grid may be rebuilt since): their cells'
  /// centres and each one's target, if it has one.
  struct FrontierDrawn {
    std::vector<maps::WorldPoint> cells;
    std::optional<maps::WorldPoint> target;
  };
  std::vector<FrontierDrawn> frontiers;
  int planRevision = 0;                                         ///< grows with every plan applied
  std::map<int, std::pair<maps::WorldPoint, double>> progress;  ///< per robot: where and when it last moved on
  int stuck = 0;                                                ///< goals dropped because the robot made no progress
  std::vector<double> planSeconds;                              ///< wall time of each plan (on the worker)
  std::string reason;                                           ///< of the last plan: done, or why it could not plan
  /// (s since the start, m² of free cells in the fused grid) at every plan: how fast the
  /// teams together see the building.
  std::vector<std::pair<double, double>> freeArea;
};

/// A robot that moved less than this has made no progress (metres).
constexpr double kProgressDistance = 0.3;

class ControlCenter : public QObject {
  Q_OBJECT
 public:
  explicit ControlCenter(ControlCenterOptions options, QObject *parent = nullptr);
  /// Waits for a running update.
  ~ControlCenter() override;

  /// Listens and starts the update timer. Empty on success, else why not.
  QString start();
  /// [s] since start().
  double now() const { return clock_.elapsed() / 1000.0; }

  const globalmap::GlobalMap &globalMap() const { return global_; }
  const std::map<int, CoordinatorState> &coordinators() const { return coordinators_; }
  const std::map<uint32_t, CenterCommand> &commands() const { return commands_; }
  const ControlCenterOptions &options() const { return options_; }
  const DatagramCounters &datagramCounters() const { return socket_->datagramCounters(); }
  const SocketCounters &socketCounters() const { return socket_->counters(); }
  quint16 port() const { return socket_->localPort(); }
  uint64_t sessionNonce() const { return nonce_; }
  /// The coordinator a robot belongs to (by its hello or its poses), 0: none.
  int coordinatorOf(int robot) const;
  /// CPU seconds of each global-map update so far.
  const std::vector<double> &updateSeconds() const { return updateSeconds_; }

  /// A tour in the global frame for `robot`, sent through its coordinator in that
  /// coordinator's frame (so the coordinator must be placed). Empty on success, else why not.
  QString sendTour(int robot, const std::vector<Eigen::Vector3d> &globalWaypoints);
  /// Stops `robot` (0: every robot of every coordinator).
  QString stop(int robot);
  /// Updates the global map now, on this thread (after the update a worker may be running).
  void updateGlobalMap();
  /// Starts an update on a worker thread unless one is running; globalMapUpdated() follows.
  void startGlobalMapUpdate();
  /// Whether a worker is updating the global map.
  bool updating() const { return updateInFlight_; }
  /// The coordinators' grids fused in the global frame (placed coordinators only); empty
  /// before any tile of a placed coordinator.
  const maps::OccupancyGrid &globalGrid() const { return globalGrid_; }
  /// Grows with every rebuild of globalGrid() (a cheap "did it change" for a view).
  int globalGridRebuilds() const { return int(gridSeconds_.size()); }
  /// Starts exploring `area` (none: all the fused grid) with `robots` (empty: all). Empty
  /// on success, else why not.
  QString startExplore(const std::vector<int> &robots, const std::optional<globalmap::AreaBox> &area);
  void stopExplore();
  const ExploreMission &exploration() const { return explore_; }

  /// The operator's anchor of b's local map to a's by two picked feature pairs
  /// (GlobalMap::anchorByHand); when taken, the global map is updated at once.
  globalmap::Alignment anchorByHand(int a, int b, const globalmap::FeaturePair &first, const globalmap::FeaturePair &second);

  /// The figures for `cairn center --report` (docs/center.md).
  QJsonObject report() const;

 signals:
  void globalMapUpdated();
  void coordinatorChanged(int coordinator);

 private:
  void onMessage(const ReceivedMessage &m);
  void onHello(CoordinatorState &c, const Hello &hello, const ReceivedMessage &m);
  /// Its link state after an accepted message: when, from where, how much.
  void heard(CoordinatorState &c, const ReceivedMessage &m);
  void tick();
  QString queueCommand(int coordinator, CenterMessage message, uint32_t id);
  /// Sends the commands not acknowledged whose resend time has come.
  void sendDueCommands(double t);
  void sendTo(CoordinatorState &c, const CenterMessage &message);
  /// Applies a change of the inputs (a local map, a frame, an anchor) to the global map, and
  /// keeps it for the copy a worker is updating, to be applied to its result as well.
  void changeInputs(std::function<void(globalmap::GlobalMap &)> change);
  /// A worker's updated copy becomes the global map, with the changes made meanwhile.
  void takeUpdate();
  void finishUpdate();
  void rebuildGrid();
  void planExploration();
  void applyPlan();
  void watchExploration(double t);
  /// The robot's pose in the global frame; none while its coordinator is unplaced.
  std::optional<Eigen::Vector3d> globalRobotPose(int robot) const;

  ControlCenterOptions options_;
  MessageSocket *socket_;
  uint64_t nonce_;
  globalmap::GlobalMap global_;
  QFutureWatcher<globalmap::GlobalMap> updateWatcher_;
  /// From the worker's start until its result is taken (not only while it runs: a change
  /// between its end and takeUpdate() must be kept too).
  bool updateInFlight_ = false;
  /// Input changes since the running worker took its copy.
  std::vector<std::function<void(globalmap::GlobalMap &)>> changesSinceCopy_;
  std::map<int, CoordinatorState> coordinators_;
  std::map<uint32_t, CenterCommand> commands_;
  uint32_t nextCommand_ = 1;
  bool mapChanged_ = false;
  double lastUpdate_ = -1e9;
  std::vector<double> updateSeconds_;
  maps::OccupancyGrid globalGrid_;
  bool gridDirty_ = false;
  double lastGrid_ = -1e9;
  std::vector<double> gridSeconds_;  ///< CPU of each fused-grid rebuild
  ExploreMission explore_;
  struct PlanOutcome {
    std::optional<globalmap::ExplorationPlan> plan;
    std::string error;
    double seconds = 0.0;
    maps::WorldPoint origin;  ///< the planned grid's geometry: its frontier cells' frame
    double cellWidth = 0.1, cellHeight = 0.1;
  };
  QFutureWatcher<PlanOutcome> planWatcher_;
  bool planning_ = false;  ///< a plan is on the worker
  double lastTick_ = -1.0;
  double longestTickGap_ = 0.0;  ///< [s] the longest time between two ticks: how long the thread was held
  QTimer timer_;
  QElapsedTimer clock_;
};

}  // namespace cairn::center
