#pragma once
// Teleop: turns the joystick (or the keyboard of the teleop panel) into Velocity
// commands for one robot. Commands are resent at 10 Hz while driving, because the
// firmware stops after 1 s without one; zero velocity goes out when the stick is
// released, the dead-man button let go, the joystick unplugged, the robot switched, stop
// pressed or the link lost (once more when it comes back). After an unplug, a lost link,
// a switch or a stop, driving needs the dead-man (or the keys) released and pressed again.
// Thread affinity: the GUI thread (polls SDL and talks to the Coordinator there).

#include "console/gamepad_source.h"

#include "widgets/teleop_widget.h"

#include <QObject>
#include <QPointer>
#include <QTimer>

#include <functional>
#include <memory>

namespace cairn {
class Coordinator;
}

namespace cairn::console {

struct TeleopLimits {
  double maxLinear = 0.5;   ///< m/s
  double maxAngular = 1.5;  ///< rad/s
  double deadZone = 0.12;   ///< share of the travel around the centre that reads as zero
};

/// The axis with the dead zone cut out and the rest stretched back to −1…1, so the
/// command starts at zero right at the edge of the dead zone instead of jumping.
double applyDeadZone(double axis, double deadZone);

struct VelocityCommand {
  double v = 0;  ///< m/s
  double w = 0;  ///< rad/s, counter-clockwise positive
  bool isZero() const { return v == 0 && w == 0; }
};

/// forward and turn in −1…1 (turn positive = left) scaled to the limits.
VelocityCommand velocityFor(double forward, double turn, const TeleopLimits &limits);

class TeleopController : public QObject {
  Q_OBJECT
 public:
  static constexpr int kPollIntervalMs = 20;
  static constexpr int kResendIntervalMs = 100;  ///< 10 Hz, well inside the firmware's 1 s timeout
  static constexpr int kStopRepeats = 2;         ///< zero is sent this many more times, a radio may drop one

  /// `gamepad` may be null (keyboard only). The controller does not own the coordinator.
  TeleopController(Coordinator *coordinator, std::unique_ptr<GamepadSource> gamepad, QObject *parent = nullptr);
  ~TeleopController() override;

  void setLimits(const TeleopLimits &limits) { limits_ = limits; }
  const TeleopLimits &limits() const { return limits_; }
  void setMapping(const GamepadMapping &mapping);
  /// Tells whether a robot can be reached: empty when it can, else why not.
  void setLinkCheck(std::function<QString(int robot)> check) { linkCheck_ = std::move(check); }
  /// What taking a robot over would interrupt (a tour it drives), or empty. A robot with
  /// something to interrupt is driven only after the input is released and pressed again
  /// within kTakeoverConfirmMs of the warning; then until another robot is chosen.
  void setTakeoverCheck(std::function<QString(int robot)> check) { takeoverCheck_ = std::move(check); }
  static constexpr int kTakeoverConfirmMs = 5000;

  /// Stops the robot driven now (when driving) and takes `robot`; −1 releases control.
  void setControlledRobot(int robot);
  int controlledRobot() const { return robot_; }

  void setKeyboardInput(double forward, double turn, bool held);
  /// Zero velocity now; driving resumes after every input was released.
  void stop(const QString &why);

  widgets::TeleopStatus status() const { return status_; }
  GamepadSource *gamepad() const { return gamepad_.get(); }
  bool isDriving() const { return driving_; }

  /// One poll of the inputs; the timer calls it, tests may too.
  void poll();

 signals:
  /// The joystick's next-robot button was pressed.
  void nextRobotRequested();
  void statusChanged();
  /// The operator pressed again and takes `robot` over from its tour (`interrupts` says what).
  void takeoverConfirmed(int robot, const QString &interrupts);

 private:
  void sendVelocity(const VelocityCommand &command, qint64 now);
  void beginStop(const QString &why, qint64 now);

  QPointer<Coordinator> coordinator_;  ///< may go first when the window's children are deleted
  std::unique_ptr<GamepadSource> gamepad_;
  TeleopLimits limits_;
  GamepadMapping mapping_;
  std::function<QString(int)> linkCheck_;
  std::function<QString(int)> takeoverCheck_;
  int takeoverAsked_ = -1;  ///< robot warned about, awaiting a second press
  qint64 takeoverAskedMs_ = 0;
  int takeoverConfirmed_ = -1;  ///< robot the operator took over knowingly
  QTimer timer_;
  int robot_ = -1;
  double keyForward_ = 0, keyTurn_ = 0;
  bool keyHeld_ = false;
  bool latched_ = false;  ///< a stop happened: wait until every input is released
  bool driving_ = false;
  bool wasConnected_ = false;
  int stopRepeatsLeft_ = 0;
  int zeroOnRecovery_ = -1;  ///< robot whose link was lost while driving: zero when it is back
  VelocityCommand lastSent_;
  qint64 lastSendMs_ = 0;
  QString stopMessage_;
  QString sendError_;
  widgets::TeleopStatus status_;
};

}  // namespace cairn::console
