#include "runtime/scenario.h"

#include "sim/world.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSet>

#include <algorithm>
#include <cmath>

#ifndef CAIRN_SOURCE_RESOURCES
#define CAIRN_SOURCE_RESOURCES ""
#endif

namespace cairn::runtime {

const ScenarioRobot *Scenario::robot(int id) const {
  for (const ScenarioRobot &r : robots)
    if (r.id == id) return &r;
  return nullptr;
}

const QStringList &scenarioSensorNames() {
  static const QStringList names{QStringLiteral("laser"),     QStringLiteral("ultrasonic"), QStringLiteral("infrared"),
                                 QStringLiteral("bumpers"),   QStringLiteral("compass"),    QStringLiteral("imu"),
                                 QStringLiteral("gps"),       QStringLiteral("battery"),    QStringLiteral("depth"),
                                 QStringLiteral("landmarks"), QStringLiteral("vision")};
  return names;
}

namespace {

constexpr int kMaxRobots = 32;
constexpr int kMaxTour = 250;  // the firmware holds at most this many waypoints

struct Parser {
  QString source;
  QString *error;
  bool failed = false;

  bool fail(const QString &field, const QString &what) {
    if (!failed && error) *error = QStringLiteral("%1: %2: %3").arg(source, field, what);
    failed = true;
    return false;
  }
  bool number(const QJsonValue &v, const QString &field, double *out) {
    if (!v.isDouble() || !std::isfinite(v.toDouble())) return fail(field, QStringLiteral("needs a number"));
    *out = v.toDouble();
    return true;
  }
  bool file(const QJsonValue &v, const QString &field, const QString &baseDir, QString *out) {
    if (!v.isString() || v.toString().isEmpty()) return fail(field, QStringLiteral("needs a file name"));
    const QString path = QDir(baseDir).absoluteFilePath(v.toString());
    if (!QFileInfo(path).isFile()) return fail(field, QStringLiteral("%1 does not exist").arg(QDir::cleanPath(path)));
    *out = QDir::cleanPath(path);
    return true;
  }
};

}  // namespace

namespace {

/// The top-level fields: names, world, walls, landmarks, duration.
bool parseScenarioFiles(Parser &p, const QJsonObject &o, const QString &baseDir, Scenario &s) {
  static const QSet<QString> known{QStringLiteral("name"),  QStringLiteral("description"), QStringLiteral("world"),
                                   QStringLiteral("walls"), QStringLiteral("landmarks"),   QStringLiteral("duration"),
                                   QStringLiteral("robots")};
  for (auto it = o.begin(); it != o.end(); ++it)
    if (!known.contains(it.key()))
      return p.fail(it.key(),
                    QStringLiteral("unknown field (known: name, description, world, walls, landmarks, duration, robots)"));
  s.name = o.value(QStringLiteral("name")).toString(QFileInfo(s.path).baseName());
  s.description = o.value(QStringLiteral("description")).toString();
  if (!o.contains(QStringLiteral("world")))
    return p.fail(QStringLiteral("world"), QStringLiteral("missing (the world file the robots drive in)"));
  if (!p.file(o.value(QStringLiteral("world")), QStringLiteral("world"), baseDir, &s.worldPath)) return false;
  if (o.contains(QStringLiteral("walls"))) {
    if (!p.file(o.value(QStringLiteral("walls")), QStringLiteral("walls"), baseDir, &s.wallsPath)) return false;
  } else if (s.worldPath.endsWith(QLatin1String(".xml"), Qt::CaseInsensitive)) {
    QFile world(s.worldPath);
    if (world.open(QIODevice::ReadOnly) && world.read(4096).contains("<LINEMAP")) s.wallsPath = s.worldPath;
  }
  if (o.contains(QStringLiteral("landmarks"))) {
    if (!p.file(o.value(QStringLiteral("landmarks")), QStringLiteral("landmarks"), baseDir, &s.landmarksPath)) return false;
    const auto landmarks = sim::World::loadLandmarks(s.landmarksPath.toStdString());
    if (!landmarks) return p.fail(QStringLiteral("landmarks"), QString::fromStdString(landmarks.error()));
    for (const sim::Landmark &l : landmarks.value()) s.landmarks.append({l.id, l.x, l.y});
  }
  if (o.contains(QStringLiteral("duration"))) {
    if (!p.number(o.value(QStringLiteral("duration")), QStringLiteral("duration"), &s.duration)) return false;
    if (s.duration <= 0) return p.fail(QStringLiteral("duration"), QStringLiteral("must be a positive number of seconds"));
  }
  return true;
}

// A sensor's place on the robot, "KEY": [x, y, yaw] in metres and degrees; absent: unset.
bool parseMount(Parser &p, const QJsonObject &r, const QString &key, const QString &at, std::optional<Eigen::Vector3d> *mount) {
  if (!r.contains(key)) return true;
  const QString mat = at + QLatin1Char('.') + key;
  const QJsonArray m = r.value(key).toArray();
  if (!r.value(key).isArray() || m.size() != 3)
    return p.fail(mat, QStringLiteral("needs [x, y, yaw]: metres ahead and left of the axle centre, degrees"));
  double x = 0, y = 0, yawDeg = 0;
  if (!p.number(m[0], mat + QStringLiteral("[0]"), &x) || !p.number(m[1], mat + QStringLiteral("[1]"), &y) ||
      !p.number(m[2], mat + QStringLiteral("[2]"), &yawDeg))
    return false;
  if (std::abs(x) > 1.0 || std::abs(y) > 1.0 || std::abs(yawDeg) > 180.0)
    return p.fail(mat, QStringLiteral("needs |x|, |y| ≤ 1 m and |yaw| ≤ 180°"));
  *mount = Eigen::Vector3d(x, y, yawDeg * M_PI / 180.0);
  return true;
}

/// A robot's id, start pose, seed, wheel error, sensor mounts, link delay and clock drift.
bool parseRobotBasics(Parser &p, const QJsonObject &r, const QString &at, QSet<int> &ids, ScenarioRobot &robot) {
  double id = 0;
  if (!p.number(r.value(QStringLiteral("id")), at + QStringLiteral(".id"), &id)) return false;
  if (id != std::floor(id) || id < 1 || id > 255)
    return p.fail(at + QStringLiteral(".id"), QStringLiteral("needs a whole number from 1 to 255"));
  robot.id = int(id);
  if (ids.contains(robot.id)) return p.fail(at + QStringLiteral(".id"), QStringLiteral("robot %1 is listed twice").arg(robot.id));
  ids.insert(robot.id);
  const QJsonArray start = r.value(QStringLiteral("start")).toArray();
  if (!r.value(QStringLiteral("start")).isArray() || start.size() != 3)
    return p.fail(at + QStringLiteral(".start"), QStringLiteral("needs [x, y, theta] in metres and radians"));
  if (!p.number(start[0], at + QStringLiteral(".start[0]"), &robot.x) ||
      !p.number(start[1], at + QStringLiteral(".start[1]"), &robot.y) ||
      !p.number(start[2], at + QStringLiteral(".start[2]"), &robot.theta))
    return false;
  if (r.contains(QStringLiteral("seed"))) {
    double seed = 0;
    if (!p.number(r.value(QStringLiteral("seed")), at + QStringLiteral(".seed"), &seed)) return false;
    if (seed < 0 || seed != std::floor(seed) || seed > 9e15)
      return p.fail(at + QStringLiteral(".seed"), QStringLiteral("needs a non-negative whole number"));
    robot.seed = quint64(seed);
  }
  if (r.contains(QStringLiteral("wheel_error"))) {
    double e = 0;
    if (!p.number(r.value(QStringLiteral("wheel_error")), at + QStringLiteral(".wheel_error"), &e)) return false;
    if (e < -0.2 || e > 0.2)
      return p.fail(at + QStringLiteral(".wheel_error"), QStringLiteral("needs a number from -0.2 to 0.2"));
    robot.wheelError = e;
  }
  for (auto [key, mount] : {std::pair{"laser_mount", &robot.laserMount}, std::pair{"depth_mount", &robot.depthMount},
                            std::pair{"landmark_mount", &robot.landmarkMount}})
    if (!parseMount(p, r, QLatin1String(key), at, mount)) return false;
  if (r.contains(QStringLiteral("link_delay"))) {
    const QString lat = at + QStringLiteral(".link_delay");
    const QJsonArray d = r.value(QStringLiteral("link_delay")).toArray();
    double latency = 0, jitter = 0;
    if (!r.value(QStringLiteral("link_delay")).isArray() || d.size() != 2)
      return p.fail(lat, QStringLiteral("needs [latency, jitter] in milliseconds"));
    if (!p.number(d[0], lat + QStringLiteral("[0]"), &latency) || !p.number(d[1], lat + QStringLiteral("[1]"), &jitter))
      return false;
    if (latency != std::floor(latency) || jitter != std::floor(jitter) || latency < 0 || latency > 2000 || jitter < 0 ||
        jitter > latency)
      return p.fail(lat, QStringLiteral("needs whole milliseconds, latency 0–2000 and jitter at most the latency"));
    robot.linkLatencyMs = int(latency);
    robot.linkJitterMs = int(jitter);
  }
  if (r.contains(QStringLiteral("clock_drift_ppm"))) {
    double ppm = 0;
    if (!p.number(r.value(QStringLiteral("clock_drift_ppm")), at + QStringLiteral(".clock_drift_ppm"), &ppm)) return false;
    if (std::abs(ppm) > 1000)
      return p.fail(at + QStringLiteral(".clock_drift_ppm"), QStringLiteral("needs ppm from -1000 to 1000"));
    robot.clockDriftPpm = ppm;
  }
  return true;
}

bool parseRobotSensors(Parser &p, const QJsonObject &r, const QString &at, ScenarioRobot &robot) {
  if (!r.contains(QStringLiteral("sensors"))) return true;
  const QString sat = at + QStringLiteral(".sensors");
  const QJsonValue sv = r.value(QStringLiteral("sensors"));
  const QString known = scenarioSensorNames().join(QStringLiteral(", "));
  if (!sv.isArray() || sv.toArray().isEmpty())
    return p.fail(sat, QStringLiteral("needs a non-empty list of sensor names (known: %1)").arg(known));
  const QJsonArray list = sv.toArray();
  for (qsizetype k = 0; k < list.size(); ++k) {
    const QString name = list[k].toString();
    const QString kat = sat + QStringLiteral("[%1]").arg(k);
    if (!list[k].isString() || !scenarioSensorNames().contains(name))
      return p.fail(
          kat,
          QStringLiteral("unknown sensor %1 (known: %2)")
              .arg(list[k].isString() ? QLatin1Char('"') + name + QLatin1Char('"') : QStringLiteral("(not a string)"), known));
    if (robot.sensors.contains(name)) return p.fail(kat, QStringLiteral("\"%1\" is listed twice").arg(name));
    robot.sensors.append(name);
  }
  return true;
}

/// "vision": {rate_hz, latency_s, sigma_deg, bound_deg, dropout}, each optional, in
/// cairn-robot --vision's ranges; the sensor itself must be listed.
bool parseRobotVision(Parser &p, const QJsonObject &r, const QString &at, ScenarioRobot &robot) {
  if (!r.contains(QStringLiteral("vision"))) return true;
  const QString vat = at + QStringLiteral(".vision");
  if (!r.value(QStringLiteral("vision")).isObject())
    return p.fail(vat, QStringLiteral("needs an object of rate_hz, latency_s, sigma_deg, bound_deg, dropout"));
  if (!robot.sensors.contains(QStringLiteral("vision")))
    return p.fail(vat, QStringLiteral("needs \"vision\" in the robot's sensors"));
  const QJsonObject o = r.value(QStringLiteral("vision")).toObject();
  sim::VisionHeadingOptions v;
  const struct {
    const char *key;
    double *value, lo, hi;
    bool positive;
  } fields[] = {{"rate_hz", &v.rateHz, 0.0, 50.0, true},
                {"latency_s", &v.latency, 0.0, 10.0, false},
                {"sigma_deg", &v.sigmaDeg, 0.0, 90.0, false},
                {"bound_deg", &v.boundDeg, 0.0, 180.0, false},
                {"dropout", &v.dropout, 0.0, 1.0, false}};
  for (auto it = o.begin(); it != o.end(); ++it) {
    const auto *f =
        std::find_if(std::begin(fields), std::end(fields), [&](const auto &f) { return it.key() == QLatin1String(f.key); });
    if (f == std::end(fields))
      return p.fail(vat + QLatin1Char('.') + it.key(),
                    QStringLiteral("unknown field (known: rate_hz, latency_s, sigma_deg, bound_deg, dropout)"));
    const QString fat = vat + QLatin1Char('.') + it.key();
    if (!p.number(it.value(), fat, f->value)) return false;
    if (*f->value < f->lo || *f->value > f->hi || (f->positive && *f->value <= 0.0))
      return p.fail(fat, QStringLiteral("needs a number %1 %2 to %3").arg(f->positive ? "above" : "from").arg(f->lo).arg(f->hi));
  }
  robot.vision = v;
  return true;
}

/// Headings not given face the next waypoint, so the robot does not stop to turn twice.
void faceNextWaypoints(ScenarioRobot &robot, const QList<bool> &headingGiven) {
  for (qsizetype k = 0; k < robot.tour.size(); ++k) {
    if (headingGiven[k]) continue;
    const double fromX = k + 1 < robot.tour.size() ? robot.tour[k].x : (k > 0 ? robot.tour[k - 1].x : robot.x);
    const double fromY = k + 1 < robot.tour.size() ? robot.tour[k].y : (k > 0 ? robot.tour[k - 1].y : robot.y);
    const double toX = k + 1 < robot.tour.size() ? robot.tour[k + 1].x : robot.tour[k].x;
    const double toY = k + 1 < robot.tour.size() ? robot.tour[k + 1].y : robot.tour[k].y;
    robot.tour[k].theta = (toX == fromX && toY == fromY) ? robot.theta : std::atan2(toY - fromY, toX - fromX);
  }
}

template <typename CheckFree>
bool parseRobotTour(Parser &p, const QJsonObject &r, const QString &at, const CheckFree &checkFree, ScenarioRobot &robot) {
  const QJsonValue tourValue = r.value(QStringLiteral("tour"));
  if (!tourValue.isUndefined() && !tourValue.isArray())
    return p.fail(at + QStringLiteral(".tour"), QStringLiteral("needs a list of [x, y] or [x, y, theta] waypoints"));
  const QJsonArray tour = tourValue.toArray();
  if (tour.size() > kMaxTour) return p.fail(at + QStringLiteral(".tour"), QStringLiteral("at most %1 waypoints").arg(kMaxTour));
  QList<bool> headingGiven;
  for (qsizetype k = 0; k < tour.size(); ++k) {
    const QString wat = at + QStringLiteral(".tour[%1]").arg(k);
    const QJsonArray w = tour[k].toArray();
    if (!tour[k].isArray() || (w.size() != 2 && w.size() != 3))
      return p.fail(wat, QStringLiteral("needs [x, y] or [x, y, theta]"));
    ScenarioWaypoint wp;
    if (!p.number(w[0], wat + QStringLiteral("[0]"), &wp.x) || !p.number(w[1], wat + QStringLiteral("[1]"), &wp.y)) return false;
    if (w.size() == 3 && !p.number(w[2], wat + QStringLiteral("[2]"), &wp.theta)) return false;
    if (!checkFree(wat, robot.id, wp.x, wp.y)) return false;
    robot.tour.append(wp);
    headingGiven.append(w.size() == 3);
  }
  faceNextWaypoints(robot, headingGiven);
  return true;
}

template <typename CheckFree>
bool parseRobots(Parser &p, const QJsonValue &robotsValue, const CheckFree &checkFree, Scenario &s) {
  if (!robotsValue.isArray() || robotsValue.toArray().isEmpty())
    return p.fail(QStringLiteral("robots"), QStringLiteral("needs a non-empty list of robots"));
  const QJsonArray robots = robotsValue.toArray();
  if (robots.size() > kMaxRobots) return p.fail(QStringLiteral("robots"), QStringLiteral("at most %1 robots").arg(kMaxRobots));
  static const QSet<QString> robotFields{
      QStringLiteral("id"),          QStringLiteral("start"),           QStringLiteral("seed"),
      QStringLiteral("wheel_error"), QStringLiteral("sensors"),         QStringLiteral("tour"),
      QStringLiteral("laser_mount"), QStringLiteral("depth_mount"),     QStringLiteral("landmark_mount"),
      QStringLiteral("link_delay"),  QStringLiteral("clock_drift_ppm"), QStringLiteral("vision")};
  QSet<int> ids;
  for (qsizetype i = 0; i < robots.size(); ++i) {
    const QString at = QStringLiteral("robots[%1]").arg(i);
    if (!robots[i].isObject()) return p.fail(at, QStringLiteral("needs an object with id, start and tour"));
    const QJsonObject r = robots[i].toObject();
    for (auto it = r.begin(); it != r.end(); ++it)
      if (!robotFields.contains(it.key()))
        return p.fail(at + QLatin1Char('.') + it.key(),
                      QStringLiteral("unknown field (known: id, start, seed, wheel_error, sensors, laser_mount, "
                                     "depth_mount, landmark_mount, link_delay, clock_drift_ppm, vision, tour)"));
    ScenarioRobot robot;
    if (!parseRobotBasics(p, r, at, ids, robot)) return false;
    if (!checkFree(at + QStringLiteral(".start"), robot.id, robot.x, robot.y)) return false;
    if (!parseRobotSensors(p, r, at, robot) || !parseRobotVision(p, r, at, robot) || !parseRobotTour(p, r, at, checkFree, robot))
      return false;
    s.robots.append(robot);
  }
  return true;
}

}  // namespace

std::optional<Scenario> parseScenario(const QByteArray &json, const QString &baseDir, const QString &sourceName, QString *error,
                                      double robotRadius) {
  Parser p{sourceName, error};
  QJsonParseError jsonError;
  const QJsonDocument doc = QJsonDocument::fromJson(json, &jsonError);
  if (jsonError.error != QJsonParseError::NoError) {
    if (error)
      *error = QStringLiteral("%1: not valid JSON at offset %2: %3")
                   .arg(sourceName)
                   .arg(jsonError.offset)
                   .arg(jsonError.errorString());
    return std::nullopt;
  }
  if (!doc.isObject()) {
    if (error) *error = QStringLiteral("%1: the scenario must be a JSON object").arg(sourceName);
    return std::nullopt;
  }
  const QJsonObject o = doc.object();
  Scenario s;
  s.path = sourceName;
  if (!parseScenarioFiles(p, o, baseDir, s)) return std::nullopt;
  const auto world = sim::World::load(s.worldPath.toStdString());
  if (!world) {
    p.fail(QStringLiteral("world"), QString::fromStdString(world.error()));
    return std::nullopt;
  }
  // A line world has no walls off its extent, so free space there is no place to start.
  auto checkFree = [&](const QString &field, int robot, double x, double y) {
    const sim::World &w = world.value();
    const QString at = QStringLiteral("robot %1 at (%2, %3)").arg(robot).arg(x, 0, 'f', 2).arg(y, 0, 'f', 2);
    if (!w.contains(x, y))
      return p.fail(field, QStringLiteral("%1 lies outside the world (x %2 to %3, y %4 to %5 m)")
                               .arg(at)
                               .arg(w.minX(), 0, 'f', 2)
                               .arg(w.maxX(), 0, 'f', 2)
                               .arg(w.minY(), 0, 'f', 2)
                               .arg(w.maxY(), 0, 'f', 2));
    if (w.isFree(x, y, robotRadius)) return true;
    return p.fail(field,
                  QStringLiteral("%1 lies within the robot's radius (%2 m) of a wall").arg(at).arg(robotRadius, 0, 'g', 2));
  };
  if (!parseRobots(p, o.value(QStringLiteral("robots")), checkFree, s)) return std::nullopt;
  return s;
}

std::optional<Scenario> loadScenario(const QString &path, QString *error, double robotRadius) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    if (error) *error = QStringLiteral("cannot read the scenario %1: %2").arg(path, file.errorString());
    return std::nullopt;
  }
  const QFileInfo info(path);
  return parseScenario(file.readAll(), info.absolutePath(), info.absoluteFilePath(), error, robotRadius);
}

QString scenarioDirectory() {
  QStringList candidates;
  if (const QString env = qEnvironmentVariable("CAIRN_SCENARIOS"); !env.isEmpty()) candidates << env;
  if (QCoreApplication::instance())
    candidates << QCoreApplication::applicationDirPath() + QStringLiteral("/../share/cairn/scenarios");
  if (const QString source = QStringLiteral(CAIRN_SOURCE_RESOURCES); !source.isEmpty())
    candidates << source + QStringLiteral("/scenarios");
  for (const QString &c : candidates)
    if (QFileInfo(c).isDir()) return QDir(c).absolutePath();
  return {};
}

QString resolveScenarioPath(const QString &nameOrPath) {
  if (QFileInfo(nameOrPath).isFile() || nameOrPath.contains(QLatin1Char('/'))) return nameOrPath;
  const QString dir = scenarioDirectory();
  if (dir.isEmpty()) return nameOrPath;
  const QString withJson = nameOrPath.endsWith(QLatin1String(".json")) ? nameOrPath : nameOrPath + QStringLiteral(".json");
  const QString shipped = dir + QLatin1Char('/') + withJson;
  return QFileInfo(shipped).isFile() ? shipped : nameOrPath;
}

}  // namespace cairn::runtime
