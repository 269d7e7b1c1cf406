#include "runtime/coordinator_navigation.h"

#include "common/run_clock.h"
#include "team/coordinator.h"

#include "modules/mod_waypoint_navigation.h"

#include <QLoggingCategory>

#include <cmath>
#include <vector>

namespace cairn::runtime {

Q_LOGGING_CATEGORY(lcCoordinatorNavigation, "cairn.runtime.navigation")

int CoordinatorNavigation::maxWaypoints() { return int(CR_MAX_WAYPOINTS); }

CoordinatorNavigation::CoordinatorNavigation(Coordinator *coordinator, QObject *parent)
    : QObject(parent), coordinator_(coordinator) {
  connect(coordinator_, &Coordinator::reportReceived, this, &CoordinatorNavigation::onReport);
  // A restarted robot has lost what it was given, as the firmware would have.
  connect(coordinator_, &Coordinator::robotRebooted, this, [this](uint8_t robot, int) { robots_.remove(robot); });
  connect(coordinator_, &Coordinator::commandSent, this, [this](uint8_t robot, const Packet &packet) {
    const auto it = robots_.find(robot);
    if (sending_ || it == robots_.end()) return;
    const ProtocolLayoutPtr layout = coordinator_->layoutOf(robot);
    const PacketLayout *velocity = layout ? layout->findByName("Velocity") : nullptr;
    if (velocity && packet.type == velocity->type) it->othersVelocityMs = runClockMs();
  });
}

QString CoordinatorNavigation::sendVelocity(int robot, double v, double w) {
  sending_ = true;
  const QString error = coordinator_->sendVelocity(uint8_t(robot), v, w);
  sending_ = false;
  return error;
}

bool CoordinatorNavigation::serves(int robot) const {
  const std::optional<RobotInfo> info = coordinator_->robot(uint8_t(robot));
  if (!info || !info->layout || info->bootCount < 0) return false;  // what it carries is known from its boot-up
  if (!info->layout->findByName("Velocity")) return false;          // nothing to steer it with
  const ModuleLayout *module = info->layout->moduleByName("waypoint_navigation");
  return !module || module->id >= 32 || !(info->moduleMask & (1u << module->id));
}

QString CoordinatorNavigation::setWaypoints(int robot, const QList<ScenarioWaypoint> &list, bool append) {
  Robot &r = robots_[robot];
  const qsizetype start = append ? r.list.size() : 0;
  if (start + list.size() > maxWaypoints())
    return QStringLiteral("%1 waypoints, more than the %2 a list holds").arg(start + list.size()).arg(maxWaypoints());
  if (!append) {
    r.list.clear();
    r.state.index = 0;
    r.state.phase = CR_NAV_IDLE;
  }
  r.list.append(list);
  r.state.count = int(r.list.size());
  emit progress(robot, r.state.index, r.state.count, double(runClockMs()));
  return {};
}

void CoordinatorNavigation::setMode(int robot, ControlMode mode) {
  Robot &r = robots_[robot];
  r.state.mode = mode;
  if (mode == ControlMode::Manual) {
    r.state.phase = CR_NAV_IDLE;
    stop(robot, r);
  }
}

CoordinatorNavigationState CoordinatorNavigation::state(int robot) const { return robots_.value(robot).state; }

void CoordinatorNavigation::stop(int robot, Robot &r) {
  if (r.stopped) return;
  r.stopped = true;
  if (const QString error = sendVelocity(robot, 0.0, 0.0); !error.isEmpty())
    qCWarning(lcCoordinatorNavigation).noquote() << QStringLiteral("robot %1 not stopped: %2").arg(robot).arg(error);
}

void CoordinatorNavigation::onReport(const DecodedReport &report) {
  if (!report.packetLayout || report.packetLayout->name != "DeadReckoningData") return;
  const auto it = robots_.find(report.robot);
  if (it == robots_.end()) return;
  Robot &r = *it;
  if (r.state.mode == ControlMode::Manual || r.list.isEmpty()) return;  // teleop drives, or nothing to do
  // Semi-autonomous: the operator's fresh velocity wins, as on the firmware.
  if (r.state.mode == ControlMode::SemiAutonomous && runClockMs() - r.othersVelocityMs < kVelocityFreshMs) {
    r.stopped = false;  // the operator's velocity is what it drives by now
    return;
  }
  const double x = report.values.value("x", std::nan("")), y = report.values.value("y", std::nan("")),
               theta = report.values.value("theta", std::nan(""));
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta)) return;
  std::vector<cr_waypoint> list;
  list.reserve(std::size_t(r.list.size()));
  for (const ScenarioWaypoint &w : r.list) list.push_back({float(w.x), float(w.y), float(w.theta)});
  uint8_t index = uint8_t(r.state.index), phase = uint8_t(r.state.phase);
  float v = 0, w = 0, distance = 0;
  const int driving = cr_waypoint_control(cr_waypoint_navigation_defaults(), list.data(), uint8_t(list.size()), &index, &phase,
                                          float(x), float(y), float(theta), &v, &w, &distance);
  const bool moved = index != r.state.index;
  r.state.index = index;
  r.state.phase = phase;
  r.state.distance = distance;
  if (driving) {
    r.stopped = false;
    ++r.state.velocityCommands;
    if (const QString error = sendVelocity(report.robot, v, w); !error.isEmpty())
      qCWarning(lcCoordinatorNavigation).noquote() << QStringLiteral("robot %1 not steered: %2").arg(report.robot).arg(error);
  } else {
    stop(report.robot, r);
  }
  if (moved) emit progress(report.robot, r.state.index, r.state.count, double(report.receivedAtMs));
}

}  // namespace cairn::runtime
