#include "widgets/confirm_guard.h"

#include <QAbstractButton>
#include <QTimer>

namespace cairn::widgets {

ConfirmGuard::ConfirmGuard(QAbstractButton *button, QObject *parent) : QObject(parent), button_(button) {
  window_ = new QTimer(this);
  window_->setSingleShot(true);
  window_->setInterval(kConfirmWindowMs);
  connect(window_, &QTimer::timeout, this, &ConfirmGuard::reset);
}

bool ConfirmGuard::pass(const QString &action, const QString &hazard) {
  if (hazard.isEmpty()) {
    reset();
    return true;
  }
  if (armed() && armedAction_ == action) {
    reset();
    return true;
  }
  reset();
  armedAction_ = action;
  if (button_) {
    buttonText_ = button_->text();
    button_->setText(tr("Click again to confirm"));
  }
  window_->start();
  emit armedChanged(true);
  return false;
}

void ConfirmGuard::reset() {
  window_->stop();
  if (armedAction_.isEmpty()) return;
  armedAction_.clear();
  if (button_) button_->setText(buttonText_);
  emit armedChanged(false);
}

}  // namespace cairn::widgets
