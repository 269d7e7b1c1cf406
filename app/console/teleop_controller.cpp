#include "console/teleop_controller.h"

#include "team/coordinator.h"

#include <QDateTime>
#include <QLoggingCategory>

#include <algorithm>
#include <cmath>

namespace cairn::console {

Q_LOGGING_CATEGORY(lcTeleop, "cairn.console.teleop")

namespace {
qint64 nowMs() { return QDateTime::currentMSecsSinceEpoch(); }
}  // namespace

double applyDeadZone(double axis, double deadZone) {
  axis = std::clamp(axis, -1.0, 1.0);
  deadZone = std::clamp(deadZone, 0.0, 0.99);
  const double magnitude = std::abs(axis);
  if (magnitude <= deadZone) return 0.0;
  return std::copysign((magnitude - deadZone) / (1.0 - deadZone), axis);
}

VelocityCommand velocityFor(double forward, double turn, const TeleopLimits &limits) {
  VelocityCommand c;
  c.v = std::clamp(forward, -1.0, 1.0) * limits.maxLinear;
  c.w = std::clamp(turn, -1.0, 1.0) * limits.maxAngular;
  // The wire carries mm/s and mrad/s: anything below that is zero, not a tiny drift.
  if (std::abs(c.v) < 0.0005) c.v = 0;
  if (std::abs(c.w) < 0.0005) c.w = 0;
  return c;
}

TeleopController::TeleopController(Coordinator *coordinator, std::unique_ptr<GamepadSource> gamepad, QObject *parent)
    : QObject(parent), coordinator_(coordinator), gamepad_(std::move(gamepad)) {
  if (gamepad_) gamepad_->setMapping(mapping_);
  timer_.setInterval(kPollIntervalMs);
  connect(&timer_, &QTimer::timeout, this, &TeleopController::poll);
  timer_.start();
}

TeleopController::~TeleopController() {
  if (driving_ && robot_ >= 0 && coordinator_) coordinator_->sendVelocity(uint8_t(robot_), 0, 0);
}

void TeleopController::setMapping(const GamepadMapping &mapping) {
  mapping_ = mapping;
  if (gamepad_) gamepad_->setMapping(mapping);
}

void TeleopController::setControlledRobot(int robot) {
  if (robot == robot_) return;
  const qint64 now = nowMs();
  if (driving_) beginStop(tr("switched to robot %1: robot %2 stopped").arg(robot).arg(robot_), now);
  if (stopRepeatsLeft_ > 0 && robot_ >= 0 && coordinator_) {  // the old robot gets its zeros now, not the new one
    for (; stopRepeatsLeft_ > 0; --stopRepeatsLeft_) coordinator_->sendVelocity(uint8_t(robot_), 0, 0);
  }
  robot_ = robot;
  takeoverAsked_ = takeoverConfirmed_ = -1;  // a takeover is confirmed for one robot
  latched_ = true;                           // the new robot does not start moving with whatever is held now
  zeroOnRecovery_ = -1;
  stopMessage_ = robot >= 0 ? tr("now driving robot %1").arg(robot) : tr("no robot to drive");
  poll();
}

void TeleopController::setKeyboardInput(double forward, double turn, bool held) {
  keyForward_ = forward;
  keyTurn_ = turn;
  keyHeld_ = held;
  poll();
}

void TeleopController::stop(const QString &why) {
  const qint64 now = nowMs();
  latched_ = true;
  if (driving_)
    beginStop(why, now);
  else {
    if (robot_ >= 0) sendVelocity({}, now);  // stop means stop, even if we think it stands
    stopMessage_ = why;
  }
  poll();
}

void TeleopController::beginStop(const QString &why, qint64 now) {
  driving_ = false;
  stopMessage_ = why;
  stopRepeatsLeft_ = kStopRepeats;
  if (robot_ >= 0) sendVelocity({}, now);
  qCInfo(lcTeleop).noquote() << "robot" << robot_ << "stopped:" << why;
}

void TeleopController::sendVelocity(const VelocityCommand &command, qint64 now) {
  if (!coordinator_) return;
  const QString error = coordinator_->sendVelocity(uint8_t(robot_), command.v, command.w);
  lastSendMs_ = now;
  lastSent_ = command;
  sendError_ = error;
  if (error.isEmpty()) ++status_.commandsSent;
}

void TeleopController::poll() {
  const qint64 now = nowMs();
  GamepadState pad;
  if (gamepad_) pad = gamepad_->poll();
  if (pad.switchRobotPressed) emit nextRobotRequested();  // the owner picks the robot and calls setControlledRobot

  const QString linkProblem = robot_ >= 0 && linkCheck_ ? linkCheck_(robot_) : QString();
  if (zeroOnRecovery_ >= 0 && zeroOnRecovery_ == robot_ && linkProblem.isEmpty()) {
    sendVelocity({}, now);  // whatever it got last before the loss, it stands now
    zeroOnRecovery_ = -1;
  }

  // Who asks to drive, and what.
  QString source;
  VelocityCommand wanted;
  if (pad.connected && pad.deadman) {
    source = QStringLiteral("joystick");
    wanted =
        velocityFor(-applyDeadZone(pad.linearAxis, limits_.deadZone), -applyDeadZone(pad.angularAxis, limits_.deadZone), limits_);
  } else if (keyHeld_) {
    source = QStringLiteral("keyboard");
    wanted = velocityFor(keyForward_, keyTurn_, limits_);
  }
  if (source.isEmpty()) latched_ = false;  // everything released: the next press drives again

  if (wasConnected_ && !pad.connected) {
    latched_ = latched_ || driving_;
    if (driving_)
      beginStop(tr("joystick unplugged: robot %1 stopped").arg(robot_), now);
    else
      stopMessage_ = tr("joystick unplugged");
  }
  wasConnected_ = pad.connected;

  bool wantsMotion = robot_ >= 0 && !source.isEmpty() && !latched_ && linkProblem.isEmpty() && !wanted.isZero();
  // Taking over a robot that drives a tour: the first press only warns; a second press
  // within the window takes it.
  if (wantsMotion && !driving_ && takeoverConfirmed_ != robot_ && takeoverCheck_) {
    if (const QString interrupts = takeoverCheck_(robot_); !interrupts.isEmpty()) {
      if (takeoverAsked_ == robot_ && now - takeoverAskedMs_ <= kTakeoverConfirmMs) {
        takeoverConfirmed_ = robot_;
        emit takeoverConfirmed(robot_, interrupts);
      } else {
        takeoverAsked_ = robot_;
        takeoverAskedMs_ = now;
        latched_ = true;  // the same press does not drive
        wantsMotion = false;
        stopMessage_ =
            tr("%1: release and press again within %2 s to take it over").arg(interrupts).arg(kTakeoverConfirmMs / 1000);
      }
    }
  }
  if (wantsMotion) {
    const bool changed = std::abs(wanted.v - lastSent_.v) > 1e-3 || std::abs(wanted.w - lastSent_.w) > 1e-3;
    if (!driving_ || now - lastSendMs_ >= kResendIntervalMs || (changed && now - lastSendMs_ >= kPollIntervalMs * 2)) {
      driving_ = true;
      stopRepeatsLeft_ = 0;
      stopMessage_.clear();
      sendVelocity(wanted, now);
    }
  } else if (driving_) {
    if (!linkProblem.isEmpty()) {
      latched_ = true;
      zeroOnRecovery_ = robot_;
      beginStop(tr("link lost: %1; robot %2 stops by its 1 s timeout, zero follows when it is back").arg(linkProblem).arg(robot_),
                now);
    } else if (source.isEmpty()) {
      beginStop(pad.connected ? tr("dead-man released: robot %1 stopped").arg(robot_)
                              : tr("keys released: robot %1 stopped").arg(robot_),
                now);
    } else {
      beginStop(tr("stick released: robot %1 stopped").arg(robot_), now);
    }
  } else if (stopRepeatsLeft_ > 0 && robot_ >= 0 && now - lastSendMs_ >= kResendIntervalMs) {
    --stopRepeatsLeft_;
    sendVelocity({}, now);
  }

  widgets::TeleopStatus s;
  s.robot = robot_;
  s.joystickConnected = pad.connected;
  s.joystickName = pad.name;
  s.deadmanButton = mapping_.deadmanButton;
  s.deadmanHeld = pad.deadman;
  s.source = driving_ ? source : QString();
  s.driving = driving_;
  s.v = lastSent_.v;
  s.w = lastSent_.w;
  s.maxV = limits_.maxLinear;
  s.maxW = limits_.maxAngular;
  s.commandsSent = status_.commandsSent;
  if (!sendError_.isEmpty())
    s.message = tr("cannot send: %1").arg(sendError_);
  else if (!linkProblem.isEmpty())
    s.message = linkProblem;
  else if (!stopMessage_.isEmpty())
    s.message = stopMessage_;
  else if (robot_ < 0)
    s.message = tr("no robot to drive");
  else if (!driving_)
    s.message = pad.connected ? tr("hold %1 and move the stick to drive").arg(mapping_.deadmanButton)
                              : tr("use the keyboard on this panel, or plug in a joystick");
  if (latched_ && !source.isEmpty()) s.message += tr(" — release every control, then press again to drive");
  const bool changed = s.robot != status_.robot || s.driving != status_.driving || s.message != status_.message ||
                       s.deadmanHeld != status_.deadmanHeld || s.joystickConnected != status_.joystickConnected ||
                       s.v != status_.v || s.w != status_.w;
  status_ = s;
  if (changed) emit statusChanged();
}

}  // namespace cairn::console
