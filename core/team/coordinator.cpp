#include "team/coordinator.h"

#include "common/run_clock.h"
#include "protocol/layout_loader.h"

#include <cmath>
#include <utility>

namespace cairn {

namespace {
qint64 nowMs() { return runClockMs(); }

QString moduleLabel(const ProtocolLayout &layout, uint8_t module) {
  const ModuleLayout *m = layout.module(module);
  return m ? QString::fromStdString(m->name) : QStringLiteral("module %1").arg(module);
}

// Equal up to the wire's resolution: half a scale step for integers, float precision for f32.
bool sameOnTheWire(const FieldSpec &spec, double a, double b) {
  if (spec.type == FieldType::F32) return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(a));
  return std::abs(a - b) <= std::abs(spec.scale) * 0.5 + 1e-12;
}
}  // namespace

Coordinator::Coordinator(ProtocolLayoutPtr defaultLayout, CoordinatorOptions options, QObject *parent)
    : QObject(parent), defaultLayout_(std::move(defaultLayout)), options_(options) {
  static const bool registered = [] {
    qRegisterMetaType<DecodedReport>();
    qRegisterMetaType<RequestResult>();
    qRegisterMetaType<LaserScan>();
    qRegisterMetaType<DepthCloud>();
    qRegisterMetaType<RangeBearingSightings>();
    qRegisterMetaType<Packet>();
    return true;
  }();
  Q_UNUSED(registered);
  tick_.setInterval(25);
  connect(&tick_, &QTimer::timeout, this, &Coordinator::onTick);
  tick_.start();
}

void Coordinator::addLink(Link *link) {
  links_.append(link);
  connect(link, &Link::packetsReceived, this, [this, link](const QList<ReceivedPacket> &p) { onPackets(link, p); });
  connect(link, &Link::stateChanged, this,
          [this, link](LinkState s, const QString &reason) { emit linkStateChanged(link->settings().name, s, reason); });
}

void Coordinator::setRobotLayout(uint8_t robot, ProtocolLayoutPtr layout) {
  layouts_[robot] = std::move(layout);
  if (robots_.contains(robot)) robots_[robot].layout = layoutOf(robot);
  emit robotLayoutChanged(robot);
}

void Coordinator::setRobotName(uint8_t robot, const QString &name) {
  names_[robot] = name;
  if (robots_.contains(robot)) robots_[robot].name = name;
}

ProtocolLayoutPtr Coordinator::layoutOf(uint8_t robot) const { return layouts_.value(robot, defaultLayout_); }

QList<RobotInfo> Coordinator::robots() const {
  QList<RobotInfo> list = robots_.values();
  std::sort(list.begin(), list.end(), [](const auto &a, const auto &b) { return a.id < b.id; });
  return list;
}

std::optional<RobotInfo> Coordinator::robot(uint8_t id) const {
  auto it = robots_.find(id);
  if (it == robots_.end()) return std::nullopt;
  return *it;
}

void Coordinator::onPackets(Link *link, const QList<ReceivedPacket> &packets) {
  for (const auto &rp : packets)
    if (rp.packet.kind == PacketKind::Report) handleReport(link, rp);
}

QString Coordinator::decode(const ReceivedPacket &rp, DecodedReport &report) const {
  const uint8_t src = rp.packet.src;
  report.robot = src;
  report.receivedAtMs = rp.receivedAtMs;
  report.packet = rp.packet;
  report.layout = robots_.contains(src) ? robots_.value(src).layout : layoutOf(src);
  report.packetLayout = report.layout->find(PacketKind::Report, rp.packet.type);
  if (!report.packetLayout)
    return QStringLiteral("report type 0x%1 is not in robot %2's layout '%3'")
        .arg(rp.packet.type, 2, 16, QChar('0'))
        .arg(src)
        .arg(QString::fromStdString(report.layout->name));
  report.values = decodePayload(*report.packetLayout, rp.packet.payload());
  if (!report.values.ok())  // a robot of another layout version, most often: name the one tried
    return QStringLiteral("robot %1's %2 report does not decode by layout '%3' version %4: %5")
        .arg(src)
        .arg(QString::fromStdString(report.packetLayout->name), QString::fromStdString(report.layout->name))
        .arg(report.layout->version)
        .arg(QString::fromStdString(report.values.error));
  return {};
}

quint64 Coordinator::refusedReports(const QString &linkName) const { return refused_.value(linkName); }

void Coordinator::handleReport(Link *link, const ReceivedPacket &rp) {
  const uint8_t src = rp.packet.src;
  const bool known = robots_.contains(src);
  const QString linkName = link ? link->settings().name : QString();
  DecodedReport report;
  QString problem = decode(rp, report);
  // Robots are admitted, not assumed: a first report that is not a well-formed report of
  // the layout, or that claims an ID no robot can have, makes no robot. It is counted
  // against the link (noise or a spoofer there), not against a robot it would invent.
  if (!known && (src == options_.consoleId || src == frame::kBroadcastId))
    problem = QStringLiteral("source ID %1 is %2: no robot has it").arg(src).arg(src ? "the console's" : "broadcast");
  if (!known && !problem.isEmpty()) {
    ++refused_[linkName];
    emit decodeFailed(src, rp,
                      problem + QStringLiteral(" (not admitted as a robot; a robot of another layout is admitted once its "
                                               "layout is given for its ID)"));
    return;
  }
  RobotInfo &info = robots_[src];
  if (!known) {
    info.id = src;
    info.name = names_.value(src);
    info.layout = report.layout;
  }
  info.linkName = linkName;
  info.lastSeenMs = rp.receivedAtMs;
  info.lastHeardMs = nowMs();
  ++info.packets;
  const bool wasSilent = std::exchange(info.silent, false);
  robotLinks_[src] = link;
  if (!problem.isEmpty()) {  // a robot known already: an unknown one with a problem was refused above
    if (wasSilent) emit robotHeardAgain(src);
    ++info.decodeErrors;
    emit decodeFailed(src, rp, problem);
    return;
  }

  const uint8_t type = rp.packet.type;
  bool restarted = false;
  bool layoutSwitched = false;
  if (type == packet_type::kBootUp) {
    const int bootCount = static_cast<int>(report.values.value("boot_count", -1));
    info.firmwareVersion = static_cast<int>(report.values.value("firmware_version", -1));
    info.robotClass = static_cast<int>(report.values.value("robot_class", -1));
    info.moduleMask = static_cast<quint32>(report.values.value("module_mask", 0));
    // A boot-up from a robot we knew restarted it, unless it is the same boot heard again
    // (a repeated frame must not make the console query the sender again).
    restarted = known && bootCount != info.bootCount;
    info.bootCount = bootCount;
    // A Cairn robot says by its firmware version which shipped layout its reports follow
    // (1.1 and older: no acquisition times); a layout given for the robot is kept.
    if (isBuiltinRobotLayout(info.layout)) {
      const ProtocolLayoutPtr spoken = builtinRobotLayoutForFirmware(info.firmwareVersion);
      if (spoken != info.layout) {
        info.layout = spoken;
        layoutSwitched = true;
      }
    }
  }
  // Announced after its boot-up is read, so whoever listens knows what the robot carries.
  if (!known) emit robotDiscovered(src);
  if (layoutSwitched) emit robotLayoutChanged(src);
  if (wasSilent) emit robotHeardAgain(src);
  if (type == packet_type::kBootUp) {
    if (restarted) emit robotRebooted(src, info.bootCount);
  } else if (type == packet_type::kAck) {
    emit ackReceived(src, static_cast<int>(report.values.value("command")), static_cast<int>(report.values.value("module")),
                     static_cast<int>(report.values.value("status")));
  } else if (report.packetLayout->role == ModuleRole::Data && DepthCloudAssembler::isFragment(report.values)) {
    for (const auto &cloud : depth_.add(src, report.values, rp.receivedAtMs / 1000.0, info.lastHeardMs / 1000.0))
      emit depthCloudReceived(cloud);
  } else if (report.packetLayout->role == ModuleRole::Data && report.values.find("fragment_count")) {
    for (const auto &scan : laser_.add(src, report.values, rp.receivedAtMs / 1000.0, info.lastHeardMs / 1000.0))
      emit laserScanReceived(scan);
  } else if (report.packetLayout->role == ModuleRole::Data && report.packetLayout->name == kRangeBearingPacket) {
    std::string error;
    RangeBearingSightings sightings;
    sightings.robot = src;
    sightings.receivedAt = rp.receivedAtMs / 1000.0;
    sightings.deviceTime = report.values.deviceTime();
    sightings.readings = rangeBearingReadings(report.values, &error);
    if (!error.empty()) {
      ++info.decodeErrors;
      emit decodeFailed(src, rp, QString::fromStdString(error));
      return;
    }
    emit rangeBearingReceived(sightings);
  }
  matchReply(report);
  emit reportReceived(report);
}

void Coordinator::matchReply(const DecodedReport &report) {
  const PacketLayout &pl = *report.packetLayout;
  for (qsizetype i = 0; i < requests_.size(); ++i) {
    Request &r = requests_[i];
    if (r.robot != report.robot) continue;
    if (r.step == Step::AwaitAck && report.packet.type == packet_type::kAck &&
        static_cast<int>(report.values.value("module")) == r.module &&
        static_cast<int>(report.values.value("command")) == r.commandType) {
      const int status = static_cast<int>(report.values.value("status"));
      if (status != 0) {
        const FieldSpec *spec = pl.field("status");
        const std::string name = spec ? spec->enumName(status) : std::string();
        r.ackOutcome = QStringLiteral("robot %1 refused the %2 settings (%3)")
                           .arg(report.robot)
                           .arg(moduleLabel(*report.layout, r.module))
                           .arg(name.empty() ? QString::number(status) : QString::fromStdString(name));
      }
      readBack(r);
      return;
    }
    if (r.step == Step::AwaitSettings && pl.role == ModuleRole::Settings && pl.module == r.module) {
      if (!r.sent.empty()) {
        RequestResult result;
        QStringList mismatches;
        for (const auto &[name, values] : r.sent) {
          const FieldValue *got = report.values.find(name);
          if (!got || !got->spec || got->values.size() != values.size()) {
            mismatches << QString::fromStdString(name);
            continue;
          }
          for (std::size_t k = 0; k < values.size(); ++k)
            if (!sameOnTheWire(*got->spec, values[k], got->values[k])) {
              mismatches << QStringLiteral("%1: sent %2, robot holds %3")
                                .arg(QString::fromStdString(name), QString::fromStdString(formatValue(*got->spec, values[k])),
                                     QString::fromStdString(formatValue(*got->spec, got->values[k])));
              break;
            }
        }
        const bool ok = r.ackOutcome.isEmpty() && mismatches.isEmpty();
        Request done = r;
        requests_.removeAt(i);
        RequestResult res{done.id,
                          done.robot,
                          done.module,
                          ok,
                          ok ? QStringLiteral("robot %1 holds the new %2 settings")
                                   .arg(done.robot)
                                   .arg(moduleLabel(*report.layout, done.module))
                             : (done.ackOutcome.isEmpty() ? QStringLiteral("robot %1 holds other %2 settings than were sent")
                                                                .arg(done.robot)
                                                                .arg(moduleLabel(*report.layout, done.module))
                                                          : done.ackOutcome),
                          report.values,
                          mismatches};
        emit requestFinished(res);
      } else {
        Request done = r;
        requests_.removeAt(i);
        const QString what = done.ackOutcome.isEmpty() ? QStringLiteral("settings of %1 read from robot %2")
                                                             .arg(moduleLabel(*report.layout, done.module))
                                                             .arg(done.robot)
                                                       : done.ackOutcome;
        emit requestFinished(RequestResult{done.id, done.robot, done.module, done.ackOutcome.isEmpty(), what, report.values, {}});
      }
      return;
    }
    if (r.step == Step::AwaitData && pl.role == ModuleRole::Data && pl.module == r.module) {
      Request done = r;
      requests_.removeAt(i);
      emit requestFinished(
          RequestResult{done.id, done.robot, done.module, true, QStringLiteral("data report received"), report.values, {}});
      return;
    }
  }
}

QByteArray Coordinator::encodeCommand(uint8_t robot, const QString &packetName, const FieldInputs &values, QString *error) const {
  const ProtocolLayoutPtr layout = layoutOf(robot);
  const PacketLayout *pl = layout->findByName(packetName.toStdString());
  if (!pl || pl->kind != PacketKind::Command) {
    *error = QStringLiteral("robot %1's layout '%2' has no command '%3'")
                 .arg(robot)
                 .arg(QString::fromStdString(layout->name), packetName);
    return {};
  }
  const auto encoded = encodePayload(*pl, values);
  if (!encoded.ok()) {
    *error = QStringLiteral("%1: %2").arg(packetName, QString::fromStdString(encoded.error));
    return {};
  }
  Packet p;
  p.kind = PacketKind::Command;
  p.dst = robot;
  p.src = options_.consoleId;
  p.type = pl->type;
  p.setPayload(encoded.bytes);
  const auto bytes = buildFrame(p);
  return QByteArray(reinterpret_cast<const char *>(bytes.data()), static_cast<qsizetype>(bytes.size()));
}

QString Coordinator::transmit(uint8_t robot, const QByteArray &frame) {
  if (Link *link = robotLinks_.value(robot)) {
    if (link->state() != LinkState::Up)
      return QStringLiteral("robot %1's link %2 is %3").arg(robot).arg(link->settings().name, toString(link->state()));
    link->sendRaw(frame);
    announceSent(robot, frame);
    return {};
  }
  int sent = 0;  // never heard from: try every open link
  for (const auto &link : links_)
    if (link && link->state() == LinkState::Up) {
      link->sendRaw(frame);
      ++sent;
    }
  if (!sent) return QStringLiteral("no open link to reach robot %1").arg(robot);
  announceSent(robot, frame);
  return {};
}

void Coordinator::announceSent(uint8_t robot, const QByteArray &frame) {
  if (frame.size() < static_cast<qsizetype>(frame::kOverheadBytes)) return;
  const auto *bytes = reinterpret_cast<const uint8_t *>(frame.constData());
  Packet p;
  p.kind = static_cast<PacketKind>(bytes[0]);
  p.dst = bytes[frame::kDstOffset];
  p.src = bytes[frame::kSrcOffset];
  p.type = bytes[frame::kTypeOffset];
  p.setPayload({bytes + frame::kTypeOffset + 1, static_cast<std::size_t>(frame.size()) - frame::kOverheadBytes});
  emit commandSent(robot, p);
}

QString Coordinator::sendCommand(uint8_t robot, const QString &packetName, const FieldInputs &values) {
  QString error;
  const QByteArray frame = encodeCommand(robot, packetName, values, &error);
  if (frame.isEmpty()) return error;
  return transmit(robot, frame);
}

QString Coordinator::sendVelocity(uint8_t robot, double v, double w) {
  return sendCommand(robot, QStringLiteral("Velocity"), {{"v", {v}}, {"w", {w}}});
}

quint64 Coordinator::startRequest(Request r, const QString &packetName, const FieldInputs &values) {
  r.id = nextRequestId_++;
  r.attemptsLeft = options_.attempts;
  QString error;
  r.frame = encodeCommand(r.robot, packetName, values, &error);
  if (!r.frame.isEmpty()) r.commandType = static_cast<uint8_t>(r.frame[frame::kTypeOffset]);
  if (r.frame.isEmpty() || !(error = transmit(r.robot, r.frame)).isEmpty()) {
    const RequestResult res{r.id, r.robot, r.module, false, error, {}, {}};
    QMetaObject::invokeMethod(
        this, [this, res] { emit requestFinished(res); }, Qt::QueuedConnection);
    return r.id;
  }
  --r.attemptsLeft;
  r.deadlineMs = nowMs() + options_.replyTimeoutMs;
  requests_.append(std::move(r));
  return requests_.back().id;
}

quint64 Coordinator::requestModuleSettings(uint8_t robot, uint8_t module) {
  Request r;
  r.robot = robot;
  r.module = module;
  r.step = Step::AwaitSettings;
  return startRequest(std::move(r), QStringLiteral("GetModuleSettings"), {{"module", {double(module)}}});
}

quint64 Coordinator::requestModuleData(uint8_t robot, uint8_t module) {
  Request r;
  r.robot = robot;
  r.module = module;
  r.step = Step::AwaitData;
  return startRequest(std::move(r), QStringLiteral("GetModuleData"), {{"module", {double(module)}}});
}

quint64 Coordinator::updateModuleSettings(uint8_t robot, uint8_t module, const FieldInputs &settings) {
  Request r;
  r.robot = robot;
  r.module = module;
  r.step = Step::AwaitAck;
  r.sent = settings;
  const ModuleLayout *m = layoutOf(robot)->module(module);
  if (!m) {
    const quint64 id = nextRequestId_++;
    const RequestResult res{
        id, robot, module, false, QStringLiteral("robot %1 has no module %2 in its layout").arg(robot).arg(module), {}, {}};
    QMetaObject::invokeMethod(
        this, [this, res] { emit requestFinished(res); }, Qt::QueuedConnection);
    return id;
  }
  return startRequest(std::move(r), QStringLiteral("Update%1Settings").arg(QString::fromStdString(camelCase(m->name))), settings);
}

quint64 Coordinator::restoreModuleDefaults(uint8_t robot, uint8_t module) {
  Request r;
  r.robot = robot;
  r.module = module;
  r.step = Step::AwaitAck;
  return startRequest(std::move(r), QStringLiteral("DefaultModuleSettings"), {{"module", {double(module)}}});
}

void Coordinator::readBack(Request &r) {
  r.step = Step::AwaitSettings;
  QString error;
  r.frame = encodeCommand(r.robot, QStringLiteral("GetModuleSettings"), {{"module", {double(r.module)}}}, &error);
  r.attemptsLeft = options_.attempts - 1;
  r.deadlineMs = nowMs() + options_.replyTimeoutMs;
  if (r.frame.isEmpty() || !(error = transmit(r.robot, r.frame)).isEmpty()) finish(r, false, error);
}

void Coordinator::finish(Request &r, bool ok, const QString &message, DecodedPayload settings) {
  const RequestResult res{r.id, r.robot, r.module, ok, message, std::move(settings), {}};
  const quint64 id = r.id;
  requests_.removeIf([id](const Request &x) { return x.id == id; });
  emit requestFinished(res);
}

void Coordinator::onTick() {
  const qint64 now = nowMs();
  // A tick long overdue means this thread was busy: reports may be waiting in its queue,
  // so silence is not judged on this one.
  const bool onTime = lastTickMs_ == 0 || now - lastTickMs_ < std::max(250, options_.silentAfterMs / 2);
  lastTickMs_ = now;
  if (options_.silentAfterMs > 0 && onTime) {
    QList<QPair<uint8_t, qint64>> fellSilent;
    for (RobotInfo &info : robots_)
      if (!info.silent && info.lastHeardMs > 0 && now - info.lastHeardMs >= options_.silentAfterMs) {
        info.silent = true;
        fellSilent.append({info.id, now - info.lastHeardMs});
      }
    for (const auto &[robot, silentMs] : fellSilent) emit robotSilent(robot, silentMs);
  }
  for (const auto &scan : laser_.expire(now / 1000.0)) emit laserScanReceived(scan);
  depth_.expire(now / 1000.0);
  for (qsizetype i = 0; i < requests_.size(); ++i) {
    Request &r = requests_[i];
    if (now < r.deadlineMs) continue;
    if (r.step == Step::AwaitAck) {  // no Ack: auto-ACK may be off; the read-back tells
      readBack(r);
      continue;
    }
    if (r.attemptsLeft > 0) {
      --r.attemptsLeft;
      r.deadlineMs = now + options_.replyTimeoutMs;
      if (transmit(r.robot, r.frame).isEmpty()) continue;
    }
    const ProtocolLayoutPtr layout = layoutOf(r.robot);
    finish(r, false,
           QStringLiteral("robot %1 did not answer for %2 after %3 attempts")
               .arg(r.robot)
               .arg(moduleLabel(*layout, r.module))
               .arg(options_.attempts));
    --i;
  }
}

}  // namespace cairn
