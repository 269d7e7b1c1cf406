#include "center/deployment.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSet>

#include <algorithm>
#include <cmath>

namespace cairn::center {

const DeploymentCoordinator *Deployment::coordinator(int id) const {
  for (const auto &c : coordinators)
    if (c.id == id) return &c;
  return nullptr;
}

QString Deployment::wallsPath() const { return coordinators.isEmpty() ? QString() : coordinators.front().scenario.wallsPath; }

namespace {

struct Failure {
  QString source;
  QString *error;
  std::nullopt_t operator()(const QString &field, const QString &what) const {
    if (error) *error = QStringLiteral("%1: %2: %3").arg(source, field, what);
    return std::nullopt;
  }
};

}  // namespace

std::optional<Deployment> parseDeployment(const QByteArray &json, const QString &baseDir, const QString &sourceName,
                                          QString *error) {
  const Failure fail{sourceName, error};
  QJsonParseError parseError;
  const QJsonDocument doc = QJsonDocument::fromJson(json, &parseError);
  if (doc.isNull()) return fail(QStringLiteral("JSON"), parseError.errorString());
  if (!doc.isObject()) return fail(QStringLiteral("JSON"), QStringLiteral("needs an object"));
  const QJsonObject o = doc.object();
  Deployment d;
  d.path = sourceName;
  d.name = o.value("name").toString();
  if (d.name.isEmpty()) return fail(QStringLiteral("name"), QStringLiteral("needs a name"));
  d.description = o.value("description").toString();

  const QJsonObject center = o.value("center").toObject();
  if (center.contains("port")) {
    const double port = center.value("port").toDouble(-1);
    if (port < 1 || port > 65535 || port != std::floor(port))
      return fail(QStringLiteral("center.port"), QStringLiteral("needs a UDP port 1–65535"));
    d.centerPort = static_cast<quint16>(port);
  }
  if (center.contains("key")) {
    const QString key = center.value("key").toString();
    if (key.isEmpty()) return fail(QStringLiteral("center.key"), QStringLiteral("needs a file name"));
    d.keyPath = QDir::cleanPath(QDir(baseDir).absoluteFilePath(key));
  }

  const QString frames = o.value("frames").toString();
  if (frames != QLatin1String("known") && frames != QLatin1String("unknown"))
    return fail(QStringLiteral("frames"), QStringLiteral("needs \"known\" or \"unknown\", not '%1'").arg(frames));
  d.framesKnown = frames == QLatin1String("known");

  const QJsonArray list = o.value("coordinators").toArray();
  if (list.isEmpty()) return fail(QStringLiteral("coordinators"), QStringLiteral("needs at least one coordinator"));
  QSet<int> robotIds;
  for (qsizetype i = 0; i < list.size(); ++i) {
    const QString at = QStringLiteral("coordinators[%1]").arg(i);
    const QJsonObject c = list.at(i).toObject();
    DeploymentCoordinator coordinator;
    const double id = c.value("id").toDouble(-1);
    if (id < 1 || id > kMaxCoordinatorId || id != std::floor(id))
      return fail(at + QStringLiteral(".id"), QStringLiteral("needs a coordinator ID 1–%1").arg(kMaxCoordinatorId));
    coordinator.id = static_cast<int>(id);
    if (d.coordinator(coordinator.id))
      return fail(at + QStringLiteral(".id"), QStringLiteral("coordinator %1 is listed twice").arg(coordinator.id));
    const QString scenario = c.value("scenario").toString();
    if (scenario.isEmpty()) return fail(at + QStringLiteral(".scenario"), QStringLiteral("needs a scenario file"));
    coordinator.scenarioPath = QDir::cleanPath(QDir(baseDir).absoluteFilePath(scenario));
    QString scenarioError;
    const auto loaded = runtime::loadScenario(coordinator.scenarioPath, &scenarioError);
    if (!loaded) return fail(at + QStringLiteral(".scenario"), scenarioError);
    coordinator.scenario = *loaded;
    if (coordinator.scenario.robots.isEmpty())
      return fail(at + QStringLiteral(".scenario"), QStringLiteral("%1 has no robots").arg(coordinator.scenarioPath));
    for (const auto &r : coordinator.scenario.robots) {
      if (robotIds.contains(r.id))
        return fail(at + QStringLiteral(".scenario"),
                    QStringLiteral("robot %1 is in two coordinators' teams; robot IDs are unique in a deployment").arg(r.id));
      robotIds.insert(r.id);
    }
    if (!d.coordinators.isEmpty() && coordinator.scenario.worldPath != d.coordinators.front().scenario.worldPath)
      return fail(at + QStringLiteral(".scenario"),
                  QStringLiteral("its world %1 is not the first coordinator's %2")
                      .arg(coordinator.scenario.worldPath, d.coordinators.front().scenario.worldPath));
    const auto &first = coordinator.scenario.robots.front();
    coordinator.frame = Eigen::Vector3d(first.x, first.y, first.theta);
    d.duration = std::max(d.duration, coordinator.scenario.duration);
    d.coordinators.append(coordinator);
  }
  if (o.contains("duration")) {
    d.duration = o.value("duration").toDouble(-1);
    if (!(d.duration > 0) || d.duration > 24 * 3600)
      return fail(QStringLiteral("duration"), QStringLiteral("needs a positive number of seconds"));
  }
  return d;
}

std::optional<Deployment> loadDeployment(const QString &path, QString *error) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    if (error) *error = QStringLiteral("cannot read the deployment %1: %2").arg(path, file.errorString());
    return std::nullopt;
  }
  const QFileInfo info(path);
  return parseDeployment(file.readAll(), info.absolutePath(), info.absoluteFilePath(), error);
}

QString resolveDeploymentPath(const QString &nameOrPath) {
  if (QFileInfo(nameOrPath).isFile() || nameOrPath.contains(QLatin1Char('/'))) return nameOrPath;
  const QString scenarios = runtime::scenarioDirectory();
  if (scenarios.isEmpty()) return nameOrPath;
  const QString withJson = nameOrPath.endsWith(QLatin1String(".json")) ? nameOrPath : nameOrPath + QStringLiteral(".json");
  const QString shipped = QDir(scenarios + QStringLiteral("/../deployments")).absoluteFilePath(withJson);
  return QFileInfo(shipped).isFile() ? QDir::cleanPath(shipped) : nameOrPath;
}

}  // namespace cairn::center
