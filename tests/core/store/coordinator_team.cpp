#include "core/store/coordinator_team.h"

#include "store/catalog.h"
#include "store/schema.h"

#include <QSqlError>
#include <QSqlQuery>

#include <cmath>

namespace cairn::test {

QString makeCoordinatorTeam(const StoreSettings &database, const QString &name, int robots, CoordinatorTeam *team) {
  team->name = name;
  team->settings = database;
  team->settings.coordinator = name;
  StoreConnection c(team->settings);
  if (QString error = Schema::openAndMigrate(c); !error.isEmpty()) return error;
  Catalog catalog(c);
  const IdResult session = catalog.createSession(name + QStringLiteral(" session"), QStringLiteral("live"), 0);
  if (!session.ok()) return session.error;
  team->session = session.id;
  team->robots.clear();
  for (int r = 0; r < robots; ++r) {
    RobotRecord record;
    record.name = QStringLiteral("%1 robot %2").arg(name).arg(r + 1);
    const IdResult robot = catalog.ensureRobot(record);
    if (!robot.ok()) return robot.error;
    team->robots.push_back(robot.id);
  }
  return {};
}

ReportBatch teamOdometry(const CoordinatorTeam &team, int rows, double t0) {
  ReportBatch b;
  b.odometry.reserve(static_cast<std::size_t>(rows));
  for (int i = 0; i < rows; ++i) {
    OdometryRow r;
    r.stamp = {team.session, team.robots[static_cast<std::size_t>(i) % team.robots.size()], 0, t0 + i * 0.01};
    r.x = 0.001 * i;
    r.y = -0.002 * i;
    r.theta = std::fmod(0.0001 * i, 3.0);
    r.v = 0.3;
    r.w = -0.1;
    r.deviceTimeS = 0.01 * i;
    b.odometry.push_back(r);
  }
  return b;
}

ReportBatch teamLaserScans(const CoordinatorTeam &team, int scans, int beams, double t0) {
  ReportBatch b;
  b.laserScans.reserve(static_cast<std::size_t>(scans));
  for (int i = 0; i < scans; ++i) {
    LaserScanRow r;
    r.stamp = {team.session, team.robots[static_cast<std::size_t>(i) % team.robots.size()], 0, t0 + i * 0.02};
    r.angleMin = -M_PI / 2;
    r.angleStep = M_PI / (beams - 1);
    r.ranges.resize(static_cast<std::size_t>(beams));
    for (int k = 0; k < beams; ++k) r.ranges[static_cast<std::size_t>(k)] = 1.0f + 0.01f * static_cast<float>((i + k) % 400);
    b.laserScans.push_back(std::move(r));
  }
  return b;
}

QString rowsByCoordinator(StoreConnection &connection, const QString &table, std::map<QString, qint64> *rows) {
  rows->clear();
  QSqlQuery q(connection.database());
  if (!q.exec(QStringLiteral("SELECT s.coordinator, COUNT(*) FROM %1 t JOIN sessions s ON s.id = t.session_id "
                             "GROUP BY s.coordinator")
                  .arg(table)))
    return q.lastError().text();
  while (q.next()) (*rows)[q.value(0).toString()] = q.value(1).toLongLong();
  return {};
}

}  // namespace cairn::test
