#include "center/control_center.h"

#include "globalmap/grid_fusion.h"
#include "runtime/map_snapshot_format.h"
#include "slam/pose_composition.h"

#include <QJsonArray>
#include <QtConcurrent/QtConcurrentRun>
#include <QJsonDocument>
#include <QLoggingCategory>

#include <algorithm>
#include <cmath>

namespace cairn::center {

namespace {

Q_LOGGING_CATEGORY(lcCenter, "cairn.center")

constexpr int kTickMs = 100;

QJsonArray poseJson(const Eigen::Vector3d &p) { return {p.x(), p.y(), p.z()}; }

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5))];
}

}  // namespace

ControlCenter::ControlCenter(ControlCenterOptions options, QObject *parent)
    : QObject(parent), options_(std::move(options)), nonce_(newSessionNonce()) {
  ChannelOptions channel;
  channel.key = options_.key;
  channel.ownId = kCenterId;
  channel.bootEpoch = currentBootEpoch();
  for (const auto &c : options_.deployment.coordinators) {
    channel.peers.insert(uint8_t(c.id));
    coordinators_[c.id].id = c.id;
    if (options_.deployment.framesKnown) global_.setKnownFrame(c.id, c.frame, Eigen::Matrix3d::Zero());
  }
  channel.session = nonce_;
  channel.acceptPresession = true;
  socket_ = new MessageSocket(channel, this);
  socket_->setHandler([this](const ReceivedMessage &m) { onMessage(m); });
  timer_.setInterval(kTickMs);
  connect(&timer_, &QTimer::timeout, this, &ControlCenter::tick);
  connect(&updateWatcher_, &QFutureWatcher<globalmap::GlobalMap>::finished, this, &ControlCenter::takeUpdate);
  connect(&planWatcher_, &QFutureWatcher<PlanOutcome>::finished, this, &ControlCenter::applyPlan);
}

ControlCenter::~ControlCenter() {
  // Only while one is in flight: Qt's empty and taken futures never say they are finished.
  if (updateInFlight_) updateWatcher_.waitForFinished();
  if (planning_) planWatcher_.waitForFinished();
}

QString ControlCenter::start() {
  const quint16 port = options_.port ? options_.port : options_.deployment.centerPort;
  if (QString error = socket_->bind(port); !error.isEmpty()) return error;
  clock_.start();
  timer_.start();
  qCInfo(lcCenter) << "control center of" << options_.deployment.name << "listening on UDP port" << port << "for"
                   << options_.deployment.coordinators.size() << "coordinators";
  return {};
}

int ControlCenter::coordinatorOf(int robot) const {
  for (const auto &[id, c] : coordinators_) {
    if (c.poses.count(robot)) return id;
    for (const auto &r : c.robots)
      if (r.id == robot) return id;
  }
  return 0;
}

void ControlCenter::sendTo(CoordinatorState &c, const CenterMessage &message) {
  if (const QString error = socket_->send(message, uint8_t(c.id), c.peer, c.epoch); !error.isEmpty())
    qCWarning(lcCenter) << "coordinator" << c.id << ":" << error;
}

void ControlCenter::onMessage(const ReceivedMessage &m) {
  const auto it = coordinators_.find(m.trailer.sender);
  if (it == coordinators_.end()) return;  // the opener admits only the deployment's members
  CoordinatorState &c = it->second;
  if (const auto *hello = std::get_if<Hello>(&m.message)) {
    onHello(c, *hello, m);
    return;
  }
  // Before the hello (or from a datagram sealed before it knew this center's session) only a
  // hello is taken: anything else could be a recording replayed at a restarted center.
  if (m.presession || !c.joined || m.trailer.epoch != c.epoch) return;
  heard(c, m);
  if (const auto *poses = std::get_if<RobotPoses>(&m.message)) {
    for (const RobotPose &p : poses->robots) c.poses[p.id] = p;
    c.posesTime = poses->mapTime;
  } else if (const auto *fragment = std::get_if<LocalMapFragment>(&m.message)) {
    const uint32_t before = c.receiver.version();
    const ReceiverReply reply = c.receiver.accept(*fragment, now());
    sendTo(c, reply.ack);
    if (reply.fullMap) sendTo(c, *reply.fullMap);
    if (c.receiver.version() != before) {
      changeInputs([id = c.id, map = c.receiver.map(), version = ++c.mapVersionsFused](globalmap::GlobalMap &g) {
        g.setLocalMap(id, map, version);
      });
      mapChanged_ = true;
    }
  } else if (const auto *tile = std::get_if<GridTile>(&m.message)) {
    std::string why;
    const uint64_t before = c.grid.changes();
    if (const auto ack = c.grid.accept(*tile, &why)) {
      c.gridAcks.push_back(*ack);
    } else {
      qCDebug(lcCenter) << "coordinator" << c.id << ":" << QString::fromStdString(why);
    }
    if (c.grid.changes() != before) gridDirty_ = true;
  } else if (const auto *ack = std::get_if<CommandAck>(&m.message)) {
    if (auto cmd = commands_.find(ack->commandId); cmd != commands_.end() && cmd->second.coordinator == c.id)
      cmd->second.status = ack->status;
  }
  emit coordinatorChanged(c.id);
}

void ControlCenter::heard(CoordinatorState &c, const ReceivedMessage &m) {
  c.lastHeard = now();
  if (c.firstHeard < 0) c.firstHeard = c.lastHeard;
  c.peer = m.from;
  ++c.messages;
  c.bytesReceived += m.datagramBytes;
}

void ControlCenter::onHello(CoordinatorState &c, const Hello &hello, const ReceivedMessage &m) {
  if (hello.coordinatorId != c.id || m.trailer.epoch != hello.bootEpoch) return;  // not its own hello
  if (hello.bootEpoch < c.epoch) return;  // an old start of it: the replay window let it through only across our restart
  if (hello.bootEpoch > c.epoch) {
    if (c.epoch != 0) {
      // It started again: its map starts from nothing, so the old one goes (the global map
      // is rebuilt from what it sends now, and its placement is found again).
      ++c.restarts;
      qCInfo(lcCenter) << "coordinator" << c.id << "started again (epoch" << hello.bootEpoch << ")";
    }
    c.receiver.reset();
    c.grid.reset();
    c.gridAcks.clear();
    gridDirty_ = true;
    c.poses.clear();
    c.epoch = hello.bootEpoch;
  }
  c.joined = true;
  c.robots = hello.robots;
  heard(c, m);
  sendTo(c, HelloAck{c.epoch, nonce_});
  // A center that starts again holds nothing: ask for the whole map straight away.
  if (c.receiver.version() == 0) sendTo(c, RequestFullMap{FullMapReason::CenterRestart});
  socket_->flush();
  emit coordinatorChanged(c.id);
}

QString ControlCenter::queueCommand(int coordinator, CenterMessage message, uint32_t id) {
  commands_[id] = CenterCommand{id, coordinator, std::move(message), 0, -1e9, std::nullopt};
  // Sent now, not through tick(): a command queued from within tick() (an exploration
  // plan) must not start another tick.
  sendDueCommands(now());
  socket_->flush();
  return {};
}

void ControlCenter::sendDueCommands(double t) {
  for (auto &[id, cmd] : commands_) {
    if (cmd.status || cmd.tries >= options_.commandTries || t - cmd.lastSent < options_.commandResend) continue;
    auto c = coordinators_.find(cmd.coordinator);
    if (c == coordinators_.end() || !c->second.joined) continue;
    ++cmd.tries;
    cmd.lastSent = t;
    sendTo(c->second, cmd.message);
  }
}

QString ControlCenter::sendTour(int robot, const std::vector<Eigen::Vector3d> &globalWaypoints) {
  const int c = coordinatorOf(robot);
  if (!c) return QStringLiteral("robot %1 belongs to no coordinator that has joined").arg(robot);
  const globalmap::Placement placement = global_.placement(c);
  if (!placement.placed())
    return QStringLiteral("coordinator %1 is not placed in the global map yet (%2): its frame is unknown")
        .arg(c)
        .arg(QString::fromStdString(placement.reason));
  if (globalWaypoints.empty() || globalWaypoints.size() > kMaxWaypointsPerPacket)
    return QStringLiteral("a tour from the center holds 1 to %1 waypoints, not %2")
        .arg(kMaxWaypointsPerPacket)
        .arg(globalWaypoints.size());
  Waypoints w;
  w.commandId = nextCommand_++;
  w.robot = uint8_t(robot);
  for (const auto &g : globalWaypoints) w.waypoints.push_back(slam::relativePose(placement.pose, g));
  return queueCommand(c, w, w.commandId);
}

QString ControlCenter::stop(int robot) {
  for (const auto &[id, c] : coordinators_) {
    if (!c.joined || (robot != 0 && coordinatorOf(robot) != id)) continue;
    const uint32_t commandId = nextCommand_++;
    queueCommand(id, Stop{commandId, uint8_t(robot)}, commandId);
  }
  return {};
}

void ControlCenter::changeInputs(std::function<void(globalmap::GlobalMap &)> change) {
  change(global_);
  if (updating()) changesSinceCopy_.push_back(std::move(change));
}

void ControlCenter::updateGlobalMap() {
  if (updating()) {
    updateWatcher_.waitForFinished();
    takeUpdate();  // its finished() signal, still queued, then finds nothing to take
  }
  global_.update();
  mapChanged_ = false;
  finishUpdate();
}

void ControlCenter::startGlobalMapUpdate() {
  if (updating()) return;
  changesSinceCopy_.clear();
  mapChanged_ = false;
  updateInFlight_ = true;
  updateWatcher_.setFuture(QtConcurrent::run([copy = global_]() mutable {
    copy.update();
    return copy;
  }));
}

void ControlCenter::takeUpdate() {
  if (!updateInFlight_) return;  // taken already by updateGlobalMap()
  updateInFlight_ = false;
  globalmap::GlobalMap updated = updateWatcher_.future().takeResult();
  // What arrived while the worker ran is in global_ but not in its copy: apply it again.
  for (const auto &change : changesSinceCopy_) change(updated);
  if (!changesSinceCopy_.empty()) mapChanged_ = true;
  changesSinceCopy_.clear();
  global_ = std::move(updated);
  finishUpdate();
}

void ControlCenter::finishUpdate() {
  updateSeconds_.push_back(global_.lastUpdateSeconds());
  lastUpdate_ = now();
  gridDirty_ = true;  // a placement may have changed
  emit globalMapUpdated();
}

globalmap::Alignment ControlCenter::anchorByHand(int a, int b, const globalmap::FeaturePair &first,
                                                 const globalmap::FeaturePair &second) {
  const globalmap::Alignment r = global_.anchorByHand(a, b, first, second);
  if (updating())
    changesSinceCopy_.push_back([a, b, first, second](globalmap::GlobalMap &g) { g.anchorByHand(a, b, first, second); });
  if (r.aligned()) startGlobalMapUpdate();  // when one is running, its end starts the next
  return r;
}

void ControlCenter::tick() {
  const double t = now();
  if (lastTick_ >= 0) longestTickGap_ = std::max(longestTickGap_, t - lastTick_);
  lastTick_ = t;
  for (auto &[id, c] : coordinators_) c.receiver.expire(t);
  sendDueCommands(t);
  if (mapChanged_ && !updating() && t - lastUpdate_ >= options_.updateInterval) startGlobalMapUpdate();
  for (auto &[id, c] : coordinators_) {
    // Acknowledgements of the tiles taken since the last tick, 30 to a datagram.
    for (std::size_t i = 0; i < c.gridAcks.size(); i += kMaxGridAcksPerPacket) {
      GridAck ack;
      ack.tiles.assign(c.gridAcks.begin() + i, c.gridAcks.begin() + std::min(c.gridAcks.size(), i + kMaxGridAcksPerPacket));
      sendTo(c, ack);
    }
    c.gridAcks.clear();
  }
  if (gridDirty_ && t - lastGrid_ >= options_.gridInterval) rebuildGrid();
  if (explore_.active) watchExploration(t);
  socket_->flush();
}

void ControlCenter::rebuildGrid() {
  QElapsedTimer timer;
  timer.start();
  std::vector<maps::OccupancyGrid> grids;
  std::vector<Eigen::Vector3d> poses;
  for (const auto &[id, c] : coordinators_) {
    const globalmap::Placement p = global_.placement(id);
    if (c.grid.empty() || !p.placed()) continue;
    grids.push_back(c.grid.grid());
    poses.push_back(slam::composePoses(p.pose, c.grid.frame()));
  }
  std::vector<globalmap::PlacedGrid> placed;
  for (std::size_t i = 0; i < grids.size(); ++i) placed.push_back({&grids[i], poses[i]});
  gridDirty_ = false;
  lastGrid_ = now();
  if (placed.empty()) {
    globalGrid_ = {};
    return;
  }
  auto fused = globalmap::fuseGrids(placed, options_.gridResolution);
  if (!fused) {
    qCWarning(lcCenter) << QString::fromStdString(fused.error());
    return;
  }
  globalGrid_ = std::move(fused).value();
  gridSeconds_.push_back(timer.nsecsElapsed() * 1e-9);
}

QString ControlCenter::startExplore(const std::vector<int> &robots, const std::optional<globalmap::AreaBox> &area) {
  if (area && !(area->min.x < area->max.x && area->min.y < area->max.y))
    return QStringLiteral("the area to explore is empty (its min is not below its max)");
  for (const int r : robots)
    if (!coordinatorOf(r)) return QStringLiteral("robot %1 belongs to no coordinator that has joined").arg(r);
  explore_ = ExploreMission{};
  explore_.active = true;
  explore_.robots = robots;
  explore_.area = area;
  explore_.started = now();
  qCInfo(lcCenter) << "exploring with"
                   << (robots.empty() ? QStringLiteral("every robot") : QStringLiteral("%1 robots").arg(robots.size()));
  if (!planning_) planExploration();  // else the running plan is applied to this mission
  return {};
}

void ControlCenter::stopExplore() {
  if (!explore_.active) return;
  explore_.active = false;
  explore_.ended = now();
  explore_.reason = "stopped by the operator";
  for (const auto &[robot, goal] : explore_.goals) stop(robot);
}

std::optional<Eigen::Vector3d> ControlCenter::globalRobotPose(int robot) const {
  const int cid = coordinatorOf(robot);
  const auto c = coordinators_.find(cid);
  const globalmap::Placement p = global_.placement(cid);
  if (c == coordinators_.end() || !p.placed() || !c->second.poses.count(robot)) return std::nullopt;
  return slam::composePoses(p.pose, c->second.poses.at(robot).pose);
}

void ControlCenter::watchExploration(double t) {
  bool arrived = false;
  for (auto it = explore_.goals.begin(); it != explore_.goals.end();) {
    const auto pose = globalRobotPose(it->first);
    if (!pose) {
      ++it;
      continue;
    }
    arrived |= std::hypot(pose->x() - it->second.x, pose->y() - it->second.y) < options_.explorer.goalReachedDistance;
    // A robot that has not moved for stuckAfter while it has a goal is stopped by
    // something the grid does not show (its obstacle avoidance holds it at a wall): its goal
    // is dropped, so the next plan gives it a fresh tour instead of keeping the goal.
    const bool first = !explore_.progress.count(it->first);
    auto &progress = explore_.progress[it->first];
    if (first || std::hypot(pose->x() - progress.first.x, pose->y() - progress.first.y) > kProgressDistance) {
      progress = {{pose->x(), pose->y()}, t};
    } else if (t - progress.second > options_.stuckAfter) {
      qCInfo(lcCenter) << "explore: robot" << it->first << "made no progress for" << options_.stuckAfter << "s; planning anew";
      ++explore_.stuck;
      progress = {{pose->x(), pose->y()}, t};
      it = explore_.goals.erase(it);
      arrived = true;
      continue;
    }
    ++it;
  }
  // An arrival re-plans at once, but not more than twice a second: a robot that stays at
  // its goal (no new one could be planned) must not make every tick a plan.
  if (!planning_ && ((arrived && t - explore_.lastPlan >= 0.5) || t - explore_.lastPlan >= options_.explorePeriod))
    planExploration();
}

void ControlCenter::planExploration() {
  explore_.lastPlan = now();
  if (gridDirty_) rebuildGrid();
  if (globalGrid_.empty()) {
    explore_.reason = "no grid from a placed coordinator yet";
    return;
  }
  std::vector<globalmap::ExplorerRobot> robots;
  for (const auto &[id, c] : coordinators_) {
    if (!c.joined || !global_.placement(id).placed()) continue;
    for (const auto &[robot, pose] : c.poses) {
      if (!explore_.robots.empty() && std::find(explore_.robots.begin(), explore_.robots.end(), robot) == explore_.robots.end())
        continue;
      const Eigen::Vector3d g = *globalRobotPose(robot);
      globalmap::ExplorerRobot r{robot, {g.x(), g.y()}, std::nullopt};
      if (const auto goal = explore_.goals.find(robot); goal != explore_.goals.end()) r.goal = goal->second;
      if (globalGrid_.cellAt(r.position)) robots.push_back(r);
    }
  }
  if (robots.empty()) {
    explore_.reason = "no robot of a placed coordinator on the fused grid";
    return;
  }
  const maps::WorldPoint lo = globalGrid_.origin();
  const globalmap::AreaBox area = explore_.area.value_or(globalmap::AreaBox{
      lo, {lo.x + globalGrid_.cols() * globalGrid_.cellWidth(), lo.y + globalGrid_.rows() * globalGrid_.cellHeight()}});
  explore_.freeArea.emplace_back(now() - explore_.started, double(globalGrid_.count(maps::CellState::Free)) *
                                                               globalGrid_.cellWidth() * globalGrid_.cellHeight());
  // The plan's path searches take up to a second on a building's grid: on a worker, on
  // copies, so the center keeps answering datagrams meanwhile.
  planning_ = true;
  planWatcher_.setFuture(QtConcurrent::run([options = options_.explorer, grid = globalGrid_, area, robots]() {
    QElapsedTimer timer;
    timer.start();
    auto plan = globalmap::FrontierExplorer(options).plan(grid, area, robots);
    PlanOutcome out;
    out.seconds = timer.nsecsElapsed() * 1e-9;
    out.origin = grid.origin();
    out.cellWidth = grid.cellWidth();
    out.cellHeight = grid.cellHeight();
    if (plan)
      out.plan = std::move(plan).value();
    else
      out.error = plan.error();
    return out;
  }));
}

void ControlCenter::applyPlan() {
  planning_ = false;
  PlanOutcome outcome = planWatcher_.future().takeResult();
  if (!explore_.active) return;  // stopped while it was planned
  ++explore_.plans;
  explore_.planSeconds.push_back(outcome.seconds);
  if (!outcome.plan) {
    explore_.reason = outcome.error;
    return;
  }
  const globalmap::ExplorationPlan &plan = *outcome.plan;
  ++explore_.planRevision;
  explore_.frontiers.clear();
  for (const globalmap::Frontier &f : plan.frontiers) {
    ExploreMission::FrontierDrawn d;
    for (const maps::CellIndex &c : f.cells)
      d.cells.push_back(
          {outcome.origin.x + (c.col + 0.5) * outcome.cellWidth, outcome.origin.y + (c.row + 0.5) * outcome.cellHeight});
    d.target = f.target;
    explore_.frontiers.push_back(std::move(d));
  }
  for (const globalmap::RobotAssignment &a : plan.robots) {
    const auto start = globalRobotPose(a.robot);
    if (!a.goal || a.tour.empty() || !start) {
      explore_.goals.erase(a.robot);
      continue;
    }
    explore_.goals[a.robot] = *a.goal;
    if (a.kept) continue;  // it is still driving the tour it was given
    std::vector<Eigen::Vector3d> tour;
    maps::WorldPoint from{start->x(), start->y()};
    for (std::size_t i = 0; i < a.tour.size() && tour.size() < kMaxWaypointsPerPacket; ++i) {
      const maps::WorldPoint &to = a.tour[i];
      // Each leg's heading is its direction; at the end the robot faces the frontier (its
      // laser sees only ahead).
      double heading = std::atan2(to.y - from.y, to.x - from.x);
      if (i + 1 == a.tour.size() && a.lookAt) heading = std::atan2(a.lookAt->y - to.y, a.lookAt->x - to.x);
      tour.emplace_back(to.x, to.y, heading);
      from = to;
    }
    if (const QString error = sendTour(a.robot, tour); error.isEmpty()) {
      ++explore_.toursSent;
      explore_.tours[a.robot] = a.tour;
      explore_.progress[a.robot] = {{start->x(), start->y()}, now()};  // a new tour: its time to move starts now
    } else {
      qCWarning(lcCenter) << "explore: robot" << a.robot << ":" << error;
    }
  }
  explore_.reason = plan.done ? plan.doneReason : std::to_string(plan.frontiers.size()) + " frontiers";
  if (plan.done) {
    explore_.active = false;
    explore_.done = true;
    explore_.ended = now();
    qCInfo(lcCenter) << "exploration done:" << QString::fromStdString(plan.doneReason);
  }
}

QJsonObject ControlCenter::report() const {
  const double t = std::max(now(), 1e-3);
  QJsonArray coordinators;
  for (const auto &[id, c] : coordinators_) {
    const globalmap::Placement p = global_.placement(id);
    const ReceiverCounters &rc = c.receiver.counters();
    QJsonObject o{{"id", id},
                  {"joined", c.joined},
                  {"restarts", c.restarts},
                  {"silent", c.lastHeard < 0 || t - c.lastHeard > options_.silentAfter},
                  {"robots", int(c.poses.size())},
                  {"map_version", int(c.receiver.version())},
                  {"map_lines", int(c.receiver.map().lines.size())},
                  {"map_points", int(c.receiver.map().points.size())},
                  {"fragments", qint64(rc.fragments)},
                  {"fragments_duplicate", qint64(rc.duplicates)},
                  {"fragments_stale", qint64(rc.stale)},
                  {"full_map_requests", qint64(rc.fullRequests)},
                  {"grid_tiles", int(c.grid.tileCount())},
                  {"grid_tiles_received", qint64(c.grid.counters().tiles)},
                  {"grid_tiles_stale", qint64(c.grid.counters().stale)},
                  {"grid_tiles_refused", qint64(c.grid.counters().undecodable + c.grid.counters().staleGeometry)},
                  {"messages", qint64(c.messages)},
                  {"bytes_received", qint64(c.bytesReceived)},
                  {"bytes_per_second", c.lastHeard > c.firstHeard ? double(c.bytesReceived) / (c.lastHeard - c.firstHeard) : 0.0},
                  {"placement", globalmap::placementName(p.kind)},
                  {"reason", QString::fromStdString(p.reason)}};
    if (p.placed()) {
      o.insert("transform", poseJson(p.pose));
      o.insert("transform_sigma", poseJson(p.covariance.diagonal().cwiseMax(0.0).cwiseSqrt()));
    }
    coordinators.append(o);
  }
  QJsonArray pairs;
  for (const auto &[key, s] : global_.pairStates())
    pairs.append(QJsonObject{{"reference", s.reference},
                             {"other", s.other},
                             {"status", globalmap::statusName(s.alignment.status)},
                             {"walls", s.alignment.best.walls},
                             {"second_walls", s.alignment.second.walls},
                             {"reason", QString::fromStdString(s.alignment.reason)}});
  const DatagramCounters &d = socket_->datagramCounters();
  const SocketCounters &s = socket_->counters();
  const ChannelCounters &ch = socket_->channelCounters();
  const MapSnapshotRow features = runtime::map_snapshot::featuresRow(global_.fused());
  const QJsonArray globalMap = QJsonDocument::fromJson(features.featuresJson.toUtf8()).array();
  return QJsonObject{{"deployment", options_.deployment.name},
                     {"frames", options_.deployment.framesKnown ? "known" : "unknown"},
                     {"seconds", t},
                     {"reference", global_.referenceCoordinator()},
                     {"coordinators", coordinators},
                     {"pairs", pairs},
                     {"global_map", globalMap},
                     {"global_lines", int(global_.fused().lines.size())},
                     {"global_grid", QJsonObject{{"cols", globalGrid_.cols()},
                                                 {"rows", globalGrid_.rows()},
                                                 {"resolution", globalGrid_.empty() ? 0.0 : globalGrid_.cellWidth()},
                                                 {"origin", QJsonArray{globalGrid_.origin().x, globalGrid_.origin().y}},
                                                 {"free_cells", qint64(globalGrid_.count(maps::CellState::Free))},
                                                 {"occupied_cells", qint64(globalGrid_.count(maps::CellState::Occupied))},
                                                 {"rebuilds", int(gridSeconds_.size())},
                                                 {"rebuild_median_ms", 1e3 * quantile(gridSeconds_, 0.5)},
                                                 {"rebuild_max_ms", 1e3 * quantile(gridSeconds_, 1.0)}}},
                     {"explore", QJsonObject{{"active", explore_.active},
                                             {"done", explore_.done},
                                             {"started", explore_.started},
                                             {"ended", explore_.ended},
                                             {"plans", explore_.plans},
                                             {"tours_sent", explore_.toursSent},
                                             {"stuck", explore_.stuck},
                                             {"plan_median_ms", 1e3 * quantile(explore_.planSeconds, 0.5)},
                                             {"plan_max_ms", 1e3 * quantile(explore_.planSeconds, 1.0)},
                                             {"free_m2",
                                              [this] {
                                                QJsonArray a;
                                                for (const auto &[t, m2] : explore_.freeArea) a.append(QJsonArray{t, m2});
                                                return a;
                                              }()},
                                             {"reason", QString::fromStdString(explore_.reason)}}},
                     {"datagrams", QJsonObject{{"received", qint64(s.datagramsReceived)},
                                               {"accepted", qint64(d.accepted)},
                                               {"too_short", qint64(d.tooShort)},
                                               {"bad_tag", qint64(d.badTag)},
                                               {"unknown_sender", qint64(d.unknownSender)},
                                               {"misdirected", qint64(d.misdirected)},
                                               {"replayed", qint64(d.replayed)},
                                               {"stale_session", qint64(d.staleSession)},
                                               {"frames_rejected", qint64(ch.framesRejected)},
                                               {"undecodable", qint64(ch.undecodable)},
                                               {"wrong_address", qint64(ch.wrongAddress)},
                                               {"presession_refused", qint64(ch.presessionRefused)},
                                               {"bytes_received", qint64(s.bytesReceived)},
                                               {"bytes_per_second_received", double(s.bytesReceived) / t},
                                               {"bytes_sent", qint64(s.bytesSent)}}},
                     {"updates", QJsonObject{{"count", int(updateSeconds_.size())},
                                             {"cpu_median_ms", 1e3 * quantile(updateSeconds_, 0.5)},
                                             {"cpu_p95_ms", 1e3 * quantile(updateSeconds_, 0.95)},
                                             {"cpu_max_ms", 1e3 * quantile(updateSeconds_, 1.0)},
                                             {"longest_tick_gap_ms", 1e3 * longestTickGap_}}}};
}

}  // namespace cairn::center
