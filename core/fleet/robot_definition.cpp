#include "fleet/robot_definition.h"

#include "links/link.h"
#include "fleet/model_file_probe.h"
#include "protocol/layout_loader.h"

#include <cmath>
#include <numbers>

namespace cairn {

QJsonObject PhysicalParameters::toJson() const {
  return {{QStringLiteral("wheel_diameter_m"), wheelDiameterM},
          {QStringLiteral("wheel_base_m"), wheelBaseM},
          {QStringLiteral("encoder_ticks_per_rev"), encoderTicksPerRev},
          {QStringLiteral("max_linear_speed_mps"), maxLinearSpeed},
          {QStringLiteral("max_angular_speed_radps"), maxAngularSpeed},
          {QStringLiteral("mass_kg"), massKg},
          {QStringLiteral("length_m"), lengthM},
          {QStringLiteral("width_m"), widthM},
          {QStringLiteral("height_m"), heightM}};
}

PhysicalParameters PhysicalParameters::fromJson(const QJsonObject &o) {
  PhysicalParameters p;
  p.wheelDiameterM = o.value(QStringLiteral("wheel_diameter_m")).toDouble(p.wheelDiameterM);
  p.wheelBaseM = o.value(QStringLiteral("wheel_base_m")).toDouble(p.wheelBaseM);
  p.encoderTicksPerRev = o.value(QStringLiteral("encoder_ticks_per_rev")).toInt(p.encoderTicksPerRev);
  p.maxLinearSpeed = o.value(QStringLiteral("max_linear_speed_mps")).toDouble(p.maxLinearSpeed);
  p.maxAngularSpeed = o.value(QStringLiteral("max_angular_speed_radps")).toDouble(p.maxAngularSpeed);
  p.massKg = o.value(QStringLiteral("mass_kg")).toDouble(p.massKg);
  p.lengthM = o.value(QStringLiteral("length_m")).toDouble(p.lengthM);
  p.widthM = o.value(QStringLiteral("width_m")).toDouble(p.widthM);
  p.heightM = o.value(QStringLiteral("height_m")).toDouble(p.heightM);
  return p;
}

bool SensorDefinition::operator==(const SensorDefinition &o) const {
  const SensorMount &a = mount, &b = o.mount;
  return type == o.type && name == o.name && a.x == b.x && a.y == b.y && a.z == b.z && a.roll == b.roll && a.pitch == b.pitch &&
         a.yaw == b.yaw;
}

namespace robot_checks {

QStringList robotClasses() { return {QStringLiteral("ground"), QStringLiteral("aerial")}; }

QStringList kinematicsOf(const QString &robotClass) {
  if (robotClass == QLatin1String("aerial")) return {QStringLiteral("multirotor"), QStringLiteral("fixed_wing")};
  return {QStringLiteral("differential"), QStringLiteral("skid_steer"), QStringLiteral("ackermann"),
          QStringLiteral("omnidirectional")};
}

QStringList sensorTypes() {
  return {QStringLiteral("odometry"),     QStringLiteral("encoders"),     QStringLiteral("laser"),
          QStringLiteral("ultrasonic"),   QStringLiteral("infrared"),     QStringLiteral("bumpers"),
          QStringLiteral("compass"),      QStringLiteral("imu"),          QStringLiteral("gps"),
          QStringLiteral("battery"),      QStringLiteral("depth_camera"), QStringLiteral("camera"),
          QStringLiteral("range_bearing")};
}

QString identity(const RobotDefinition &r, const TeamRoster &team) {
  if (r.networkId < 1 || r.networkId > 254)
    return QStringLiteral("robot ID %1 is outside 1–254 (0 is unset, 255 is broadcast)").arg(r.networkId);
  if (r.networkId == frame::kConsoleId) return QStringLiteral("robot ID %1 is the console's own address").arg(r.networkId);
  if (r.networkId != team.editing) {
    if (team.stored.contains(r.networkId))
      return QStringLiteral("robot ID %1 is already taken by '%2' in the team database")
          .arg(r.networkId)
          .arg(team.stored.value(r.networkId));
    if (team.heard.contains(r.networkId))
      return QStringLiteral("robot ID %1 is already on the team: the console hears it on %2")
          .arg(r.networkId)
          .arg(team.heard.value(r.networkId));
  }
  const QString name = r.name.trimmed();
  if (name.isEmpty()) return QStringLiteral("the robot needs a name");
  if (name.size() > 64) return QStringLiteral("the name has %1 characters; at most 64").arg(name.size());
  if (team.storedNames.contains(name) && name != team.editingName)
    return QStringLiteral("the name '%1' is already used by another robot in the database").arg(name);
  if (!robotClasses().contains(r.robotClass))
    return QStringLiteral("'%1' is not a robot class (ground, aerial)").arg(r.robotClass);
  if (!kinematicsOf(r.robotClass).contains(r.kinematics))
    return QStringLiteral("'%1' kinematics do not fit a %2 robot (%3)")
        .arg(r.kinematics, r.robotClass, kinematicsOf(r.robotClass).join(QStringLiteral(", ")));
  return {};
}

QString physical(const RobotDefinition &r) {
  const PhysicalParameters &p = r.physical;
  struct Check {
    const char *what;
    double value, lo, hi;
    const char *unit;
  };
  const bool wheeled = r.robotClass == QLatin1String("ground");
  QList<Check> checks{{"maximum linear speed", p.maxLinearSpeed, 0.01, 50, "m/s"},
                      {"maximum angular speed", p.maxAngularSpeed, 0.01, 50, "rad/s"},
                      {"mass", p.massKg, 0.01, 5000, "kg"},
                      {"length", p.lengthM, 0.01, 20, "m"},
                      {"width", p.widthM, 0.01, 20, "m"},
                      {"height", p.heightM, 0.01, 20, "m"}};
  if (wheeled)
    checks.prepend({"wheel diameter", p.wheelDiameterM, 0.005, 5, "m"}),
        checks.insert(1, {"wheel base", p.wheelBaseM, 0.01, 20, "m"});
  for (const Check &c : checks)
    if (!std::isfinite(c.value) || c.value < c.lo || c.value > c.hi)
      return QStringLiteral("the %1 %2 %3 is outside %4–%5 %3")
          .arg(QLatin1String(c.what))
          .arg(c.value)
          .arg(QLatin1String(c.unit))
          .arg(c.lo)
          .arg(c.hi);
  if (wheeled) {
    if (p.encoderTicksPerRev < 1 || p.encoderTicksPerRev > 1'000'000)
      return QStringLiteral("%1 encoder ticks per revolution is outside 1–1000000").arg(p.encoderTicksPerRev);
    if (p.wheelBaseM > p.widthM + 1e-9)
      return QStringLiteral("the wheel base %1 m is wider than the robot (%2 m)").arg(p.wheelBaseM).arg(p.widthM);
  }
  return {};
}

QString sensors(const RobotDefinition &r) {
  QSet<QString> names;
  for (qsizetype i = 0; i < r.sensors.size(); ++i) {
    const SensorDefinition &s = r.sensors[i];
    const QString which = QStringLiteral("sensor %1").arg(i + 1);
    if (s.name.trimmed().isEmpty()) return which + QStringLiteral(" needs a name");
    if (names.contains(s.name.trimmed())) return QStringLiteral("two sensors are named '%1'").arg(s.name);
    names.insert(s.name.trimmed());
    if (!sensorTypes().contains(s.type)) return QStringLiteral("sensor '%1': '%2' is not a sensor type").arg(s.name, s.type);
    const SensorMount &m = s.mount;
    for (double v : {m.x, m.y, m.z})
      if (!std::isfinite(v) || std::abs(v) > 10)
        return QStringLiteral("sensor '%1' is mounted more than 10 m from the robot's centre").arg(s.name);
    for (double a : {m.roll, m.pitch, m.yaw})
      if (!std::isfinite(a) || std::abs(a) > 2 * std::numbers::pi)
        return QStringLiteral("sensor '%1': mount angles are in radians, within ±2π").arg(s.name);
  }
  return {};
}

QString layout(const RobotDefinition &r) {
  if (r.layoutJson.isEmpty()) return {};
  return parseLayout(r.layoutJson, QStringLiteral("layout")).error;
}

QString model(const RobotDefinition &r) {
  if (r.modelPath.isEmpty()) return {};
  const ModelProbe probe = probeModelFile(r.modelPath);
  return probe.ok() ? QString() : QStringLiteral("3D model %1").arg(probe.error);
}

QString link(const RobotDefinition &r) {
  if (r.linkUri.trimmed().isEmpty())
    return QStringLiteral("the robot needs a link, e.g. serial:/dev/ttyUSB0@57600, udp:5600 or tcp:HOST:PORT");
  QString why;
  if (!LinkSettings::fromUri(r.linkUri.trimmed(), &why)) return why;
  return {};
}

QStringList all(const RobotDefinition &r, const TeamRoster &team) {
  QStringList problems;
  for (const QString &p : {identity(r, team), physical(r), sensors(r), layout(r), model(r), link(r)})
    if (!p.isEmpty()) problems << p;
  return problems;
}

}  // namespace robot_checks

}  // namespace cairn
