#pragma once
// The teleop panel: which robot the joystick and keyboard drive (large, always visible),
// a button to switch it, the joystick and dead-man state and the velocity being sent.
// Keyboard fallback while the panel has focus: arrows / WASD drive, space stops.
// The widget only shows a TeleopStatus and reports keys; the owner computes and sends.

#include <QSet>
#include <QString>
#include <QWidget>

class QLabel;
class QPushButton;

namespace cairn::widgets {

/// A snapshot of the teleop state for the panel.
struct TeleopStatus {
  int robot = -1;  ///< the controlled robot, -1: none
  bool joystickConnected = false;
  QString joystickName;
  QString deadmanButton;  ///< name of the button to hold
  bool deadmanHeld = false;
  QString source;        ///< "joystick", "keyboard" or empty while nothing drives
  bool driving = false;  ///< velocity commands are going out
  double v = 0, w = 0;   ///< last velocity sent, m/s and rad/s
  double maxV = 0, maxW = 0;
  QString message;  ///< what the operator should know: why it stopped, what to do
  quint64 commandsSent = 0;
};

class TeleopWidget : public QWidget {
  Q_OBJECT
 public:
  explicit TeleopWidget(QWidget *parent = nullptr);

  void showStatus(const TeleopStatus &status);
  const TeleopStatus &status() const { return status_; }
  QString robotText() const;
  QString messageText() const;

  /// Keyboard axes from the keys held now: forward and turn (left positive) in −1…1.
  double keyboardForward() const;
  double keyboardTurn() const;
  bool keyboardHeld() const { return !held_.isEmpty(); }

 signals:
  /// Keys changed: forward/turn in −1…1; held false when no drive key is down.
  void keyboardInputChanged(double forward, double turn, bool held);
  void stopRequested();
  void nextRobotRequested();
  void takeSelectedRequested();

 protected:
  void keyPressEvent(QKeyEvent *event) override;
  void keyReleaseEvent(QKeyEvent *event) override;
  void focusInEvent(QFocusEvent *event) override;
  void focusOutEvent(QFocusEvent *event) override;
  void mousePressEvent(QMouseEvent *event) override;

 private:
  static bool isDriveKey(int key);
  void emitKeyboard();

  TeleopStatus status_;
  QSet<int> held_;
  QLabel *robot_ = nullptr;
  QLabel *joystick_ = nullptr;
  QLabel *velocity_ = nullptr;
  QLabel *message_ = nullptr;
  QLabel *keyboardHint_ = nullptr;
  QPushButton *next_ = nullptr;
  QPushButton *takeSelected_ = nullptr;
  QPushButton *stop_ = nullptr;
};

}  // namespace cairn::widgets
