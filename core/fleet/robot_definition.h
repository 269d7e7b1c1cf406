#pragma once
// A robot of the team as the robot wizard describes it (issue 6): radio ID, name, class,
// kinematics and physical parameters, sensors with mount poses, protocol layout, 3D model
// and link. The checks here are what the wizard's pages show; every message names the
// value and says what is wrong. Plain data, no thread affinity.

#include "store/catalog.h"

#include <QHash>
#include <QJsonObject>
#include <QList>
#include <QSet>
#include <QString>
#include <QStringList>

namespace cairn {

struct PhysicalParameters {
  double wheelDiameterM = 0.1;
  double wheelBaseM = 0.3;
  int encoderTicksPerRev = 512;
  double maxLinearSpeed = 0.5;   ///< m/s
  double maxAngularSpeed = 2.0;  ///< rad/s
  double massKg = 5;
  double lengthM = 0.4, widthM = 0.35, heightM = 0.25;

  QJsonObject toJson() const;
  /// Missing keys keep their defaults.
  static PhysicalParameters fromJson(const QJsonObject &o);
  bool operator==(const PhysicalParameters &) const = default;
};

struct SensorDefinition {
  QString type;  ///< odometry, laser, ultrasonic, … (sensorTypes())
  QString name;  ///< unique on the robot
  SensorMount mount;
  bool operator==(const SensorDefinition &o) const;
};

struct RobotDefinition {
  int networkId = 0;  ///< radio ID 1–254 (0 is unset, 255 broadcast, 0xFE the console's own)
  QString name;
  QString robotClass = QStringLiteral("ground");
  QString kinematics = QStringLiteral("differential");
  PhysicalParameters physical;
  QList<SensorDefinition> sensors;
  QByteArray layoutJson;  ///< parseLayout() format; empty: the built-in cairn-robot layout
  QString modelPath;      ///< OBJ, STL or PLY; empty: the class's default model
  QString linkUri;        ///< LinkSettings::fromUri() syntax
};

/// Who is on the team already, so a new robot's ID and name are checked against it.
struct TeamRoster {
  QHash<int, QString> heard;   ///< ID → link, robots the coordinator knows
  QHash<int, QString> stored;  ///< ID → name, team robots in the database
  QSet<QString> storedNames;   ///< every robot name in the database (team or dataset)
  int editing = 0;             ///< the ID of the robot being edited (0: adding)
  QString editingName;         ///< its stored name, which it may keep
};

namespace robot_checks {
QStringList robotClasses();  ///< ground, aerial
QStringList kinematicsOf(const QString &robotClass);
QStringList sensorTypes();

/// Each returns an empty string when the part is fine, else one message for people.
QString identity(const RobotDefinition &robot, const TeamRoster &team);
QString physical(const RobotDefinition &robot);
QString sensors(const RobotDefinition &robot);
/// The layout's parser message, with packet and field positions named.
QString layout(const RobotDefinition &robot);
QString model(const RobotDefinition &robot);
QString link(const RobotDefinition &robot);
/// All of the above, in page order.
QStringList all(const RobotDefinition &robot, const TeamRoster &team);
}  // namespace robot_checks

}  // namespace cairn
