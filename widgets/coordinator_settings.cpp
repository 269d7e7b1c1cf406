#include "widgets/coordinator_settings.h"

#include <QSettings>
#include <QStringList>

#include <algorithm>

namespace cairn::widgets {

namespace {
const QString kGroup = QStringLiteral("coordinator");
}

CoordinatorSettings CoordinatorSettings::load(QSettings &s) {
  CoordinatorSettings c;
  s.beginGroup(kGroup);
  c.maxLinearVelocity = s.value(QStringLiteral("maxLinearVelocity"), c.maxLinearVelocity).toDouble();
  c.maxAngularVelocity = s.value(QStringLiteral("maxAngularVelocity"), c.maxAngularVelocity).toDouble();
  c.deadZone = s.value(QStringLiteral("deadZone"), c.deadZone).toDouble();
  c.linearAxis = s.value(QStringLiteral("linearAxis"), c.linearAxis).toString();
  c.angularAxis = s.value(QStringLiteral("angularAxis"), c.angularAxis).toString();
  c.deadmanButton = s.value(QStringLiteral("deadmanButton"), c.deadmanButton).toString();
  c.switchRobotButton = s.value(QStringLiteral("switchRobotButton"), c.switchRobotButton).toString();
  c.viewUpdateHz = s.value(QStringLiteral("viewUpdateHz"), c.viewUpdateHz).toInt();
  c.speedOfSound = s.value(QStringLiteral("speedOfSound"), c.speedOfSound).toDouble();
  c.systemTickMs = s.value(QStringLiteral("systemTickMs"), c.systemTickMs).toInt();
  c.plotSeconds = s.value(QStringLiteral("plotSeconds"), c.plotSeconds).toInt();
  s.endGroup();
  return c.sanitized();
}

void CoordinatorSettings::save(QSettings &s) const {
  s.beginGroup(kGroup);
  s.setValue(QStringLiteral("maxLinearVelocity"), maxLinearVelocity);
  s.setValue(QStringLiteral("maxAngularVelocity"), maxAngularVelocity);
  s.setValue(QStringLiteral("deadZone"), deadZone);
  s.setValue(QStringLiteral("linearAxis"), linearAxis);
  s.setValue(QStringLiteral("angularAxis"), angularAxis);
  s.setValue(QStringLiteral("deadmanButton"), deadmanButton);
  s.setValue(QStringLiteral("switchRobotButton"), switchRobotButton);
  s.setValue(QStringLiteral("viewUpdateHz"), viewUpdateHz);
  s.setValue(QStringLiteral("speedOfSound"), speedOfSound);
  s.setValue(QStringLiteral("systemTickMs"), systemTickMs);
  s.setValue(QStringLiteral("plotSeconds"), plotSeconds);
  s.endGroup();
}

CoordinatorSettings CoordinatorSettings::sanitized() const {
  CoordinatorSettings c = *this;
  c.maxLinearVelocity = std::clamp(c.maxLinearVelocity, 0.01, 5.0);
  c.maxAngularVelocity = std::clamp(c.maxAngularVelocity, 0.01, 10.0);
  c.deadZone = std::clamp(c.deadZone, 0.0, 0.9);
  c.viewUpdateHz = std::clamp(c.viewUpdateHz, 1, 60);
  c.speedOfSound = std::clamp(c.speedOfSound, 200.0, 400.0);
  c.systemTickMs = std::clamp(c.systemTickMs, 5, 100);
  c.plotSeconds = std::clamp(c.plotSeconds, 2, 600);
  const CoordinatorSettings defaults;
  if (!gamepadAxisNames().contains(c.linearAxis)) c.linearAxis = defaults.linearAxis;
  if (!gamepadAxisNames().contains(c.angularAxis)) c.angularAxis = defaults.angularAxis;
  if (!gamepadButtonNames().contains(c.deadmanButton)) c.deadmanButton = defaults.deadmanButton;
  if (!gamepadButtonNames().contains(c.switchRobotButton)) c.switchRobotButton = defaults.switchRobotButton;
  return c;
}

const QStringList &gamepadAxisNames() {
  static const QStringList names{QStringLiteral("leftx"),  QStringLiteral("lefty"),       QStringLiteral("rightx"),
                                 QStringLiteral("righty"), QStringLiteral("lefttrigger"), QStringLiteral("righttrigger")};
  return names;
}

const QStringList &gamepadButtonNames() {
  static const QStringList names{QStringLiteral("a"),
                                 QStringLiteral("b"),
                                 QStringLiteral("x"),
                                 QStringLiteral("y"),
                                 QStringLiteral("back"),
                                 QStringLiteral("guide"),
                                 QStringLiteral("start"),
                                 QStringLiteral("leftstick"),
                                 QStringLiteral("rightstick"),
                                 QStringLiteral("leftshoulder"),
                                 QStringLiteral("rightshoulder"),
                                 QStringLiteral("dpup"),
                                 QStringLiteral("dpdown"),
                                 QStringLiteral("dpleft"),
                                 QStringLiteral("dpright")};
  return names;
}

}  // namespace cairn::widgets
