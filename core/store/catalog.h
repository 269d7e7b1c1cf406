#pragma once
// The slowly changing part of the database: robots, sensors, sessions, protocol layouts
// and module settings with their history. Each call is its own small transaction.
// Thread affinity: the thread of its connection.

#include "protocol/protocol_layout.h"
#include "store/store_connection.h"

#include <QJsonObject>
#include <QString>

#include <optional>

namespace cairn {

/// An ID or the reason there is none.
struct IdResult {
  qint64 id = 0;
  QString error;
  bool ok() const { return error.isEmpty(); }
};

struct RobotRecord {
  QString name;       ///< unique, e.g. "robot 3" or "mrclam6 robot 1"
  int networkId = 0;  ///< radio ID 1–255; 0: none (a dataset robot)
  QString robotClass = QStringLiteral("ground");
  QString kinematics = QStringLiteral("differential");
  QJsonObject parameters;  ///< physical parameters: wheel base, mass, size, …
  QString modelRef;        ///< 3D model file or resource
};

struct SensorMount {
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;  ///< on the robot, metres and radians
};

struct ModuleSettingsChange {
  qint64 robotId = 0;
  int module = 0;
  QString moduleName;
  QJsonObject settings;  ///< field name → value, as decoded from the robot's settings report
  QString changedBy;     ///< who: "operator", "console", a user name
  double changedAtS = 0;
  qint64 sessionId = 0;  ///< 0: outside a session
};

class Catalog {
 public:
  explicit Catalog(StoreConnection &connection) : connection_(connection) {}

  /// Returns the robot of that name, creating it on first use.
  IdResult ensureRobot(const RobotRecord &robot);
  IdResult ensureSensor(qint64 robotId, const QString &sensorType, const QString &name, const SensorMount &mount = {});
  IdResult createSession(const QString &name, const QString &source, double startedAtS, const QString &notes = {});
  QString endSession(qint64 sessionId, double endedAtS);
  /// Sets both ends at once: an import knows them only after reading everything.
  QString setSessionSpan(qint64 sessionId, double startedAtS, double endedAtS);
  /// Stores a layout as JSON; the same (name, version) twice keeps the first.
  IdResult storeLayout(const ProtocolLayout &layout, double storedAtS);
  QString setRobotLayout(qint64 robotId, qint64 layoutId);
  /// Replaces the module's current settings and appends the change to the history.
  QString saveModuleSettings(const ModuleSettingsChange &change);
  std::optional<QJsonObject> moduleSettings(qint64 robotId, int module, QString *error = nullptr);

 private:
  IdResult findId(const QString &sql, const QVariantList &values);
  IdResult insertReturningId(const QString &sql, const QVariantList &values);

  StoreConnection &connection_;
};

}  // namespace cairn
