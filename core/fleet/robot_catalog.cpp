#include "fleet/robot_catalog.h"

#include "protocol/layout_loader.h"

#include <QJsonDocument>
#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

namespace cairn {

namespace {

QVariant nullable(const QString &s) { return s.isEmpty() ? QVariant(QMetaType(QMetaType::QString)) : QVariant(s); }

// Runs one statement; the query stays for reading rows.
bool run(QSqlQuery &q, const QString &sql, const QVariantList &values, QString *error) {
  q.prepare(sql);
  for (const QVariant &v : values) q.addBindValue(v);
  if (q.exec()) return true;
  *error = q.lastError().text();
  return false;
}

constexpr auto kSelectRobot =
    "SELECT t.network_id, r.id, r.name, r.robot_class, r.kinematics, r.parameters_json, r.model_ref, t.link_uri, l.layout_json "
    "FROM team_robots t JOIN robots r ON r.id = t.robot_id LEFT JOIN protocol_layouts l ON l.id = r.layout_id";

}  // namespace

QList<RobotDefinition> RobotCatalog::teamRobots(QString *error) {
  QList<RobotDefinition> robots;
  QList<qint64> rowIds;
  QString why;
  QSqlDatabase db = connection_.database();
  {
    QSqlQuery q(db);
    if (!run(q, QLatin1String(kSelectRobot) + QStringLiteral(" ORDER BY t.network_id"), {}, &why)) {
      if (error) *error = QStringLiteral("cannot read the team robots: %1").arg(why);
      return {};
    }
    while (q.next()) {
      RobotDefinition r;
      r.networkId = q.value(0).toInt();
      rowIds << q.value(1).toLongLong();
      r.name = q.value(2).toString();
      r.robotClass = q.value(3).toString();
      r.kinematics = q.value(4).toString();
      r.physical = PhysicalParameters::fromJson(QJsonDocument::fromJson(q.value(5).toString().toUtf8()).object());
      r.modelPath = q.value(6).toString();
      r.linkUri = q.value(7).toString();
      r.layoutJson = q.value(8).toString().toUtf8();
      robots << r;
    }
  }
  for (qsizetype i = 0; i < robots.size(); ++i) {
    QSqlQuery q(db);
    if (!run(q, QStringLiteral("SELECT sensor_type, name, x, y, z, roll, pitch, yaw FROM sensors WHERE robot_id = ? ORDER BY id"),
             {rowIds[i]}, &why)) {
      if (error) *error = QStringLiteral("cannot read the sensors of robot %1: %2").arg(robots[i].networkId).arg(why);
      return {};
    }
    while (q.next())
      robots[i].sensors.append({q.value(0).toString(), q.value(1).toString(),
                                SensorMount{q.value(2).toDouble(), q.value(3).toDouble(), q.value(4).toDouble(),
                                            q.value(5).toDouble(), q.value(6).toDouble(), q.value(7).toDouble()}});
  }
  if (error) error->clear();
  return robots;
}

std::optional<RobotDefinition> RobotCatalog::teamRobot(int networkId, QString *error) {
  QString why;
  const QList<RobotDefinition> all = teamRobots(&why);
  if (error) *error = why;
  for (const RobotDefinition &r : all)
    if (r.networkId == networkId) return r;
  return std::nullopt;
}

QString RobotCatalog::fillRoster(TeamRoster *roster) {
  QString why;
  QSqlQuery q(connection_.database());
  if (!run(q, QStringLiteral("SELECT t.network_id, r.name FROM team_robots t JOIN robots r ON r.id = t.robot_id"), {}, &why))
    return QStringLiteral("cannot read the team robots: %1").arg(why);
  while (q.next()) roster->stored.insert(q.value(0).toInt(), q.value(1).toString());
  if (!run(q, QStringLiteral("SELECT name FROM robots"), {}, &why))
    return QStringLiteral("cannot read the robot names: %1").arg(why);
  while (q.next()) roster->storedNames.insert(q.value(0).toString());
  return {};
}

namespace {

// The steps of saveTeamRobot, inside its transaction: each returns false with *error set
// (which may be empty: the caller then reports the query's own error, as before).

// The layout: one (name, version) is one layout forever, so stored data stays decodable.
bool storeLayout(QSqlDatabase &db, const QString &layoutName, int version, const QString &layoutJson, double nowS,
                 qint64 *layoutId, QString *error) {
  *layoutId = 0;
  {
    QSqlQuery q(db);
    if (!run(q, QStringLiteral("SELECT id, layout_json FROM protocol_layouts WHERE name = ? AND version = ?"),
             {layoutName, version}, error))
      return false;
    if (q.next()) {
      const LayoutLoadResult stored = parseLayout(q.value(1).toString().toUtf8());
      if (!stored.ok() || layoutToJson(*stored.layout) != layoutJson.toUtf8()) {
        *error = QStringLiteral(
                     "a different layout '%1' version %2 is already stored; give the edited layout another "
                     "version (e.g. %3) or name")
                     .arg(layoutName)
                     .arg(version)
                     .arg(version + 1);
        return false;
      }
      *layoutId = q.value(0).toLongLong();
    }
  }
  if (!*layoutId) {
    QSqlQuery q(db);
    if (!run(q,
             QStringLiteral(
                 "INSERT INTO protocol_layouts (name, version, layout_json, stored_at_s) VALUES (?, ?, ?, ?) RETURNING id"),
             {layoutName, version, layoutJson, nowS}, error) ||
        !q.next()) {
      if (error->isEmpty()) *error = q.lastError().text();
      return false;
    }
    *layoutId = q.value(0).toLongLong();
  }
  return true;
}

// The robot's row: the edited robot's, else one of the same name no team robot holds
// (e.g. "robot 3" made by the session recorder), else none (*robotId 0: a new one). The
// radio ID must be free or the robot's own.
bool findRobotRow(QSqlDatabase &db, const RobotDefinition &robot, const QString &name, int replacing, qint64 *robotId,
                  QString *error) {
  *robotId = 0;
  QSqlQuery q(db);
  if (replacing > 0) {
    if (!run(q, QStringLiteral("SELECT robot_id FROM team_robots WHERE network_id = ?"), {replacing}, error)) return false;
    if (q.next()) *robotId = q.value(0).toLongLong();
  }
  if (!*robotId) {
    if (!run(q,
             QStringLiteral(
                 "SELECT r.id, t.network_id FROM robots r LEFT JOIN team_robots t ON t.robot_id = r.id WHERE r.name = ?"),
             {name}, error))
      return false;
    if (q.next()) {
      if (!q.value(1).isNull()) {
        *error = QStringLiteral("the name is taken by robot %1").arg(q.value(1).toInt());
        return false;
      }
      *robotId = q.value(0).toLongLong();
    }
  }
  if (!run(q, QStringLiteral("SELECT robot_id FROM team_robots WHERE network_id = ?"), {robot.networkId}, error)) return false;
  if (q.next() && q.value(0).toLongLong() != *robotId) {
    *error = QStringLiteral("ID %1 belongs to another team robot").arg(robot.networkId);
    return false;
  }
  return true;
}

// Updates the robot's row (or inserts it, setting *robotId) and its team_robots row.
bool writeRobotRows(QSqlDatabase &db, const RobotDefinition &robot, const QString &name, qint64 layoutId, double nowS,
                    qint64 *robotId, QString *error) {
  QSqlQuery q(db);
  const QVariantList values{robot.networkId,
                            name,
                            robot.robotClass,
                            robot.kinematics,
                            QString::fromUtf8(QJsonDocument(robot.physical.toJson()).toJson(QJsonDocument::Compact)),
                            nullable(robot.modelPath),
                            layoutId};
  if (*robotId) {
    if (!run(q,
             QStringLiteral("UPDATE robots SET network_id = ?, name = ?, robot_class = ?, kinematics = ?, parameters_json = ?, "
                            "model_ref = ?, layout_id = ? WHERE id = ?"),
             values + QVariantList{*robotId}, error))
      return false;
  } else {
    if (!run(q,
             QStringLiteral(
                 "INSERT INTO robots (network_id, name, robot_class, kinematics, parameters_json, model_ref, layout_id) "
                 "VALUES (?, ?, ?, ?, ?, ?, ?) RETURNING id"),
             values, error) ||
        !q.next()) {
      if (error->isEmpty()) *error = q.lastError().text();
      return false;
    }
    *robotId = q.value(0).toLongLong();
  }
  if (!run(q, QStringLiteral("DELETE FROM team_robots WHERE robot_id = ?"), {*robotId}, error)) return false;
  return run(q, QStringLiteral("INSERT INTO team_robots (network_id, robot_id, link_uri, updated_at_s) VALUES (?, ?, ?, ?)"),
             {robot.networkId, *robotId, robot.linkUri.trimmed(), nowS}, error);
}

// Sensors: kept rows keep their IDs (reports point at them), new ones are added, and
// removed ones go unless reports were recorded with them.
bool syncSensors(QSqlDatabase &db, const RobotDefinition &robot, qint64 robotId, QString *error) {
  QHash<QString, qint64> existing;
  {
    QSqlQuery q(db);
    if (!run(q, QStringLiteral("SELECT id, name FROM sensors WHERE robot_id = ?"), {robotId}, error)) return false;
    while (q.next()) existing.insert(q.value(1).toString(), q.value(0).toLongLong());
  }
  for (const SensorDefinition &s : robot.sensors) {
    const SensorMount &m = s.mount;
    QSqlQuery q(db);
    const QString sensorName = s.name.trimmed();
    if (const auto it = existing.constFind(sensorName); it != existing.constEnd()) {
      if (!run(q,
               QStringLiteral(
                   "UPDATE sensors SET sensor_type = ?, x = ?, y = ?, z = ?, roll = ?, pitch = ?, yaw = ? WHERE id = ?"),
               {s.type, m.x, m.y, m.z, m.roll, m.pitch, m.yaw, *it}, error))
        return false;
      existing.remove(sensorName);
    } else if (!run(q,
                    QStringLiteral("INSERT INTO sensors (robot_id, sensor_type, name, x, y, z, roll, pitch, yaw) "
                                   "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)"),
                    {robotId, s.type, sensorName, m.x, m.y, m.z, m.roll, m.pitch, m.yaw}, error)) {
      return false;
    }
  }
  for (auto it = existing.constBegin(); it != existing.constEnd(); ++it) {
    QSqlQuery q(db);
    if (!run(q, QStringLiteral("DELETE FROM sensors WHERE id = ?"), {it.value()}, error)) {
      *error = QStringLiteral("sensor '%1' has recorded reports and cannot be removed (%2)").arg(it.key(), *error);
      return false;
    }
  }
  return true;
}

}  // namespace

IdResult RobotCatalog::saveTeamRobot(const RobotDefinition &robot, int replacing, double nowS) {
  const QString name = robot.name.trimmed();
  const LayoutLoadResult parsed = robot.layoutJson.isEmpty() ? LayoutLoadResult{builtinRobotLayout(), {}}
                                                             : parseLayout(robot.layoutJson, QStringLiteral("layout"));
  if (!parsed.ok()) return {0, QStringLiteral("robot '%1' not stored: %2").arg(name, parsed.error)};
  const QString layoutJson = QString::fromUtf8(layoutToJson(*parsed.layout));
  const QString layoutName = QString::fromStdString(parsed.layout->name);

  QSqlDatabase db = connection_.database();
  if (!db.transaction()) return {0, db.lastError().text()};
  QString error;
  qint64 layoutId = 0, robotId = 0;
  auto fail = [&](const QString &why) {
    db.rollback();
    return IdResult{0, QStringLiteral("robot '%1' (ID %2) not stored: %3").arg(name).arg(robot.networkId).arg(why)};
  };
  if (!storeLayout(db, layoutName, parsed.layout->version, layoutJson, nowS, &layoutId, &error)) return fail(error);
  if (!findRobotRow(db, robot, name, replacing, &robotId, &error)) return fail(error);
  if (!writeRobotRows(db, robot, name, layoutId, nowS, &robotId, &error)) return fail(error);
  if (!syncSensors(db, robot, robotId, &error)) return fail(error);
  if (!db.commit()) return fail(db.lastError().text());
  return {robotId, {}};
}

}  // namespace cairn
