#include "center/coordinator_uplink.h"

#include "globalmap/map_transform.h"
#include "runtime/waypoint_commands.h"
#include "slam/pose_composition.h"

#include <QDateTime>
#include <QLoggingCategory>

namespace cairn::center {

namespace {

Q_LOGGING_CATEGORY(lcUplink, "cairn.center.uplink")

constexpr int kTickMs = 100;

std::array<float, 6> upperTriangle(const Eigen::Matrix3d &c) {
  return {float(c(0, 0)), float(c(0, 1)), float(c(0, 2)), float(c(1, 1)), float(c(1, 2)), float(c(2, 2))};
}

}  // namespace

std::optional<CoordinatorUplinkOptions> uplinkOptions(const QString &centerUri, int coordinatorId, const QString &keyPath,
                                                      const runtime::Scenario *scenario, QString *error) {
  auto fail = [error](const QString &why) {
    if (error) *error = why;
    return std::nullopt;
  };
  const QStringList hostPort =
      centerUri.startsWith(QLatin1String("udp:")) ? centerUri.mid(4).split(QLatin1Char(':')) : QStringList();
  bool portOk = false;
  const uint port = hostPort.size() == 2 ? hostPort[1].toUInt(&portOk) : 0;
  const QHostAddress host(hostPort.value(0) == QLatin1String("localhost") ? QStringLiteral("127.0.0.1") : hostPort.value(0));
  if (!portOk || port == 0 || port > 65535 || host.isNull())
    return fail(QStringLiteral("the center needs udp:HOST:PORT with a numeric host address, not '%1'").arg(centerUri));
  if (coordinatorId < 1 || coordinatorId > kMaxCoordinatorId)
    return fail(QStringLiteral("a coordinator ID is 1-%1, not %2").arg(kMaxCoordinatorId).arg(coordinatorId));
  const KeyLoadResult key = loadKeyFile(keyPath);
  if (!key.ok()) return fail(key.error);
  CoordinatorUplinkOptions o;
  o.coordinatorId = coordinatorId;
  o.center = {host, quint16(port)};
  o.key = *key.key;
  if (scenario && !scenario->robots.isEmpty()) {
    const auto &first = scenario->robots.front();
    o.frame = Eigen::Vector3d(first.x, first.y, first.theta);
  }
  return o;
}

CoordinatorUplink::CoordinatorUplink(runtime::TeamRuntime &runtime, CoordinatorUplinkOptions options, QObject *parent)
    : QObject(parent), runtime_(runtime), options_(std::move(options)), gridSender_(options_.grid) {
  ChannelOptions channel;
  channel.key = options_.key;
  channel.ownId = uint8_t(options_.coordinatorId);
  channel.bootEpoch = currentBootEpoch();
  channel.peers = {kCenterId};
  channel.session = channel.bootEpoch;  // the center seals with our epoch: its datagrams to an older start of ours are refused
  socket_ = new MessageSocket(channel, this);
  socket_->setHandler([this](const ReceivedMessage &m) { onMessage(m); });
  connect(&runtime_, &runtime::TeamRuntime::snapshotReady, this, &CoordinatorUplink::onSnapshot);
  timer_.setInterval(kTickMs);
  connect(&timer_, &QTimer::timeout, this, &CoordinatorUplink::tick);
}

CoordinatorUplink::~CoordinatorUplink() {
  if (session_ && latest_) {
    sender_.setMap(*latest_);
    for (const auto &f : sender_.packetsToSend(now())) send(f);
    sendPoses();
  }
  socket_->flush();
}

QString CoordinatorUplink::start() {
  if (QString error = socket_->bind(0); !error.isEmpty()) return error;
  startMs_ = QDateTime::currentMSecsSinceEpoch();
  timer_.start();
  tick();
  return {};
}

double CoordinatorUplink::now() const { return (QDateTime::currentMSecsSinceEpoch() - startMs_) / 1000.0; }

void CoordinatorUplink::send(const CenterMessage &message) {
  if (const QString error = socket_->send(message, kCenterId, options_.center, session_); !error.isEmpty())
    qCWarning(lcUplink) << "coordinator" << options_.coordinatorId << ":" << error;
}

void CoordinatorUplink::onSnapshot(const slam::SlamSnapshot &snapshot) {
  // The runtime's frame → the coordinator's: T = frame⁻¹, known exactly (no covariance).
  latest_ = globalmap::transformSnapshot(snapshot, slam::invertPose(options_.frame));
  mapDirty_ = true;
}

void CoordinatorUplink::sendPoses() {
  if (!latest_) return;
  RobotPoses poses;
  poses.mapTime = latest_->time;
  auto flushPoses = [&] {
    if (poses.robots.empty()) return;
    send(poses);
    ++counters_.posesSent;
    poses.robots.clear();
  };
  for (const auto &r : latest_->robots) {
    poses.robots.push_back({uint8_t(r.id), r.pose, upperTriangle(r.covariance)});
    if (poses.robots.size() == kMaxPosesPerPacket) flushPoses();
  }
  flushPoses();
}

void CoordinatorUplink::tick() {
  const double t = now();
  if (session_ && t - lastFromCenter_ > options_.centerSilentAfter) {
    qCInfo(lcUplink) << "coordinator" << options_.coordinatorId << ": the center is silent; greeting it again";
    session_ = 0;
  }
  if (!session_) {
    if (t - lastHello_ >= options_.helloInterval) {
      Hello hello;
      hello.coordinatorId = uint8_t(options_.coordinatorId);
      hello.bootEpoch = socket_->bootEpoch();
      if (latest_)
        for (const auto &r : latest_->robots) hello.robots.push_back({uint8_t(r.id), RobotClass::Ground});
      send(hello);
      ++counters_.hellos;
      lastHello_ = t;
    }
    socket_->flush();
    return;
  }
  if (t - lastPoses_ >= options_.poseInterval) {
    sendPoses();
    lastPoses_ = t;
  }
  if (mapDirty_ && latest_ && t - lastMap_ >= options_.mapInterval) {
    sender_.setMap(*latest_);
    mapDirty_ = false;
    lastMap_ = t;
  }
  for (const auto &fragment : sender_.packetsToSend(t)) send(fragment);
  if (runtime_.grid() && t - lastGrid_ >= options_.gridInterval) {
    // The grid's axes are the runtime's frame: in the coordinator's frame they lie at frame⁻¹.
    gridSender_.setGrid(runtime_.grid()->occupancy(), slam::invertPose(options_.frame), t);
    lastGrid_ = t;
  }
  for (const auto &tile : gridSender_.packetsToSend(t)) send(tile);
  socket_->flush();
}

void CoordinatorUplink::onMessage(const ReceivedMessage &m) {
  lastFromCenter_ = now();
  if (const auto *ack = std::get_if<HelloAck>(&m.message)) {
    if (ack->coordinatorEpoch != socket_->bootEpoch()) return;  // answers an older start of ours
    if (ack->sessionNonce != session_) {
      // A new center session (first contact or the center started again): it holds nothing
      // of ours, so everything goes again, in full.
      session_ = ack->sessionNonce;
      done_.clear();
      sender_.onFullMapRequested();
      gridSender_.resendAll();
      ++counters_.sessions;
      qCInfo(lcUplink) << "coordinator" << options_.coordinatorId << "joined the center";
    }
    return;
  }
  if (!session_) return;
  if (const auto *ack = std::get_if<MapAck>(&m.message)) {
    sender_.onAck(*ack);
  } else if (const auto *gridAck = std::get_if<GridAck>(&m.message)) {
    gridSender_.onAck(*gridAck);
  } else if (std::holds_alternative<RequestFullMap>(m.message)) {
    sender_.onFullMapRequested();
  } else if (std::holds_alternative<RequestPoses>(m.message)) {
    sendPoses();
  } else if (const auto *w = std::get_if<Waypoints>(&m.message)) {
    onCommand(w->commandId, *w);
  } else if (const auto *s = std::get_if<Stop>(&m.message)) {
    onCommand(s->commandId, *s);
  } else if (const auto *e = std::get_if<Explore>(&m.message)) {
    onCommand(e->commandId, *e);
  }
}

void CoordinatorUplink::onCommand(uint32_t commandId, const CenterMessage &command) {
  // At least once on the wire, once in effect: a command whose ack was lost comes again.
  if (done_.count(commandId)) {
    ++counters_.commandsRepeated;
    send(CommandAck{commandId, CommandStatus::Accepted});
    return;
  }
  CommandStatus status = CommandStatus::Accepted;
  if (const auto *w = std::get_if<Waypoints>(&command)) {
    QList<runtime::ScenarioWaypoint> tour;
    for (const auto &p : w->waypoints) {
      const Eigen::Vector3d world = slam::composePoses(options_.frame, p);
      tour.append({world.x(), world.y(), world.z()});
    }
    runtime_.setTour(w->robot, tour);
  } else if (const auto *s = std::get_if<Stop>(&command)) {
    QList<int> robots;
    if (s->robot != 0) {
      robots.append(s->robot);
    } else if (latest_) {
      for (const auto &r : latest_->robots) robots.append(r.id);
    }
    for (const int r : robots)
      if (!runtime_.tours()->sendMode(r, runtime::ControlMode::Manual).isEmpty()) status = CommandStatus::Failed;
  } else {
    // Exploring an area is planned at the center (it has the fused grid); a coordinator takes
    // the tours that come of it, not the area itself.
    status = CommandStatus::Rejected;
  }
  if (status == CommandStatus::Accepted) {
    done_.insert(commandId);
    ++counters_.commandsTaken;
  } else {
    ++counters_.commandsRefused;
  }
  send(CommandAck{commandId, status});
  socket_->flush();
}

}  // namespace cairn::center
