#include "widgets/teleop_widget.h"

#include <QFocusEvent>
#include <QFont>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QVBoxLayout>

namespace cairn::widgets {

TeleopWidget::TeleopWidget(QWidget *parent) : QWidget(parent) {
  setObjectName(QStringLiteral("teleopPanel"));
  setFocusPolicy(Qt::StrongFocus);
  robot_ = new QLabel(this);
  robot_->setObjectName(QStringLiteral("teleopRobot"));
  QFont big = robot_->font();
  big.setPointSizeF(big.pointSizeF() * 1.6);
  big.setBold(true);
  robot_->setFont(big);
  joystick_ = new QLabel(this);
  joystick_->setObjectName(QStringLiteral("teleopJoystick"));
  velocity_ = new QLabel(this);
  velocity_->setObjectName(QStringLiteral("teleopVelocity"));
  message_ = new QLabel(this);
  message_->setObjectName(QStringLiteral("teleopMessage"));
  message_->setWordWrap(true);
  keyboardHint_ = new QLabel(tr("Keyboard: click here, then arrows / WASD drive, space stops"), this);
  keyboardHint_->setWordWrap(true);
  keyboardHint_->setStyleSheet(QStringLiteral("color: palette(mid);"));

  next_ = new QPushButton(tr("Next robot ▶"), this);
  next_->setObjectName(QStringLiteral("teleopNextRobot"));
  next_->setToolTip(tr("Drive the next robot of the team (the one driven now is stopped first)"));
  takeSelected_ = new QPushButton(tr("Drive selected"), this);
  takeSelected_->setObjectName(QStringLiteral("teleopTakeSelected"));
  takeSelected_->setToolTip(tr("Drive the robot selected in the robot list"));
  stop_ = new QPushButton(tr("Stop"), this);
  stop_->setObjectName(QStringLiteral("teleopStop"));
  stop_->setToolTip(tr("Send zero velocity; release every key and the dead-man button to drive again (space)"));
  for (QPushButton *b : {next_, takeSelected_, stop_}) b->setFocusPolicy(Qt::NoFocus);  // keys stay with the panel

  auto *buttons = new QHBoxLayout;
  buttons->addWidget(next_);
  buttons->addWidget(takeSelected_);
  buttons->addWidget(stop_);
  auto *layout = new QVBoxLayout(this);
  layout->addWidget(robot_);
  layout->addLayout(buttons);
  layout->addWidget(joystick_);
  layout->addWidget(velocity_);
  layout->addWidget(message_);
  layout->addWidget(keyboardHint_);
  layout->addStretch(1);

  connect(next_, &QPushButton::clicked, this, &TeleopWidget::nextRobotRequested);
  connect(takeSelected_, &QPushButton::clicked, this, &TeleopWidget::takeSelectedRequested);
  connect(stop_, &QPushButton::clicked, this, &TeleopWidget::stopRequested);
  showStatus({});
}

void TeleopWidget::showStatus(const TeleopStatus &s) {
  status_ = s;
  const QString robotText = s.robot >= 0 ? tr("Driving: robot %1").arg(s.robot) : tr("Driving: no robot");
  if (robot_->text() != robotText) robot_->setText(robotText);
  const QString colour = s.driving ? QStringLiteral("#1a7f1a") : QStringLiteral("palette(text)");
  robot_->setStyleSheet(QStringLiteral("color: %1;").arg(colour));

  QString js = s.joystickConnected ? tr("Joystick: %1 · hold %2 to drive%3")
                                         .arg(s.joystickName, s.deadmanButton, s.deadmanHeld ? tr(" · held") : QString())
                                   : tr("Joystick: none connected (keyboard works)");
  if (joystick_->text() != js) joystick_->setText(js);
  const QString vel = tr("v %1 m/s (max %2) · ω %3 rad/s (max %4)%5")
                          .arg(s.v, 0, 'f', 2)
                          .arg(s.maxV, 0, 'f', 2)
                          .arg(s.w, 0, 'f', 2)
                          .arg(s.maxW, 0, 'f', 2)
                          .arg(s.driving ? tr(" · %1").arg(s.source) : tr(" · stopped"));
  if (velocity_->text() != vel) velocity_->setText(vel);
  if (message_->text() != s.message) message_->setText(s.message);
  keyboardHint_->setText(hasFocus() ? tr("Keyboard active: arrows / WASD drive, space stops")
                                    : tr("Keyboard: click here, then arrows / WASD drive, space stops"));
}

QString TeleopWidget::robotText() const { return robot_->text(); }
QString TeleopWidget::messageText() const { return message_->text(); }

bool TeleopWidget::isDriveKey(int key) {
  switch (key) {
    case Qt::Key_Up:
    case Qt::Key_Down:
    case Qt::Key_Left:
    case Qt::Key_Right:
    case Qt::Key_W:
    case Qt::Key_A:
    case Qt::Key_S:
    case Qt::Key_D: return true;
    default: return false;
  }
}

double TeleopWidget::keyboardForward() const {
  double f = 0;
  if (held_.contains(Qt::Key_Up) || held_.contains(Qt::Key_W)) f += 1;
  if (held_.contains(Qt::Key_Down) || held_.contains(Qt::Key_S)) f -= 1;
  return f;
}

double TeleopWidget::keyboardTurn() const {
  double t = 0;
  if (held_.contains(Qt::Key_Left) || held_.contains(Qt::Key_A)) t += 1;
  if (held_.contains(Qt::Key_Right) || held_.contains(Qt::Key_D)) t -= 1;
  return t;
}

void TeleopWidget::emitKeyboard() { emit keyboardInputChanged(keyboardForward(), keyboardTurn(), keyboardHeld()); }

void TeleopWidget::keyPressEvent(QKeyEvent *event) {
  if (event->key() == Qt::Key_Space) {
    if (!event->isAutoRepeat()) emit stopRequested();
    event->accept();
    return;
  }
  if (!isDriveKey(event->key())) {
    QWidget::keyPressEvent(event);
    return;
  }
  event->accept();
  if (event->isAutoRepeat() || held_.contains(event->key())) return;
  held_.insert(event->key());
  emitKeyboard();
}

void TeleopWidget::keyReleaseEvent(QKeyEvent *event) {
  if (!isDriveKey(event->key())) {
    QWidget::keyReleaseEvent(event);
    return;
  }
  event->accept();
  if (event->isAutoRepeat()) return;
  if (held_.remove(event->key())) emitKeyboard();
}

void TeleopWidget::focusInEvent(QFocusEvent *event) {
  QWidget::focusInEvent(event);
  showStatus(status_);
}

void TeleopWidget::focusOutEvent(QFocusEvent *event) {
  QWidget::focusOutEvent(event);
  // The release of a key held while focus leaves never arrives here: stop now.
  if (!held_.isEmpty()) {
    held_.clear();
    emitKeyboard();
  }
  showStatus(status_);
}

void TeleopWidget::mousePressEvent(QMouseEvent *event) {
  setFocus(Qt::MouseFocusReason);
  QWidget::mousePressEvent(event);
}

}  // namespace cairn::widgets
