#include "runtime/tour_controller.h"

#include "common/run_clock.h"
#include "slam/pose_composition.h"
#include "team/coordinator.h"

#include <QLoggingCategory>
#include <QTimer>

#include <cmath>

namespace cairn::runtime {

Q_LOGGING_CATEGORY(lcTours, "cairn.runtime.tours")

namespace {

double field(const DecodedPayload &d, std::string_view name) {
  const FieldValue *f = d.find(name);
  return f && !f->values.empty() ? f->values.front() : std::nan("");
}

const QString kWaypoints = QStringLiteral("Waypoints");
const QString kMode = QStringLiteral("Mode");

}  // namespace

TourController::TourController(Coordinator *coordinator, TourControllerOptions options, QObject *parent)
    : QObject(parent), coordinator_(coordinator), options_(options), navigation_(coordinator) {
  connect(&navigation_, &CoordinatorNavigation::progress, this,
          [this](int robot, int index, int count, double atMs) { onNavigationProgress(robot, index, count, qint64(atMs)); });
  connect(coordinator_, &Coordinator::robotDiscovered, this, [this](uint8_t robot) { onRobotHeard(robot); });
  connect(coordinator_, &Coordinator::ackReceived, this,
          [this](uint8_t robot, int command, int, int status) { onAck(robot, command, status); });
  connect(coordinator_, &Coordinator::robotRebooted, this, [this](uint8_t robot, int bootCount) {
    lastDeadReckoning_.remove(robot);  // the restarted robot counts from a new origin
    interrupt(robot, QStringLiteral("restarted (boot %1)").arg(bootCount));
  });
  connect(coordinator_, &Coordinator::robotSilent, this, [this](uint8_t robot, qint64 silentMs) {
    interrupt(robot, QStringLiteral("fell silent (nothing heard for %1 s)").arg(silentMs / 1000.0, 0, 'f', 1));
  });
  connect(coordinator_, &Coordinator::reportReceived, this, [this](const DecodedReport &report) {
    if (!report.packetLayout) return;
    if (report.packetLayout->name == "WaypointNavigationData")
      onNavigationReport(report);
    else if (report.packetLayout->name == "Error")
      onErrorReport(report);
  });
}

double TourController::now() const { return (runClockMs() - originMs_) / 1000.0; }

QString TourController::commandName(int robot, int type) const {
  const ProtocolLayoutPtr layout = coordinator_->layoutOf(uint8_t(robot));
  if (!layout) return {};
  for (const QString &name : {kWaypoints, kMode})
    if (const PacketLayout *p = layout->findByName(name.toStdString()); p && int(p->type) == type) return name;
  return {};
}

QString TourController::ackStatusName(int robot, int status) const {
  if (const ProtocolLayoutPtr layout = coordinator_->layoutOf(uint8_t(robot)))
    if (const PacketLayout *ack = layout->findByName("Ack"))
      if (const FieldSpec *f = ack->field("status"))
        if (const std::string n = f->enumName(status); !n.empty()) return QString::fromStdString(n);
  return QString::number(status);
}

void TourController::setCorrection(int robot, const Eigen::Vector3d &correction) {
  correction_.insert(robot, correction);
  resendIfCorrectionMoved(robot);
}

void TourController::setTour(int robot, const QList<ScenarioWaypoint> &tour) {
  waiting_.insert(robot, tour);
  if (coordinator_->robot(uint8_t(robot))) onRobotHeard(robot);
}

void TourController::interrupt(int robot, const QString &what) {
  const auto t = driving_.find(robot);
  if (t == driving_.end() || t->finished || t->interrupted) return;
  t->interrupted = true;
  t->acksPending = 0;
  const QString reason = QStringLiteral("robot %1 %2 at waypoint %3 of %4: its tour is stopped, not sent again")
                             .arg(robot)
                             .arg(what)
                             .arg(t->reached)
                             .arg(t->waypoints.size());
  qCWarning(lcTours).noquote() << reason;
  emit tourInterrupted(robot, t->reached, reason);
  emit problem(reason);
  if (stopped_) return;
  // The robot may still hear us: manual mode first, so that the zero velocity holds.
  if (const QString error = sendMode(robot, ControlMode::Manual); !error.isEmpty())
    emit problem(QStringLiteral("robot %1 not switched to manual: %2").arg(robot).arg(error));
  if (const QString error = coordinator_->sendVelocity(uint8_t(robot), 0.0, 0.0); !error.isEmpty())
    emit problem(QStringLiteral("robot %1 not stopped: %2").arg(robot).arg(error));
}

void TourController::onRobotHeard(int robot) {
  const auto it = waiting_.find(robot);
  if (it == waiting_.end() || stopped_) return;
  Tour tour;
  tour.waypoints = *it;
  waiting_.erase(it);
  const int count = int(tour.waypoints.size());
  driving_.insert(robot, tour);  // replaces a tour still being driven
  if (const QString error = uploadWaypoints(robot, uploadCorrection(robot)); !error.isEmpty()) {
    emit problem(QStringLiteral("robot %1's tour not sent: %2").arg(robot).arg(error));
    driving_.remove(robot);
    return;
  }
  if (const QString error = sendMode(robot, ControlMode::Autonomous); !error.isEmpty()) {
    emit problem(QStringLiteral("robot %1 not switched to autonomous: %2").arg(robot).arg(error));
    return;
  }
  qCInfo(lcTours) << "robot" << robot << "drives a tour of" << count << "waypoints";
  emit tourSent(robot, count);
}

QString TourController::sendTour(int robot, const QList<ScenarioWaypoint> &tour) {
  if (stopped_) return QStringLiteral("the team runtime has stopped");
  waiting_.remove(robot);  // the operator's tour replaces a scenario tour not sent yet
  Tour t;
  t.waypoints = tour;
  driving_.insert(robot, t);
  const QString error = uploadWaypoints(robot, uploadCorrection(robot));
  if (!error.isEmpty()) driving_.remove(robot);
  return error;
}

QString TourController::sendMode(int robot, ControlMode mode) {
  if (stopped_) return QStringLiteral("the team runtime has stopped");
  if (navigation_.serves(robot)) {
    navigation_.setMode(robot, mode);
    emit modeTaken(robot);
    return {};
  }
  return coordinator_->sendCommand(uint8_t(robot), kMode, modeInputs(mode));
}

Eigen::Vector3d TourController::uploadCorrection(int robot) const {
  const Eigen::Vector3d start = startPoses_.value(robot, Eigen::Vector3d::Zero());
  return options_.poseCorrection ? correction_.value(robot, start) : start;
}

QString TourController::uploadWaypoints(int robot, const Eigen::Vector3d &correction) {
  Tour &tour = driving_[robot];
  tour.first = tour.reached;
  QList<ScenarioWaypoint> local;
  for (qsizetype i = tour.first; i < tour.waypoints.size(); ++i) {
    const ScenarioWaypoint &w = tour.waypoints[i];
    const Eigen::Vector3d p = slam::relativePose(correction, Eigen::Vector3d(w.x, w.y, w.theta));
    local.append({p.x(), p.y(), p.z()});
  }
  if (navigation_.serves(robot)) {
    // The stand-in holds the list at once: no packets, no Acks to wait for.
    if (const QString refused = navigation_.setWaypoints(robot, local, false); !refused.isEmpty()) return refused;
    tour.acksPending = 0;
    tour.uploadedCount = int(local.size());
    tour.sentAt = now();
    tour.correction = correction;
    ++tour.uploads;
    emit tourHeld(robot, tour.uploadedCount);
    return {};
  }
  const std::vector<FieldInputs> packets = waypointPackets(local);
  for (std::size_t i = 0; i < packets.size(); ++i)
    if (const QString error = coordinator_->sendCommand(uint8_t(robot), kWaypoints, packets[i]); !error.isEmpty())
      return packets.size() > 1 ? QStringLiteral("packet %1 of %2: %3").arg(i + 1).arg(packets.size()).arg(error) : error;
  tour.acksPending = int(packets.size());
  tour.uploadedCount = int(local.size());
  tour.sentAt = now();
  tour.correction = correction;
  ++tour.uploads;
  return {};
}

void TourController::resendIfCorrectionMoved(int robot) {
  const auto t = driving_.find(robot);
  const auto c = correction_.constFind(robot);
  const auto dr = lastDeadReckoning_.constFind(robot);
  if (!options_.poseCorrection || stopped_ || t == driving_.end() || c == correction_.constEnd() ||
      dr == lastDeadReckoning_.constEnd())
    return;
  const double time = now();
  if (t->finished || t->interrupted || t->acksPending > 0 || time - t->sentAt < options_.correctionInterval) return;
  // The change measured where the robot is, not at the odometry frame's origin (far away,
  // a small turn of C would look like a large shift there).
  const Eigen::Vector3d d = slam::relativePose(slam::composePoses(t->correction, *dr), slam::composePoses(*c, *dr));
  if (d.head<2>().norm() < options_.correctionDistance && std::abs(d.z()) < options_.correctionAngle) return;
  if (const QString error = uploadWaypoints(robot, *c); !error.isEmpty()) {
    emit problem(QStringLiteral("robot %1's tour not sent: %2").arg(robot).arg(error));
    return;
  }
  qCDebug(lcTours) << "robot" << robot << "correction moved by" << d.head<2>().norm() << "m" << d.z()
                   << "rad: " << t->waypoints.size() - t->first << "waypoints sent again";
  emit tourResent(robot, int(t->waypoints.size() - t->first));
}

void TourController::onAck(int robot, int command, int status) {
  const QString name = commandName(robot, command);
  if (name.isEmpty()) return;
  if (status != 0) {
    const QString statusName = ackStatusName(robot, status);
    if (name == kWaypoints)
      if (const auto t = driving_.find(robot); t != driving_.end()) t->acksPending = 0;
    emit problem(QStringLiteral("robot %1 refused the %2 command (status %3)").arg(robot).arg(name).arg(status));
    emit commandRefused(robot, name, statusName);
    return;
  }
  if (name == kMode) {
    emit modeTaken(robot);
    return;
  }
  if (const auto t = driving_.find(robot); t != driving_.end() && t->acksPending > 0 && --t->acksPending == 0)
    emit tourHeld(robot, t->uploadedCount);
}

void TourController::onNavigationReport(const DecodedReport &report) {
  const double index = field(report.values, "index"), count = field(report.values, "count");
  if (!std::isfinite(index) || !std::isfinite(count)) return;
  onNavigationProgress(report.robot, int(index), int(count), report.receivedAtMs);
}

void TourController::onErrorReport(const DecodedReport &report) {
  const FieldSpec *code = report.packetLayout->field("code");
  const double raw = field(report.values, "code");
  if (!code || !std::isfinite(raw) || code->enumName(int64_t(raw)) != "bumper_contact") return;
  const int robot = report.robot;
  const auto t = driving_.find(robot);
  if (t == driving_.end() || t->finished || t->interrupted || t->backingOff || stopped_ || !(options_.backOffSpeed > 0)) return;
  // The firmware cancelled its velocity and holds navigation while the bumper is pressed;
  // a velocity command may drive it away (manual mode first, so navigation does not fight it).
  if (const QString error = sendMode(robot, ControlMode::Manual); !error.isEmpty())
    return emit problem(QStringLiteral("robot %1 hit something and cannot back off: %2").arg(robot).arg(error));
  if (const QString error = coordinator_->sendVelocity(uint8_t(robot), -options_.backOffSpeed, 0.0); !error.isEmpty())
    return emit problem(QStringLiteral("robot %1 hit something and cannot back off: %2").arg(robot).arg(error));
  t->backingOff = true;
  ++t->backOffs;
  qCInfo(lcTours) << "robot" << robot << "hit something on its tour: backing off" << options_.backOffSeconds << "s";
  emit backingOff(robot);
  QTimer::singleShot(int(options_.backOffSeconds * 1000), this, [this, robot] {
    const auto t = driving_.find(robot);
    if (t == driving_.end() || !t->backingOff) return;
    t->backingOff = false;
    if (stopped_) return;
    coordinator_->sendVelocity(uint8_t(robot), 0.0, 0.0);
    if (t->finished || t->interrupted) return;
    if (const QString error = uploadWaypoints(robot, uploadCorrection(robot)); !error.isEmpty())
      return emit problem(QStringLiteral("robot %1's tour not sent after backing off: %2").arg(robot).arg(error));
    if (const QString error = sendMode(robot, ControlMode::Autonomous); !error.isEmpty())
      emit problem(QStringLiteral("robot %1 not switched to autonomous after backing off: %2").arg(robot).arg(error));
  });
}

void TourController::onNavigationProgress(int robot, int index, int count, qint64 receivedAtMs) {
  const auto t = driving_.find(robot);
  if (t == driving_.end() || t->finished || t->interrupted) return;
  const double time = (receivedAtMs - originMs_) / 1000.0;
  if (t->acksPending > 0) {
    // Still the previous list's reports, unless the robot sends no Acks at all.
    if (time - t->sentAt < 3.0 || count != t->uploadedCount) return;
    t->acksPending = 0;
  }
  if (count != t->uploadedCount) return;  // another console's list: not ours to follow
  const int reached = std::min(t->first + index, int(t->waypoints.size()));
  for (int k = t->reached; k < reached; ++k) emit waypointReached(robot, k, time);
  t->reached = std::max(t->reached, reached);
  if (t->reached >= t->waypoints.size()) {
    t->finished = true;
    qCInfo(lcTours) << "robot" << robot << "finished its tour after" << t->uploads << "uploads";
  }
}

std::optional<Eigen::Vector3d> TourController::odometryCorrection(int robot) const {
  if (const auto c = correction_.constFind(robot); c != correction_.constEnd()) return *c;
  if (const auto s = startPoses_.constFind(robot); s != startPoses_.constEnd()) return *s;
  return std::nullopt;
}

std::optional<Eigen::Vector3d> TourController::correctedPose(int robot) const {
  const auto c = odometryCorrection(robot);
  const auto dr = lastDeadReckoning_.constFind(robot);
  if (!c || dr == lastDeadReckoning_.constEnd()) return std::nullopt;
  return slam::composePoses(*c, *dr);
}

std::optional<Eigen::Vector3d> TourController::uncorrectedPose(int robot) const {
  const auto dr = lastDeadReckoning_.constFind(robot);
  if (dr == lastDeadReckoning_.constEnd()) return std::nullopt;
  return slam::composePoses(startPoses_.value(robot, Eigen::Vector3d::Zero()), *dr);
}

TourProgress TourController::tourProgress(int robot) const {
  TourProgress p;
  if (const auto t = driving_.constFind(robot); t != driving_.constEnd()) {
    p.waypoints = int(t->waypoints.size());
    p.reached = t->reached;
    p.uploads = t->uploads;
    p.listStart = t->first;
    p.finished = t->finished;
    p.interrupted = t->interrupted;
    p.backOffs = t->backOffs;
  } else if (const auto w = waiting_.constFind(robot); w != waiting_.constEnd()) {
    p.waypoints = int(w->size());
  }
  return p;
}

}  // namespace cairn::runtime
