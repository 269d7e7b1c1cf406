#include "center/control_center.h"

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
}

ControlCenter::~ControlCenter() {
  // Only while one is in flight: Qt's empty and taken futures never say they are finished.
  if (updateInFlight_) updateWatcher_.waitForFinished();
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
  tick();
  return {};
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
  for (auto &[id, cmd] : commands_) {
    if (cmd.status || cmd.tries >= options_.commandTries || t - cmd.lastSent < options_.commandResend) continue;
    auto c = coordinators_.find(cmd.coordinator);
    if (c == coordinators_.end() || !c->second.joined) continue;
    ++cmd.tries;
    cmd.lastSent = t;
    sendTo(c->second, cmd.message);
  }
  if (mapChanged_ && !updating() && t - lastUpdate_ >= options_.updateInterval) startGlobalMapUpdate();
  socket_->flush();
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
