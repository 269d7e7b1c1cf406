#include "team/coordinator.h"  // first: it declares the meta-types slam_worker.h uses

#include "runtime/scenario_run.h"

#include "runtime/simulated_team.h"
#include "runtime/stepped_clock.h"
#include "runtime/team_runtime.h"

#include "common/run_clock.h"
#include "eval/grid_truth.h"
#include "eval/landmark_error.h"
#include "eval/map_error.h"
#include "eval/trajectory_error.h"
#include "runtime/prior_map_file.h"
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

#include <cmath>
#include <ctime>
#include <sys/resource.h>

namespace cairn::runtime {

namespace {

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

using eval::TruthSample;
using Truth = std::map<int, std::vector<TruthSample>>;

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

bool carriesLandmarkReader(const ScenarioRobot &r) {
  return r.sensors.isEmpty() || r.sensors.contains(QStringLiteral("landmarks"));
}

eval::RayCast rayCastOf(const sim::World &world) {
  return [&world](double x, double y, double angle, double range) { return world.castRay(x, y, angle, range); };
}

/// What the runtime said while the team drove: tours sent and waypoints reached.
struct TourLog {
  QSet<int> toured;
  std::map<int, std::vector<std::pair<int, double>>> arrivals;  ///< robot → (tour index, time)
};

/// The simulated team on serial links for `duration` seconds of the run clock (real or
/// stepped); a failure's text, or empty.
QString driveTeam(const ScenarioRunOptions &options, double duration, Coordinator &coordinator, TeamRuntime &runtime,
                  SimulatedTeam &team, SteppedClock *clock) {
  const Scenario &scenario = options.scenario;
  QEventLoop loop;
  QString failure;
  QObject::connect(&team, &SimulatedTeam::robotFailed, &loop, [&](int, const QString &message) {
    if (failure.isEmpty()) failure = message;
    loop.quit();
  });
  QString error;
  if (clock) team.setClockFile(clock->path());
  if (!team.start(scenario, &error)) return error;
  QObject linkOwner;
  QList<Link *> links;
  // A stepped clock starts once every link is open, so no robot's first seconds go unheard.
  bool clockStarted = false;
  auto startClockWhenConnected = [&] {
    if (!clock || clockStarted) return;
    for (const Link *l : links)
      if (l->state() != LinkState::Up) return;
    clock->setBeforeAdvance([&links] {
      for (Link *l : links) l->drainNow();
    });
    clock->start(int(links.size()));
    clockStarted = true;
  };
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
    QObject::connect(link, &Link::stateChanged, &loop, startClockWhenConnected);
    QObject::connect(link, &Link::stateChanged, &loop, [link](LinkState state, const QString &reason) {
      if (state == LinkState::Lost) qWarning("%s lost: %s", qPrintable(link->settings().name), qPrintable(reason));
    });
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
  // The run's time, real or stepped: runClockMs() is what every report was stamped with.
  auto runSeconds = [&runtime] { return double(runClockMs()) / 1000.0 - runtime.timeOrigin(); };
  double endAt = duration;
  QTimer clockCheck;
  QObject::connect(&clockCheck, &QTimer::timeout, &loop, [&] {
    if (options.stopWhenToursFinished && endAt >= duration) {
      bool finished = true;
      for (const ScenarioRobot &r : scenario.robots)
        if (!r.tour.isEmpty() && !runtime.tourProgress(r.id).finished) finished = false;
      if (finished) endAt = std::min(duration, runSeconds() + 1.0);  // the last reports and snapshot still come in
    }
    if (runSeconds() >= endAt) loop.quit();
  });
  clockCheck.start(20);
  loop.exec();

  qDeleteAll(links);  // links first, so none reads a terminal whose robot is ending
  links.clear();
  team.stop();
  if (clock) clock->stop();
  runtime.shutDown();
  return failure;
}

/// Tour progress and the true error at every waypoint the robot reported reaching.
void tourFigures(const ScenarioRobot &r, const std::vector<TruthSample> &t, const TeamRuntime &runtime, const TourLog &log,
                 eval::RobotFigures &f) {
  f.tourSent = log.toured.contains(r.id);
  const TourProgress progress = runtime.tourProgress(r.id);
  f.waypoints = int(r.tour.size());
  f.waypointsReached = progress.reached;
  f.tourFinished = progress.finished;
  f.uploads = progress.uploads;
  if (const auto it = log.arrivals.find(r.id); it != log.arrivals.end())
    for (const auto &[index, time] : it->second) {
      if (index < 0 || index >= r.tour.size()) continue;
      // The true pose when the robot said it was there; the nearest sample across a gap.
      const std::optional<Eigen::Vector3d> p = eval::nearestTruth(t, time);
      if (!p) continue;
      const double e = (p->head<2>() - Eigen::Vector2d(r.tour[index].x, r.tour[index].y)).norm();
      f.waypointErrors.push_back(e);
      f.waypointErrorMax = std::max(f.waypointErrorMax, e);
      f.waypointErrorMean += e;
      f.arrivals.push_back({index, time, e});
    }
  if (!f.waypointErrors.empty()) f.waypointErrorMean /= double(f.waypointErrors.size());
  f.finalGoalDistance = r.tour.isEmpty() || t.empty()
                            ? std::nan("")
                            : (t.back().pose.head<2>() - Eigen::Vector2d(r.tour.back().x, r.tour.back().y)).norm();
}

eval::RobotFigures robotFigures(const ScenarioRobot &r, const std::vector<TruthSample> &t, const TeamRuntime &runtime,
                                const TourLog &log, bool withTrajectories) {
  eval::RobotFigures f;
  f.distance = eval::distanceDriven(t);
  const auto slamIt = runtime.slamTrajectories().find(r.id);
  const auto drIt = runtime.deadReckoningTrajectories().find(r.id);
  if (slamIt != runtime.slamTrajectories().end()) {
    const eval::TrajectoryErrors e = eval::errorsOf(slamIt->second, t);
    eval::setSlamErrors(f, e);
    if (withTrajectories)
      for (const TimedPose &p : slamIt->second) f.trajectory.push_back({p.time, p.pose.x(), p.pose.y(), p.pose.z()});
  }
  if (drIt != runtime.deadReckoningTrajectories().end()) {
    const eval::TrajectoryErrors e = eval::errorsOf(drIt->second, t);
    f.deadReckoningAteRmse = e.ateAligned;
    f.deadReckoningAteUnaligned = e.ateUnaligned;
  }
  tourFigures(r, t, runtime, log, f);
  f.motion = motionSourceName(runtime.fusedRobot(r.id) ? runtime.motionSource() : MotionSource::Wheels);
  if (const PoseFusionFeed *fusion = runtime.poseFusion(); fusion && runtime.fusedRobot(r.id)) {
    const PoseFusionFeedCounters c = fusion->counters(r.id);
    f.motionCounters = {
        {"fusion_steps", c.steps},
        {"compass_applied", c.compassApplied},
        {"compass_refused", c.compassRefused},
        {"compass_refused_field", c.compassFieldRefused},
        {"compass_refused_gate", c.compassGateRefused},
        {"imu_reports", c.imuReports},
        {"out_of_order", c.outOfOrder},
        {"vision_applied", c.visionApplied},
        {"vision_refused", c.visionRefused},
        {"vision_refused_before_start", c.visionBeforeStart},
        {"vision_refused_too_old", c.visionTooOld},
        {"vision_refused_in_future", c.visionInFuture},
        {"compass_lockouts_ended", fusion->filter(r.id) ? long(fusion->filter(r.id)->counters().compassRecoveries) : 0L}};
    if (std::isfinite(c.visionLatency)) f.motionCounters["vision_latency_ms"] = std::lround(c.visionLatency * 1000.0);
  }
  return f;
}

/// The line map against the scenario's true walls; an error's text, or empty.
QString evaluateWalls(const ScenarioRunOptions &o, const slam::SlamSnapshot &snapshot, const Truth &truth,
                      eval::MapFigures &map) {
  const Scenario &scenario = o.scenario;
  if (scenario.wallsPath.isEmpty()) {
    map.lines = int(snapshot.lines.size());
    return {};
  }
  const auto lineMap = maps::readLineMapFile(scenario.wallsPath.toStdString());
  if (!lineMap) return QString::fromStdString(lineMap.error());
  const auto world = sim::World::load(scenario.worldPath.toStdString());
  if (!world) return QString::fromStdString(world.error());
  const Eigen::Vector2d shift(lineMap->cornerFrameOffset().x, lineMap->cornerFrameOffset().y);
  std::vector<eval::Wall> walls;
  for (const auto &s : lineMap->segments())
    walls.push_back({Eigen::Vector2d(s.start.x, s.start.y) + shift, Eigen::Vector2d(s.end.x, s.end.y) + shift});
  const std::vector<bool> seen = eval::wallsSeen(walls, truth, rayCastOf(world.value()), o.minBeamsSeen);
  map = eval::evaluateMap(snapshot, walls, seen, {o.matchDistance, o.matchAngleDeg, o.minWallLength, o.minBeamsSeen});
  map.wallsFile = scenario.wallsPath.toStdString();
  return {};
}

/// The online grid against the world's true grid at the same cells; an error's text, or empty.
QString evaluateGrid(const ScenarioRunOptions &o, const TeamRuntime &runtime, std::optional<eval::GridFigures> &figures) {
  const WallSegments walls = wallsOfLineMapFile(o.scenario.wallsPath);
  if (walls.empty()) return {};  // no true walls: nothing to judge against
  const TeamGrid &grid = *runtime.grid();
  std::vector<Eigen::Vector2d> starts;
  for (const ScenarioRobot &r : o.scenario.robots) starts.emplace_back(r.x, r.y);
  const TeamGridOptions &g = grid.options();
  const maps::OccupancyGrid truth = eval::trueGridOfWalls(walls, starts, g.resolution, g.min, g.max);
  const auto agreement = maps::compareGrids(grid.occupancy(), truth);
  if (!agreement) return QStringLiteral("grid: %1").arg(QString::fromStdString(agreement.error()));
  eval::GridFigures f;
  f.resolution = g.resolution;
  f.referenceCells = agreement->referenceCells;
  f.seen = agreement->seen;
  f.agreeing = agreement->agreeing;
  f.referenceOccupied = agreement->referenceOccupied;
  f.occupiedFound = agreement->occupiedFound;
  const TeamGridCounters &c = grid.counters();
  f.scans = c.laserScans + c.ultrasonicReports + c.infraredReports;
  f.jumps = c.jumps;
  f.scansReinserted = c.scansReinserted;
  figures = f;
  return {};
}

/// The point features against the scenario's landmarks; an error's text, or empty.
QString evaluateScenarioLandmarks(const ScenarioRunOptions &o, const slam::SlamSnapshot &snapshot, const Truth &truth,
                                  eval::LandmarkFigures &figures) {
  const Scenario &scenario = o.scenario;
  figures.points = int(snapshot.points.size());
  if (scenario.landmarks.isEmpty()) return {};
  const auto world = sim::World::load(scenario.worldPath.toStdString());
  if (!world) return QString::fromStdString(world.error());
  std::vector<eval::TrueLandmark> landmarks;
  for (const Scenario::Landmark &l : scenario.landmarks) landmarks.push_back({l.id, l.x, l.y});
  Truth readers;
  for (const ScenarioRobot &r : scenario.robots)
    if (const auto t = truth.find(r.id); carriesLandmarkReader(r) && t != truth.end()) readers[r.id] = t->second;
  figures = eval::evaluateLandmarks(snapshot, landmarks, readers, rayCastOf(world.value()), o.landmarkMatchDistance);
  figures.file = scenario.landmarksPath.toStdString();
  return {};
}

/// Features, diagnostics and the SLAM part of the timing, from the final snapshot.
void snapshotFigures(const slam::SlamSnapshot &snapshot, const TeamRuntime &runtime, eval::RunReport &report) {
  const auto &stats = snapshot.statistics;
  if (stats.observeCalls > 0) report.updateMicrosMean = stats.observeSeconds / double(stats.observeCalls) * 1e6;
  if (report.processTimes) report.processTimes->observeCpuSeconds = stats.observeSeconds;
  report.features = {int(snapshot.lines.size()), int(snapshot.planes.size()), int(snapshot.points.size()), report.map.duplicates,
                     snapshot.tentativeFeatures};
  const SlamWorkerCounters &c = runtime.slamCounters();
  report.totals = {{"scans", c.scans},
                   {"odometry_reports", c.odometryReports},
                   {"landmark_reports", c.landmarkReports},
                   {"landmark_sightings", c.landmarkSightings},
                   {"placed_at_acquisition", c.placedAtAcquisition},
                   {"placed_at_arrival", c.placedAtArrival},
                   {"duplicates_merged", stats.duplicatesMerged}};
  report.recoveries = stats.recoveries;
  report.consistencyFailures = stats.consistencyFailures;
  report.rejected = stats.rejected;
}

/// The run's settings and recorder: the report's top-level keys beside the figures.
QJsonObject runContext(const ScenarioRunOptions &options, double duration, const ScenarioRunResult &result) {
  const bool localization = !options.localizeAgainst.isEmpty();
  QJsonValue clock = QStringLiteral("real time");
  if (options.speed && result.clock) {
    const SteppedClockFigures &c = *result.clock;
    clock = QJsonObject{{"speed", *options.speed > 0 ? QJsonValue(*options.speed) : QJsonValue(QStringLiteral("max"))},
                        {"simulated_s", c.simulatedSeconds},
                        {"wall_s", c.wallSeconds},
                        {"achieved_speed", c.wallSeconds > 0 ? c.simulatedSeconds / c.wallSeconds : 0.0},
                        {"advances", qint64(c.advances)},
                        {"slam_waits", qint64(c.slamWaits)}};
  }
  return QJsonObject{
      {"scenario", options.scenario.name},
      {"clock", clock},
      {"scenario_file", options.scenario.path},
      {"duration_s", duration},
      {"pose_correction", options.poseCorrection},
      {"timing_source", QJsonObject{{"reports", QLatin1String(options.timing == ReportTiming::Device ? "device" : "arrival")},
                                    {"robots", result.deviceClocks}}},
      {"mode", localization ? QStringLiteral("localization") : QStringLiteral("slam")},
      {"prior_map", !localization ? QJsonValue()
                                  : QJsonValue(QJsonObject{{"file", options.localizeAgainst},
                                                           {"walls", result.priorWalls},
                                                           {"lines_matched", qint64(result.priorMatched)},
                                                           {"lines_unmatched", qint64(result.priorUnmatched)}})},
      {"recorder", QJsonObject{{"database", result.database},
                               {"session", result.sessionId},
                               {"rows_written", qint64(result.rowsWritten)},
                               {"rows_refused", qint64(result.rowsRefused)},
                               {"rows_lost", qint64(result.rowsLost)},
                               {"estimated_poses", qint64(result.estimatedPoses)},
                               {"pose_fusion_estimates", qint64(result.poseFusionEstimates)},
                               {"map_snapshots", qint64(result.mapSnapshots)},
                               {"estimate_rate_hz", options.estimateRateHz},
                               {"map_interval_s", options.mapSnapshotInterval}}}};
}

/// Every robot's figures against its ground truth (read into `truth`); an error's text, or empty.
QString evaluateRobots(const ScenarioRunOptions &options, const TeamRuntime &runtime, const SimulatedTeam &team,
                       const QTemporaryDir &truthDir, const TourLog &log, Truth &truth, eval::RunReport &report) {
  for (const ScenarioRobot &r : options.scenario.robots) {
    const QString path =
        team.truthPath(r.id).isEmpty() ? truthDir.filePath(QStringLiteral("robot-%1.truth").arg(r.id)) : team.truthPath(r.id);
    QString error;
    truth[r.id] = readTruth(path, runtime.timeOrigin(), &error);
    if (!error.isEmpty()) return error;
    report.robots[r.id] = robotFigures(r, truth[r.id], runtime, log, options.withTrajectories);
    if (report.robots[r.id].samples == 0)
      return QStringLiteral("robot %1: no SLAM pose could be matched with its ground truth").arg(r.id);
  }
  return {};
}

/// The runtime's counts after the run into `result`; an error's text when SLAM produced no map.
QString collectRuntime(const ScenarioRunOptions &options, const TeamRuntime &runtime, ScenarioRunResult &result) {
  const TeamRuntimeStatus status = runtime.status();
  result.sessionId = status.sessionId;
  result.database = status.database;
  result.rowsWritten = status.rowsWritten;
  result.rowsRefused = status.rowsRefused;
  result.rowsLost = status.rowsLost;
  result.estimatedPoses = runtime.slamRecordingCounters().poses;
  result.poseFusionEstimates = runtime.slamRecordingCounters().fusionEstimates;
  result.mapSnapshots = runtime.slamRecordingCounters().mapSnapshots;
  result.report.problems = std::make_pair(status.problems, status.lastProblem.toStdString());
  result.priorMatched = runtime.slamCounters().priorMatched;
  result.priorUnmatched = runtime.slamCounters().priorUnmatched;
  for (const ScenarioRobot &r : options.scenario.robots) {
    QJsonObject c{{"link_latency_ms", r.linkLatencyMs.value_or(0)},
                  {"link_jitter_ms", r.linkJitterMs.value_or(0)},
                  {"clock_drift_ppm", r.clockDriftPpm.value_or(0.0)}};
    if (const DeviceClock *clock = runtime.slamFeed()->deviceClock(r.id)) {
      c.insert("estimated_drift_ppm", clock->clockFast() * 1e6);
      c.insert("estimated_drift_sigma_ppm", clock->driftSigma() * 1e6);
      c.insert("estimated_offset_s", clock->offset());
      c.insert("clock_resets", clock->resets());
    }
    result.deviceClocks.insert(QString::number(r.id), c);
  }
  if (!runtime.latestSnapshot()) return QStringLiteral("SLAM produced no map: no robot reported its dead reckoning");
  snapshotFigures(*runtime.latestSnapshot(), runtime, result.report);
  return {};
}

}  // namespace

ScenarioRunResult runScenario(const ScenarioRunOptions &options) {
  ScenarioRunResult result;
  result.report.source = eval::ReportSource::Scenario;
  const Scenario &scenario = options.scenario;
  const double duration = options.duration > 0 ? options.duration : scenario.duration;
  auto fail = [&result](const QString &why) {
    result.ok = false;
    result.error = why;
    result.report.error = why.toStdString();
    return result;
  };

  QTemporaryDir truthDir;
  if (!truthDir.isValid())
    return fail(QStringLiteral("cannot make a folder for the ground truth: %1").arg(truthDir.errorString()));
  Coordinator coordinator(builtinRobotLayout());
  TeamRuntimeOptions runtimeOptions;
  runtimeOptions.databaseUri = options.databaseUri;
  runtimeOptions.coordinator = options.coordinator;
  runtimeOptions.sessionName = QStringLiteral("run %1 %2").arg(scenario.name, QDateTime::currentDateTime().toString(Qt::ISODate));
  runtimeOptions.sessionSource = QStringLiteral("simulation");
  runtimeOptions.keepTrajectories = true;
  runtimeOptions.poseCorrection = options.poseCorrection;
  runtimeOptions.grid.reinsertOnJump = options.gridReinsert;
  runtimeOptions.estimateRateHz = options.estimateRateHz;
  runtimeOptions.mapSnapshotInterval = options.mapSnapshotInterval;
  runtimeOptions.motion = options.motion;
  runtimeOptions.timing = options.timing;
  TeamRuntime runtime(&coordinator, runtimeOptions);
  runtime.useScenario(scenario);
  if (!options.localizeAgainst.isEmpty()) {
    std::string why;
    auto prior = slam::loadPriorMap(options.localizeAgainst.toStdString(), &why);
    if (!prior) return fail(QStringLiteral("--localize-against: %1").arg(QString::fromStdString(why)));
    result.priorWalls = int(prior->lines().size());
    runtime.setPriorMap(std::move(*prior));
  }
  TourLog log;
  QObject::connect(&runtime, &TeamRuntime::tourSent, [&log](int robot, int) { log.toured.insert(robot); });
  QObject::connect(&runtime, &TeamRuntime::waypointReached, [&log](int robot, int index, double time) {
    log.arrivals[robot].push_back({index, time});
  });

  std::unique_ptr<SteppedClock> clock;
  if (options.speed) {
    if (*options.speed < 0) return fail(QStringLiteral("a run's speed must be positive, or 0 for as fast as possible"));
    clock = std::make_unique<SteppedClock>(SteppedClockOptions{*options.speed}, &runtime, runtime.slamBacklog());
    QString error;
    if (!clock->create(truthDir.filePath(QStringLiteral("run.clock")), &error)) return fail(error);
  }
  const double cpu0 = processCpuSeconds();
  const double children0 = childrenCpuSeconds();
  QElapsedTimer wall;
  wall.start();
  if (const QString error = runtime.start(); !error.isEmpty()) return fail(error);
  std::unique_ptr<QObject> attached = options.attach ? options.attach(runtime) : nullptr;
  SimulatedTeam team;
  team.setTruthDirectory(truthDir.path());
  const QString failure = driveTeam(options, duration, coordinator, runtime, team, clock.get());
  if (clock) result.clock = clock->figures();
  attached.reset();
  result.report.wallSeconds = wall.elapsed() / 1000.0;
  result.report.processTimes = eval::ProcessTimes{processCpuSeconds() - cpu0, childrenCpuSeconds() - children0, 0.0};
  if (!failure.isEmpty()) return fail(failure);
  if (const QString error = collectRuntime(options, runtime, result); !error.isEmpty()) return fail(error);

  Truth truth;
  if (const QString error = evaluateRobots(options, runtime, team, truthDir, log, truth, result.report); !error.isEmpty())
    return fail(error);
  const slam::SlamSnapshot &snapshot = *runtime.latestSnapshot();
  if (const QString error = evaluateWalls(options, snapshot, truth, result.report.map); !error.isEmpty()) return fail(error);
  if (const QString error = evaluateScenarioLandmarks(options, snapshot, truth, result.report.landmarks); !error.isEmpty())
    return fail(error);
  if (const QString error = evaluateGrid(options, runtime, result.report.grid); !error.isEmpty()) return fail(error);
  result.grid = runtime.grid()->occupancy();
  result.report.features.duplicates = result.report.map.duplicates;
  result.report.motion = motionSourceName(options.motion);
  result.report.context = runContext(options, duration, result);
  result.report.ok = result.ok = true;
  result.json = eval::reportJson(result.report);
  return result;
}

}  // namespace cairn::runtime
