#include "widgets/coordinator_settings_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

namespace cairn::widgets {

namespace {
QDoubleSpinBox *doubleBox(QWidget *parent, double lo, double hi, int decimals, double step, const QString &suffix,
                          const char *name) {
  auto *box = new QDoubleSpinBox(parent);
  box->setRange(lo, hi);
  box->setDecimals(decimals);
  box->setSingleStep(step);
  box->setSuffix(suffix);
  box->setObjectName(QLatin1String(name));
  return box;
}
QSpinBox *intBox(QWidget *parent, int lo, int hi, const QString &suffix, const char *name) {
  auto *box = new QSpinBox(parent);
  box->setRange(lo, hi);
  box->setSuffix(suffix);
  box->setObjectName(QLatin1String(name));
  return box;
}
QComboBox *chooser(QWidget *parent, const QStringList &items, const char *name) {
  auto *box = new QComboBox(parent);
  box->addItems(items);
  box->setObjectName(QLatin1String(name));
  return box;
}
}  // namespace

CoordinatorSettingsDialog::CoordinatorSettingsDialog(const CoordinatorSettings &settings, QWidget *parent) : QDialog(parent) {
  setWindowTitle(tr("Coordinator settings"));
  maxLinear_ = doubleBox(this, 0.01, 5.0, 2, 0.05, tr(" m/s"), "maxLinearVelocity");
  maxAngular_ = doubleBox(this, 0.01, 10.0, 2, 0.1, tr(" rad/s"), "maxAngularVelocity");
  deadZone_ = doubleBox(this, 0.0, 90.0, 0, 1, tr(" %"), "deadZone");
  linearAxis_ = chooser(this, gamepadAxisNames(), "linearAxis");
  angularAxis_ = chooser(this, gamepadAxisNames(), "angularAxis");
  deadman_ = chooser(this, gamepadButtonNames(), "deadmanButton");
  switchButton_ = chooser(this, gamepadButtonNames(), "switchRobotButton");
  viewRate_ = intBox(this, 1, 60, tr(" Hz"), "viewUpdateHz");
  speedOfSound_ = doubleBox(this, 200, 400, 1, 1, tr(" m/s"), "speedOfSound");
  tick_ = intBox(this, 5, 100, tr(" ms"), "systemTickMs");
  plotSeconds_ = intBox(this, 2, 600, tr(" s"), "plotSeconds");

  auto *joystick = new QGroupBox(tr("Joystick"), this);
  auto *jf = new QFormLayout(joystick);
  jf->addRow(tr("Max linear velocity"), maxLinear_);
  jf->addRow(tr("Max angular velocity"), maxAngular_);
  jf->addRow(tr("Dead zone"), deadZone_);
  jf->addRow(tr("Linear velocity axis"), linearAxis_);
  jf->addRow(tr("Angular velocity axis"), angularAxis_);
  jf->addRow(tr("Dead-man button (hold to drive)"), deadman_);
  jf->addRow(tr("Next-robot button"), switchButton_);

  auto *views = new QGroupBox(tr("Views and sensors"), this);
  auto *vf = new QFormLayout(views);
  vf->addRow(tr("View update rate"), viewRate_);
  vf->addRow(tr("Plot time span"), plotSeconds_);
  vf->addRow(tr("Speed of sound"), speedOfSound_);
  vf->addRow(tr("Robots' system tick"), tick_);

  auto *buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel | QDialogButtonBox::RestoreDefaults, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(buttons->button(QDialogButtonBox::RestoreDefaults), &QPushButton::clicked, this,
          [this] { setSettings(CoordinatorSettings{}); });

  auto *layout = new QVBoxLayout(this);
  layout->addWidget(joystick);
  layout->addWidget(views);
  layout->addWidget(buttons);
  setSettings(settings);
}

void CoordinatorSettingsDialog::setSettings(const CoordinatorSettings &in) {
  const CoordinatorSettings s = in.sanitized();
  maxLinear_->setValue(s.maxLinearVelocity);
  maxAngular_->setValue(s.maxAngularVelocity);
  deadZone_->setValue(s.deadZone * 100.0);
  linearAxis_->setCurrentText(s.linearAxis);
  angularAxis_->setCurrentText(s.angularAxis);
  deadman_->setCurrentText(s.deadmanButton);
  switchButton_->setCurrentText(s.switchRobotButton);
  viewRate_->setValue(s.viewUpdateHz);
  speedOfSound_->setValue(s.speedOfSound);
  tick_->setValue(s.systemTickMs);
  plotSeconds_->setValue(s.plotSeconds);
}

CoordinatorSettings CoordinatorSettingsDialog::settings() const {
  CoordinatorSettings s;
  s.maxLinearVelocity = maxLinear_->value();
  s.maxAngularVelocity = maxAngular_->value();
  s.deadZone = deadZone_->value() / 100.0;
  s.linearAxis = linearAxis_->currentText();
  s.angularAxis = angularAxis_->currentText();
  s.deadmanButton = deadman_->currentText();
  s.switchRobotButton = switchButton_->currentText();
  s.viewUpdateHz = viewRate_->value();
  s.speedOfSound = speedOfSound_->value();
  s.systemTickMs = tick_->value();
  s.plotSeconds = plotSeconds_->value();
  return s.sanitized();
}

}  // namespace cairn::widgets
