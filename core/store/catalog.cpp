#include "store/catalog.h"

#include "protocol/layout_loader.h"

#include <QJsonDocument>
#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

namespace cairn {

namespace {
QString compactJson(const QJsonObject &o) { return QString::fromUtf8(QJsonDocument(o).toJson(QJsonDocument::Compact)); }
}  // namespace

IdResult Catalog::findId(const QString &sql, const QVariantList &values) {
  QSqlQuery q(connection_.database());
  q.prepare(sql);
  for (const QVariant &v : values) q.addBindValue(v);
  if (!q.exec()) return {0, q.lastError().text()};
  return {q.next() ? q.value(0).toLongLong() : 0, {}};
}

// RETURNING works on both engines (SQLite ≥ 3.35), so one statement gives the new ID.
IdResult Catalog::insertReturningId(const QString &sql, const QVariantList &values) {
  QSqlQuery q(connection_.database());
  q.prepare(sql + QStringLiteral(" RETURNING id"));
  for (const QVariant &v : values) q.addBindValue(v);
  if (!q.exec() || !q.next()) return {0, q.lastError().text()};
  return {q.value(0).toLongLong(), {}};
}

IdResult Catalog::ensureRobot(const RobotRecord &r) {
  IdResult found = findId(QStringLiteral("SELECT id FROM robots WHERE name = ?"), {r.name});
  if (!found.ok() || found.id) return found;
  IdResult made = insertReturningId(
      QStringLiteral("INSERT INTO robots (network_id, name, robot_class, kinematics, parameters_json, model_ref) "
                     "VALUES (?, ?, ?, ?, ?, ?)"),
      {r.networkId > 0 ? QVariant(r.networkId) : QVariant(QMetaType(QMetaType::LongLong)), r.name, r.robotClass, r.kinematics,
       compactJson(r.parameters), r.modelRef.isEmpty() ? QVariant(QMetaType(QMetaType::QString)) : QVariant(r.modelRef)});
  if (!made.ok()) made.error = QStringLiteral("cannot add robot '%1': %2").arg(r.name, made.error);
  return made;
}

IdResult Catalog::ensureSensor(qint64 robotId, const QString &sensorType, const QString &name, const SensorMount &m) {
  IdResult found = findId(QStringLiteral("SELECT id FROM sensors WHERE robot_id = ? AND name = ?"), {robotId, name});
  if (!found.ok() || found.id) return found;
  IdResult made = insertReturningId(
      QStringLiteral(
          "INSERT INTO sensors (robot_id, sensor_type, name, x, y, z, roll, pitch, yaw) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)"),
      {robotId, sensorType, name, m.x, m.y, m.z, m.roll, m.pitch, m.yaw});
  if (!made.ok()) made.error = QStringLiteral("cannot add sensor '%1' of robot %2: %3").arg(name).arg(robotId).arg(made.error);
  return made;
}

IdResult Catalog::createSession(const QString &name, const QString &source, double startedAtS, const QString &notes) {
  IdResult made = insertReturningId(
      QStringLiteral("INSERT INTO sessions (name, source, started_at_s, notes, coordinator) VALUES (?, ?, ?, ?, ?)"),
      {name, source, startedAtS, notes.isNull() ? QStringLiteral("") : notes,
       connection_.settings().coordinator.isNull() ? QStringLiteral("") : connection_.settings().coordinator});
  if (!made.ok()) made.error = QStringLiteral("cannot create session '%1': %2").arg(name, made.error);
  return made;
}

QString Catalog::endSession(qint64 sessionId, double endedAtS) {
  QSqlQuery q(connection_.database());
  q.prepare(QStringLiteral("UPDATE sessions SET ended_at_s = ? WHERE id = ?"));
  q.addBindValue(endedAtS);
  q.addBindValue(sessionId);
  return q.exec() ? QString() : q.lastError().text();
}

QString Catalog::setSessionSpan(qint64 sessionId, double startedAtS, double endedAtS) {
  QSqlQuery q(connection_.database());
  q.prepare(QStringLiteral("UPDATE sessions SET started_at_s = ?, ended_at_s = ? WHERE id = ?"));
  q.addBindValue(startedAtS);
  q.addBindValue(endedAtS);
  q.addBindValue(sessionId);
  return q.exec() ? QString() : q.lastError().text();
}

IdResult Catalog::storeLayout(const ProtocolLayout &layout, double storedAtS) {
  const QString name = QString::fromStdString(layout.name);
  IdResult found =
      findId(QStringLiteral("SELECT id FROM protocol_layouts WHERE name = ? AND version = ?"), {name, layout.version});
  if (!found.ok() || found.id) return found;
  return insertReturningId(
      QStringLiteral("INSERT INTO protocol_layouts (name, version, layout_json, stored_at_s) VALUES (?, ?, ?, ?)"),
      {name, layout.version, QString::fromUtf8(layoutToJson(layout)), storedAtS});
}

QString Catalog::setRobotLayout(qint64 robotId, qint64 layoutId) {
  QSqlQuery q(connection_.database());
  q.prepare(QStringLiteral("UPDATE robots SET layout_id = ? WHERE id = ?"));
  q.addBindValue(layoutId);
  q.addBindValue(robotId);
  return q.exec() ? QString() : q.lastError().text();
}

QString Catalog::saveModuleSettings(const ModuleSettingsChange &c) {
  QSqlDatabase db = connection_.database();
  if (!db.transaction()) return db.lastError().text();
  const QString json = compactJson(c.settings);
  QString error;
  {
    QSqlQuery q(db);
    q.prepare(QStringLiteral("DELETE FROM module_settings WHERE robot_id = ? AND module = ?"));
    q.addBindValue(c.robotId);
    q.addBindValue(c.module);
    if (!q.exec()) error = q.lastError().text();
  }
  if (error.isEmpty()) {
    QSqlQuery q(db);
    q.prepare(
        QStringLiteral("INSERT INTO module_settings (robot_id, module, module_name, settings_json, changed_at_s, changed_by) "
                       "VALUES (?, ?, ?, ?, ?, ?)"));
    for (const QVariant &v : QVariantList{c.robotId, c.module, c.moduleName, json, c.changedAtS, c.changedBy}) q.addBindValue(v);
    if (!q.exec()) error = q.lastError().text();
  }
  if (error.isEmpty()) {
    QSqlQuery q(db);
    q.prepare(
        QStringLiteral("INSERT INTO module_settings_history (robot_id, module, module_name, settings_json, changed_at_s, "
                       "changed_by, session_id) VALUES (?, ?, ?, ?, ?, ?, ?)"));
    for (const QVariant &v : QVariantList{c.robotId, c.module, c.moduleName, json, c.changedAtS, c.changedBy,
                                          c.sessionId ? QVariant(c.sessionId) : QVariant(QMetaType(QMetaType::LongLong))})
      q.addBindValue(v);
    if (!q.exec()) error = q.lastError().text();
  }
  if (!error.isEmpty() || !db.commit()) {
    if (error.isEmpty()) error = db.lastError().text();
    db.rollback();
    return QStringLiteral("cannot save the %1 settings of robot %2: %3").arg(c.moduleName).arg(c.robotId).arg(error);
  }
  return {};
}

std::optional<QJsonObject> Catalog::moduleSettings(qint64 robotId, int module, QString *error) {
  QSqlQuery q(connection_.database());
  q.prepare(QStringLiteral("SELECT settings_json FROM module_settings WHERE robot_id = ? AND module = ?"));
  q.addBindValue(robotId);
  q.addBindValue(module);
  if (!q.exec()) {
    if (error) *error = q.lastError().text();
    return std::nullopt;
  }
  if (!q.next()) return std::nullopt;
  return QJsonDocument::fromJson(q.value(0).toString().toUtf8()).object();
}

}  // namespace cairn
