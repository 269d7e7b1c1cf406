#include "team/coordinator.h"  // first: it declares the meta-types slam_worker.h uses

#include "runtime/scenario_run.h"

#include "runtime/simulated_team.h"
#include "runtime/team_runtime.h"

#include "slam/angle.h"
#include "slam/prior_map_file.h"
#include "slam/trajectory_metrics.h"
#include "links/link.h"
#include "maps/line_map_format.h"
#include "protocol/layout_loader.h"
#include "sim/world.h"

#include <QDateTime>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFile>
#include <QJsonArray>
#include <QSet>
#include <QTemporaryDir>
#include <QTimer>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <set>
#include <sys/resource.h>

namespace cairn::runtime {

namespace {

constexpr double kPi = 3.14159265358979323846;
// The firmware laser's defaults (firmware/core/modules/mod_laser.c): 180°, 0.5°, 20 m.
constexpr double kLaserFov = kPi;
constexpr double kLaserStep = 0.5 * kPi / 180.0;
constexpr double kLaserRange = 20.0;
constexpr double kVisibilityPeriod = 0.5;  // [s] of truth between the scans cast to find the walls seen
// The firmware range_bearing module's default reach (mod_range_bearing.c), and how often a
// landmark must be in it along a true path to count as seen (the filter's validation count).
constexpr double kLandmarkRange = 8.0;
constexpr int kLandmarkSightings = 4;

double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + double(t.tv_nsec) * 1e-9;
}

double childrenCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + double(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

struct TruthSample {
  double time = 0.0;  ///< seconds since the runtime's origin
  Eigen::Vector3d pose;
};

/// cairn-robot --truth lines: WALL_S DEVICE_S X Y THETA.
std::vector<TruthSample> readTruth(const QString &path, double origin, QString *error) {
  std::vector<TruthSample> samples;
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly | QIODevice::Text)) {
    *error = QStringLiteral("cannot read the ground truth %1: %2").arg(path, file.errorString());
    return samples;
  }
  while (!file.atEnd()) {
    const QList<QByteArray> parts = file.readLine().simplified().split(' ');
    if (parts.size() != 5) continue;  // a line cut short by the robot's end
    bool ok[4];
    const double wall = parts[0].toDouble(&ok[0]);
    const Eigen::Vector3d pose(parts[2].toDouble(&ok[1]), parts[3].toDouble(&ok[2]), parts[4].toDouble(&ok[3]));
    if (ok[0] && ok[1] && ok[2] && ok[3]) samples.push_back({wall - origin, pose});
  }
  return samples;
}

/// The true pose at `t`, linearly between the samples around it; none outside them.
std::optional<Eigen::Vector3d> truthAt(const std::vector<TruthSample> &truth, double t) {
  const auto it = std::lower_bound(truth.begin(), truth.end(), t, [](const TruthSample &s, double v) { return s.time < v; });
  if (it == truth.end() || it == truth.begin()) return std::nullopt;
  const TruthSample &b = *it, &a = *(it - 1);
  if (b.time - a.time > 1.0) return std::nullopt;  // a gap: the robot stalled or the file is damaged
  const double u = (t - a.time) / std::max(b.time - a.time, 1e-9);
  const Eigen::Vector3d p = a.pose + u * (b.pose - a.pose);
  return Eigen::Vector3d(p.x(), p.y(), slam::normaliseAngle(a.pose.z() + u * slam::normaliseAngle(b.pose.z() - a.pose.z())));
}

slam::TrajectoryErrors errorsOf(const std::vector<TimedPose> &track, const std::vector<TruthSample> &truth) {
  std::vector<slam::PoseSample> samples;
  for (const TimedPose &p : track)
    if (const auto t = truthAt(truth, p.time)) samples.push_back({p.time, p.pose, *t, p.covariance});
  return slam::evaluateTrajectory(samples, 1.0);
}

struct Wall {
  Eigen::Vector2d a, b;
  double length() const { return (b - a).norm(); }
  Eigen::Vector2d direction() const { return (b - a) / std::max(length(), 1e-12); }
  double distance(const Eigen::Vector2d &p) const {  // to the infinite line
    const Eigen::Vector2d d = direction();
    return std::abs(d.x() * (p.y() - a.y()) - d.y() * (p.x() - a.x()));
  }
  double segmentDistance(const Eigen::Vector2d &p) const {
    const double u = std::clamp((p - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-12), 0.0, 1.0);
    return (a + u * (b - a) - p).norm();
  }
  double along(const Eigen::Vector2d &p) const { return (p - a).dot(direction()); }
};

/// Direction difference of two undirected lines, in [0, π/2].
double lineAngle(const Eigen::Vector2d &d1, const Eigen::Vector2d &d2) {
  const double a = std::abs(slam::normaliseAngle(std::atan2(d1.y(), d1.x()) - std::atan2(d2.y(), d2.x())));
  return std::min(a, kPi - a);
}

MapRunFigures evaluateMap(const slam::SlamSnapshot &snapshot, const std::vector<Wall> &walls, const sim::World &world,
                          const std::map<int, std::vector<TruthSample>> &truth, const ScenarioRunOptions &o) {
  MapRunFigures m;
  m.lines = int(snapshot.lines.size());
  struct Along {
    std::size_t wall;
    double u0, u1;  ///< the map line's extent along the wall
    double cost;
  };
  std::vector<std::vector<Along>> alongOf(snapshot.lines.size());
  double sumD2 = 0.0, sumA2 = 0.0;
  for (std::size_t i = 0; i < snapshot.lines.size(); ++i) {
    const auto &line = snapshot.lines[i];
    const slam::LineSegment s = line.segment.projectedOnto(line.params(0), line.params(1));
    if (s.length() < 1e-6) continue;
    const Eigen::Vector2d dir = (s.b - s.a).normalized();
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const Wall &wall = walls[w];
      const double da = wall.distance(s.a), db = wall.distance(s.b);
      const double angle = lineAngle(dir, wall.direction());
      if (std::max(da, db) > o.matchDistance || angle > o.matchAngleDeg * kPi / 180.0) continue;
      const double u0 = std::min(wall.along(s.a), wall.along(s.b)), u1 = std::max(wall.along(s.a), wall.along(s.b));
      const double overlap = std::min(u1, wall.length()) - std::max(u0, 0.0);
      if (overlap < 0.1) continue;
      alongOf[i].push_back({w, u0, u1, (da + db) / 2.0});
    }
    if (alongOf[i].empty()) {
      ++m.spuriousLines;
      continue;
    }
    ++m.matchedLines;
    const Along &best = *std::min_element(alongOf[i].begin(), alongOf[i].end(), [](const Along &x, const Along &y) { return x.cost < y.cost; });
    const Wall &wall = walls[best.wall];
    sumD2 += (std::pow(wall.distance(s.a), 2) + std::pow(wall.distance(s.b), 2)) / 2.0;
    sumA2 += std::pow(lineAngle(dir, wall.direction()) * 180.0 / kPi, 2);
  }
  if (m.matchedLines) {
    m.lineRmse = std::sqrt(sumD2 / m.matchedLines);
    m.angleRmseDeg = std::sqrt(sumA2 / m.matchedLines);
  }

  // Duplicates: two map lines on one true wall whose extents along it overlap (> 20 cm).
  std::set<std::pair<std::size_t, std::size_t>> duplicatePairs;
  std::vector<bool> mapped(walls.size(), false);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    std::vector<std::pair<std::size_t, Along>> on;
    double covered = 0.0;
    for (std::size_t i = 0; i < alongOf.size(); ++i)
      for (const Along &a : alongOf[i])
        if (a.wall == w) {
          on.push_back({i, a});
          covered = std::max(covered, std::min(a.u1, walls[w].length()) - std::max(a.u0, 0.0));
        }
    mapped[w] = covered >= std::min(0.3 * walls[w].length(), 1.0);
    for (std::size_t x = 0; x < on.size(); ++x)
      for (std::size_t y = x + 1; y < on.size(); ++y) {
        const double lo = std::max({on[x].second.u0, on[y].second.u0, 0.0});
        const double hi = std::min({on[x].second.u1, on[y].second.u1, walls[w].length()});
        if (hi - lo > 0.2) duplicatePairs.insert({on[x].first, on[y].first});
      }
  }
  m.duplicates = int(duplicatePairs.size());
  for (const auto &[a, b] : duplicatePairs) m.duplicatePairs.push_back({snapshot.lines[a].id, snapshot.lines[b].id});

  // Walls seen: the laser cast from the true poses; a beam hitting within 2 cm of a wall counts for it.
  std::vector<bool> seen(walls.size(), false);
  std::vector<int> hits(walls.size());
  for (const auto &[id, samples] : truth) {
    double next = -1e9;
    for (const TruthSample &t : samples) {
      if (t.time < next) continue;
      next = t.time + kVisibilityPeriod;
      std::fill(hits.begin(), hits.end(), 0);
      for (double b = -kLaserFov / 2; b <= kLaserFov / 2 + 1e-9; b += kLaserStep) {
        const double angle = t.pose.z() + b;
        const double r = world.castRay(t.pose.x(), t.pose.y(), angle, kLaserRange);
        if (r <= 0.0) continue;
        const Eigen::Vector2d p(t.pose.x() + r * std::cos(angle), t.pose.y() + r * std::sin(angle));
        for (std::size_t w = 0; w < walls.size(); ++w)
          if (walls[w].segmentDistance(p) < 0.02) ++hits[w];
      }
      for (std::size_t w = 0; w < walls.size(); ++w)
        if (hits[w] >= o.minBeamsSeen) seen[w] = true;
    }
  }
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (walls[w].length() < o.minWallLength) continue;
    ++m.walls;
    if (!seen[w]) continue;
    ++m.wallsSeen;
    if (mapped[w])
      ++m.wallsMapped;
    else
      ++m.missedWalls;
  }
  return m;
}

QJsonValue number(double v) { return std::isfinite(v) ? QJsonValue(v) : QJsonValue(); }

QJsonArray trajectoryJson(const std::vector<TimedPose> &track) {
  QJsonArray a;
  for (const TimedPose &p : track)
    a.append(QJsonArray{std::round(p.time * 1000) / 1000, std::round(p.pose.x() * 1e4) / 1e4, std::round(p.pose.y() * 1e4) / 1e4,
                        std::round(p.pose.z() * 1e4) / 1e4});
  return a;
}

bool carriesLandmarkReader(const ScenarioRobot &r) { return r.sensors.isEmpty() || r.sensors.contains(QStringLiteral("landmarks")); }

LandmarkRunFigures evaluateLandmarks(const slam::SlamSnapshot &snapshot, const Scenario &scenario, const sim::World &world,
                                     const std::map<int, std::vector<TruthSample>> &truth, const ScenarioRunOptions &o) {
  LandmarkRunFigures f;
  f.landmarks = int(scenario.landmarks.size());
  f.points = int(snapshot.points.size());
  // Seen: in reach of a reader along the true paths, without a wall in between.
  for (const Scenario::Landmark &l : scenario.landmarks) {
    int sightings = 0;
    for (const ScenarioRobot &r : scenario.robots) {
      const auto t = truth.find(r.id);
      if (!carriesLandmarkReader(r) || t == truth.end()) continue;
      double next = -1e9;
      for (const TruthSample &s : t->second) {
        if (s.time < next) continue;
        next = s.time + kVisibilityPeriod;
        const double dx = l.x - s.pose.x(), dy = l.y - s.pose.y(), d = std::hypot(dx, dy);
        if (d > kLandmarkRange) continue;
        const double wall = world.castRay(s.pose.x(), s.pose.y(), std::atan2(dy, dx), d);
        if (wall < 0.0 || wall >= d - 0.05) ++sightings;
      }
    }
    if (sightings >= kLandmarkSightings) ++f.seen;
  }
  // Pair every map point with a true landmark: by signature, else the nearest one close enough.
  std::map<int, std::vector<const slam::SlamSnapshot::Point *>> onLandmark;
  for (const auto &p : snapshot.points) {
    const Scenario::Landmark *match = nullptr;
    for (const Scenario::Landmark &l : scenario.landmarks)
      if (p.signature >= 0 && l.id == p.signature) match = &l;
    if (!match) {
      double best = o.landmarkMatchDistance;
      for (const Scenario::Landmark &l : scenario.landmarks)
        if (const double d = (p.position - Eigen::Vector2d(l.x, l.y)).norm(); d <= best) {
          best = d;
          match = &l;
        }
    }
    if (match)
      onLandmark[match->id].push_back(&p);
    else
      ++f.spurious;
  }
  double sum2 = 0.0;
  for (const Scenario::Landmark &l : scenario.landmarks) {
    const auto it = onLandmark.find(l.id);
    if (it == onLandmark.end()) continue;
    const Eigen::Vector2d truthXy(l.x, l.y);
    const auto *nearest = *std::min_element(it->second.begin(), it->second.end(), [&](const auto *a, const auto *b) {
      return (a->position - truthXy).squaredNorm() < (b->position - truthXy).squaredNorm();
    });
    const double e = (nearest->position - truthXy).norm();
    ++f.mapped;
    f.duplicates += int(it->second.size()) - 1;
    sum2 += e * e;
    f.maxError = std::max(f.maxError, e);
    f.pairs.push_back({l.id, truthXy, nearest->position, nearest->observations});
  }
  f.missed = std::max(0, f.seen - f.mapped);
  f.rmse = f.mapped ? std::sqrt(sum2 / f.mapped) : 0.0;
  return f;
}

}  // namespace

ScenarioRunResult runScenario(const ScenarioRunOptions &options) {
  ScenarioRunResult result;
  const Scenario &scenario = options.scenario;
  const double duration = options.duration > 0 ? options.duration : scenario.duration;
  auto fail = [&result](const QString &why) {
    result.ok = false;
    result.error = why;
    return result;
  };

  QTemporaryDir truthDir;
  if (!truthDir.isValid()) return fail(QStringLiteral("cannot make a folder for the ground truth: %1").arg(truthDir.errorString()));
  Coordinator coordinator(builtinRobotLayout());
  TeamRuntimeOptions runtimeOptions;
  runtimeOptions.databaseUri = options.databaseUri;
  runtimeOptions.sessionName = QStringLiteral("run %1 %2").arg(scenario.name, QDateTime::currentDateTime().toString(Qt::ISODate));
  runtimeOptions.sessionSource = QStringLiteral("simulation");
  runtimeOptions.keepTrajectories = true;
  runtimeOptions.poseCorrection = options.poseCorrection;
  TeamRuntime runtime(&coordinator, runtimeOptions);
  runtime.useScenario(scenario);
  if (!options.localizeAgainst.isEmpty()) {
    std::string why;
    auto prior = slam::loadPriorMap(options.localizeAgainst.toStdString(), &why);
    if (!prior) return fail(QStringLiteral("--localize-against: %1").arg(QString::fromStdString(why)));
    result.priorWalls = int(prior->lines().size());
    runtime.setPriorMap(std::move(*prior));
  }
  QSet<int> toured;
  QObject::connect(&runtime, &TeamRuntime::tourSent, [&toured](int robot, int) { toured.insert(robot); });
  std::map<int, std::vector<std::pair<int, double>>> arrivals;  ///< robot → (tour index, time)
  QObject::connect(&runtime, &TeamRuntime::waypointReached,
                   [&arrivals](int robot, int index, double time) { arrivals[robot].push_back({index, time}); });

  const double cpu0 = processCpuSeconds();
  const double children0 = childrenCpuSeconds();
  QElapsedTimer wall;
  wall.start();
  if (const QString error = runtime.start(); !error.isEmpty()) return fail(error);

  SimulatedTeam team;
  team.setTruthDirectory(truthDir.path());
  QEventLoop loop;
  QString failure;
  QObject::connect(&team, &SimulatedTeam::robotFailed, &loop, [&](int, const QString &message) {
    if (failure.isEmpty()) failure = message;
    loop.quit();
  });
  QString error;
  if (!team.start(scenario, &error)) return fail(error);
  QObject linkOwner;
  QList<Link *> links;
  for (int id : team.robotIds()) {
    LinkSettings s;
    s.kind = LinkKind::Serial;
    s.name = QStringLiteral("sim robot %1").arg(id);
    s.serialPort = team.ptyLinkPath(id);
    s.reconnectMinMs = 100;  // the symlink appears once the robot is up
    s.reconnectMaxMs = 1000;
    auto *link = new Link(s, &linkOwner);
    coordinator.addLink(link);
    runtime.attachLink(link);
    links << link;
    link->start();
  }
  QTimer::singleShot(int(options.joinTimeout * 1000), &loop, [&] {
    for (const ScenarioRobot &r : scenario.robots)
      if (!coordinator.robot(uint8_t(r.id))) {
        failure = QStringLiteral("simulated robot %1 was not heard within %2 s").arg(r.id).arg(options.joinTimeout);
        loop.quit();
        return;
      }
  });
  QTimer::singleShot(int(duration * 1000), &loop, &QEventLoop::quit);
  QTimer finishedCheck;
  if (options.stopWhenToursFinished) {
    QObject::connect(&finishedCheck, &QTimer::timeout, &loop, [&] {
      for (const ScenarioRobot &r : scenario.robots)
        if (!r.tour.isEmpty() && !runtime.tourProgress(r.id).finished) return;
      QTimer::singleShot(1000, &loop, &QEventLoop::quit);  // the last reports and snapshot still come in
      finishedCheck.stop();
    });
    finishedCheck.start(250);
  }
  loop.exec();

  qDeleteAll(links);  // links first, so none reads a terminal whose robot is ending
  links.clear();
  team.stop();
  runtime.shutDown();
  result.wallSeconds = wall.elapsed() / 1000.0;
  result.cpuSeconds = processCpuSeconds() - cpu0;
  result.robotCpuSeconds = childrenCpuSeconds() - children0;
  if (!failure.isEmpty()) return fail(failure);

  const TeamRuntimeStatus status = runtime.status();
  result.sessionId = status.sessionId;
  result.database = status.database;
  result.rowsWritten = status.rowsWritten;
  result.rowsRefused = status.rowsRefused;
  result.problems = status.problems;
  result.lastProblem = status.lastProblem;
  result.scans = runtime.slamCounters().scans;
  result.odometryReports = runtime.slamCounters().odometryReports;
  result.priorMatched = runtime.slamCounters().priorMatched;
  result.priorUnmatched = runtime.slamCounters().priorUnmatched;
  if (!runtime.latestSnapshot()) return fail(QStringLiteral("SLAM produced no map: no robot reported its dead reckoning"));
  const slam::SlamSnapshot &snapshot = *runtime.latestSnapshot();
  if (snapshot.statistics.observeCalls > 0)
    result.updateMicrosMean = snapshot.statistics.observeSeconds / double(snapshot.statistics.observeCalls) * 1e6;

  std::map<int, std::vector<TruthSample>> truth;
  QJsonObject robotsJson;
  for (const ScenarioRobot &r : scenario.robots) {
    auto &t = truth[r.id];
    t = readTruth(team.truthPath(r.id).isEmpty() ? truthDir.filePath(QStringLiteral("robot-%1.truth").arg(r.id)) : team.truthPath(r.id),
                  runtime.timeOrigin(), &error);
    if (!error.isEmpty()) return fail(error);
    RobotRunFigures f;
    for (std::size_t k = 1; k < t.size(); ++k) f.distance += (t[k].pose.head<2>() - t[k - 1].pose.head<2>()).norm();
    const auto slamIt = runtime.slamTrajectories().find(r.id);
    const auto drIt = runtime.deadReckoningTrajectories().find(r.id);
    if (slamIt != runtime.slamTrajectories().end()) {
      const slam::TrajectoryErrors e = errorsOf(slamIt->second, t);
      f.ateRmse = e.ateAligned;
      f.ateRmseUnaligned = e.ateUnaligned;
      f.rpe = e.rpe;
      f.neesMean = e.neesMean;
      f.samples = e.samples;
    }
    if (drIt != runtime.deadReckoningTrajectories().end()) {
      const slam::TrajectoryErrors e = errorsOf(drIt->second, t);
      f.deadReckoningAteRmse = e.ateAligned;
      f.deadReckoningAteUnaligned = e.ateUnaligned;
    }
    f.tourSent = toured.contains(r.id);
    const TourProgress progress = runtime.tourProgress(r.id);
    f.waypoints = int(r.tour.size());
    f.waypointsReached = progress.reached;
    f.tourFinished = progress.finished;
    f.uploads = progress.uploads;
    QJsonArray arrivalsJson;
    for (const auto &[index, time] : arrivals[r.id]) {
      if (index < 0 || index >= r.tour.size()) continue;
      // The true pose when the robot said it was there; the nearest sample across a gap.
      std::optional<Eigen::Vector3d> p = truthAt(t, time);
      if (!p && !t.empty())
        p = std::min_element(t.begin(), t.end(), [time](const TruthSample &a, const TruthSample &b) {
              return std::abs(a.time - time) < std::abs(b.time - time);
            })->pose;
      if (!p) continue;
      const double e = (p->head<2>() - Eigen::Vector2d(r.tour[index].x, r.tour[index].y)).norm();
      f.waypointErrors.push_back(e);
      f.waypointErrorMax = std::max(f.waypointErrorMax, e);
      f.waypointErrorMean += e;
      arrivalsJson.append(QJsonObject{{"index", index}, {"time_s", std::round(time * 1000) / 1000}, {"error_m", std::round(e * 1e4) / 1e4}});
    }
    if (!f.waypointErrors.empty()) f.waypointErrorMean /= double(f.waypointErrors.size());
    f.finalGoalDistance = r.tour.isEmpty() || t.empty()
                              ? std::nan("")
                              : (t.back().pose.head<2>() - Eigen::Vector2d(r.tour.back().x, r.tour.back().y)).norm();
    if (f.samples == 0) return fail(QStringLiteral("robot %1: no SLAM pose could be matched with its ground truth").arg(r.id));
    result.robots[r.id] = f;
    QJsonObject rj{{"ate_rmse", number(f.ateRmse)},
                   {"ate_rmse_unaligned", number(f.ateRmseUnaligned)},
                   {"rpe", number(f.rpe)},
                   {"dead_reckoning_ate_rmse", number(f.deadReckoningAteRmse)},
                   {"dead_reckoning_ate_rmse_unaligned", number(f.deadReckoningAteUnaligned)},
                   {"nees_mean", number(f.neesMean)},
                   {"distance_m", number(f.distance)},
                   {"samples", f.samples},
                   {"tour_sent", f.tourSent},
                   {"waypoints", f.waypoints},
                   {"waypoints_reached", f.waypointsReached},
                   {"tour_finished", f.tourFinished},
                   {"waypoint_uploads", f.uploads},
                   {"waypoint_error_mean", number(f.waypointErrorMean)},
                   {"waypoint_error_max", number(f.waypointErrorMax)},
                   {"final_goal_distance_m", number(f.finalGoalDistance)},
                   {"arrivals", arrivalsJson}};
    rj.insert("trajectory", options.withTrajectories && slamIt != runtime.slamTrajectories().end() ? trajectoryJson(slamIt->second) : QJsonArray());
    robotsJson.insert(QString::number(r.id), rj);
  }

  QJsonObject mapJson;
  if (!scenario.wallsPath.isEmpty()) {
    const auto lineMap = maps::readLineMapFile(scenario.wallsPath.toStdString());
    if (!lineMap) return fail(QString::fromStdString(lineMap.error()));
    const auto world = sim::World::load(scenario.worldPath.toStdString());
    if (!world) return fail(QString::fromStdString(world.error()));
    const Eigen::Vector2d shift(lineMap->cornerFrameOffset().x, lineMap->cornerFrameOffset().y);
    std::vector<Wall> walls;
    for (const auto &s : lineMap->segments())
      walls.push_back({Eigen::Vector2d(s.start.x, s.start.y) + shift, Eigen::Vector2d(s.end.x, s.end.y) + shift});
    result.map = evaluateMap(snapshot, walls, world.value(), truth, options);
    const MapRunFigures &m = result.map;
    QJsonArray pairs, features;
    for (const auto &[a, b] : m.duplicatePairs) pairs.append(QJsonArray{a, b});
    // The final map's lines: id, ρ, α, end points, observations (for plots next to the walls).
    auto r4 = [](double v) { return std::round(v * 1e4) / 1e4; };
    for (const auto &l : snapshot.lines)
      features.append(QJsonArray{l.id, r4(l.params(0)), r4(l.params(1)), r4(l.segment.a.x()), r4(l.segment.a.y()), r4(l.segment.b.x()),
                                 r4(l.segment.b.y()), l.observations});
    mapJson = QJsonObject{{"walls_file", scenario.wallsPath},
                          {"duplicate_pairs", pairs},
                          {"line_features", features},
                          {"lines", m.lines},
                          {"matched_lines", m.matchedLines},
                          {"spurious_lines", m.spuriousLines},
                          {"duplicates", m.duplicates},
                          {"walls", m.walls},
                          {"walls_seen", m.wallsSeen},
                          {"walls_mapped", m.wallsMapped},
                          {"missed_walls", m.missedWalls},
                          {"line_rmse", number(m.lineRmse)},
                          {"angle_rmse_deg", number(m.angleRmseDeg)},
                          {"match_distance_m", options.matchDistance},
                          {"match_angle_deg", options.matchAngleDeg}};
  } else {
    result.map.lines = int(snapshot.lines.size());
    mapJson = QJsonObject{{"lines", result.map.lines}, {"walls_file", QJsonValue()}};
  }

  QJsonObject landmarksJson{{"file", QJsonValue()}, {"points", int(snapshot.points.size())}};
  if (!scenario.landmarks.isEmpty()) {
    const auto world = sim::World::load(scenario.worldPath.toStdString());
    if (!world) return fail(QString::fromStdString(world.error()));
    result.landmarks = evaluateLandmarks(snapshot, scenario, world.value(), truth, options);
    const LandmarkRunFigures &l = result.landmarks;
    auto r4 = [](double v) { return std::round(v * 1e4) / 1e4; };
    QJsonArray pairs;  // id, true x, y, mapped x, y, error, observations
    for (const auto &p : l.pairs)
      pairs.append(QJsonArray{p.id, r4(p.truth.x()), r4(p.truth.y()), r4(p.mapped.x()), r4(p.mapped.y()),
                              r4((p.mapped - p.truth).norm()), p.observations});
    landmarksJson = QJsonObject{{"file", scenario.landmarksPath},
                                {"landmarks", l.landmarks},
                                {"seen", l.seen},
                                {"points", l.points},
                                {"mapped", l.mapped},
                                {"missed", l.missed},
                                {"spurious", l.spurious},
                                {"duplicates", l.duplicates},
                                {"rmse", number(l.rmse)},
                                {"max_error_m", number(l.maxError)},
                                {"match_distance_m", options.landmarkMatchDistance},
                                {"pairs", pairs}};
  }

  QJsonObject rejected;
  for (const auto &[reason, count] : snapshot.statistics.rejected) rejected.insert(QString::fromStdString(reason), qint64(count));
  result.json = QJsonObject{
      {"scenario", scenario.name},
      {"scenario_file", scenario.path},
      {"duration_s", duration},
      {"pose_correction", options.poseCorrection},
      {"mode", options.localizeAgainst.isEmpty() ? QStringLiteral("slam") : QStringLiteral("localization")},
      {"prior_map", options.localizeAgainst.isEmpty()
                        ? QJsonValue()
                        : QJsonValue(QJsonObject{{"file", options.localizeAgainst}, {"walls", result.priorWalls},
                                                 {"lines_matched", qint64(result.priorMatched)},
                                                 {"lines_unmatched", qint64(result.priorUnmatched)}})},
      {"robots", robotsJson},
      {"map", mapJson},
      {"landmarks", landmarksJson},
      {"features", QJsonObject{{"lines", int(snapshot.lines.size())}, {"points", int(snapshot.points.size())},
                               {"planes", int(snapshot.planes.size())}, {"tentative", snapshot.tentativeFeatures},
                               {"duplicates", result.map.duplicates}}},
      {"timing", QJsonObject{{"wall_s", result.wallSeconds}, {"cpu_s", result.cpuSeconds}, {"robot_cpu_s", result.robotCpuSeconds},
                             {"update_us_mean", number(result.updateMicrosMean)},
                             {"slam_observe_cpu_s", snapshot.statistics.observeSeconds}}},
      {"recorder", QJsonObject{{"database", result.database}, {"session", result.sessionId}, {"rows_written", qint64(result.rowsWritten)},
                               {"rows_refused", qint64(result.rowsRefused)}}},
      {"diagnostics", QJsonObject{{"scans", qint64(result.scans)}, {"odometry_reports", qint64(result.odometryReports)},
                                  {"landmark_reports", qint64(runtime.slamCounters().landmarkReports)},
                                  {"landmark_sightings", qint64(runtime.slamCounters().landmarkSightings)},
                                  {"problems", result.problems}, {"last_problem", result.lastProblem},
                                  {"recoveries", qint64(snapshot.statistics.recoveries)},
                                  {"consistency_failures", qint64(snapshot.statistics.consistencyFailures)},
                                  {"duplicates_merged", qint64(snapshot.statistics.duplicatesMerged)},
                                  {"rejected", rejected}}}};
  result.ok = true;
  return result;
}

}  // namespace cairn::runtime
