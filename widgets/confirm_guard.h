#pragma once
// Confirm once, by a second click (QGroundControl asks by a slide; a second click on the same
// button does the same and works from the keyboard): the first click on a hazardous action
// arms the guard and the button says what it will do; a second click on it within the
// confirmation window lets the action go. Anything else — another action, the window running
// out, reset() — disarms. Routine actions (no hazard) pass at once. Thread affinity: GUI.

#include <QObject>
#include <QPointer>
#include <QString>

class QAbstractButton;
class QTimer;

namespace cairn::widgets {

class ConfirmGuard : public QObject {
  Q_OBJECT
 public:
  static constexpr int kConfirmWindowMs = 5000;

  /// `button` is the one clicked for the guarded actions; its text is restored on disarm.
  explicit ConfirmGuard(QAbstractButton *button, QObject *parent = nullptr);

  /// True when the action may go now: `hazard` is empty, or it is the action armed by the
  /// previous click. Otherwise arms for `action` and returns false; the caller shows `hazard`.
  bool pass(const QString &action, const QString &hazard);
  bool armed() const { return !armedAction_.isEmpty(); }
  QString armedAction() const { return armedAction_; }
  void reset();

 signals:
  void armedChanged(bool armed);

 private:
  QPointer<QAbstractButton> button_;
  QString buttonText_;
  QString armedAction_;
  QTimer *window_ = nullptr;
};

}  // namespace cairn::widgets
