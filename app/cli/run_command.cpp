// `cairn run --scenario FILE`: the whole stack without a window (simulated robots → links →
// decoder → database → SLAM), then the figures against the simulator's ground truth.
#include "cli/option_parser.h"
#include "cli/subcommands.h"

#include "center/coordinator_uplink.h"
#include "center/deployment_run.h"
#include "eval/run_report.h"
#include "maps/map_server_format.h"
#include "maps/mapinfo_format.h"
#include "runtime/scenario_run.h"

#include <QHostAddress>
#include <QJsonArray>
#include <QJsonDocument>
#include <QSaveFile>
#include <QTextStream>

#include <cmath>
#include <memory>
#include <optional>

namespace cairn::cli {

namespace {

const CommandSpec &runSpec() {
  static const CommandSpec spec{
      "run",
      "--scenario FILE|NAME [--duration SECONDS] --report FILE.json [--db URI] [--speed X|max]\n"
      "                 [--trajectories] [--no-pose-correction] [--localize-against LINES.xml]\n"
      "                 [--grid-out FILE.xml|FILE.yaml] [--estimate-rate HZ] [--map-interval SECONDS]\n"
      "                 [--motion wheels|fused|calibrated] [--seed-offset N] [--grid-reinsert]\n"
      "                 [--timing device|arrival] [--link-delay MS[,JITTER]] [--clock-drift PPM]\n"
      "                 [--center udp:HOST:PORT --coordinator N --key FILE]\n"
      "       cairn run --deployment FILE|NAME --report FILE.json [--duration SECONDS] [--work-dir DIR]\n"
      "                 [--loss P] [--duplicate P] [--reorder P] [--corrupt P] [--replay P] [--relay-seed N]\n"
      "                 [--restart-center-at S] [--restart-coordinator N@S] [--attack] [--center-port P] [--seed-offset N]\n"
      "                 [--explore-at S]",
      "",
      {{"scenario", "FILE|NAME",
        "a scenario file (resources/scenarios/*.json) or the name of a shipped\n"
        "one: thesis-office, building-4"},
       {"duration", "S",
        "seconds to run (default: the scenario's): of real time, or with\n"
        "--speed of simulated time"},
       {"speed", "X|max",
        "run the robots and the console on one simulated clock, X simulated seconds\n"
        "per wall second, or as fast as the machine allows (max): every robot tick\n"
        "runs and the console keeps up, so the figures match real-time runs in\n"
        "distribution; the report's \"clock\" says how fast it went"},
       {"report", "FILE",
        "JSON: robots.<id>.ate_rmse (SLAM against the ground truth, SE(2)-aligned),\n"
        "dead_reckoning_ate_rmse, map.line_rmse, map.angle_rmse_deg, map.duplicates,\n"
        "map.missed_walls, timing, recorder"},
       {"db", "URI",
        "record into this database (FILE, sqlite:FILE or postgresql://…);\n"
        "default: the console's SQLite file in the user's data folder"},
       {"trajectories", nullptr, "include the SLAM trajectories in the report"},
       {"no-pose-correction", nullptr,
        "send each tour once in the odometry frame of the start pose and let the\n"
        "robots drive it by dead reckoning alone (default: the waypoints follow\n"
        "the SLAM-corrected pose; for comparison)"},
       {"grid-out", "FILE",
        "save the team's online occupancy grid at the end: MAPINFO XML (.xml) or\n"
        "map_server YAML + PGM (.yaml)"},
       {"estimate-rate", "HZ",
        "record every robot's SLAM pose and covariance into estimated_poses this\n"
        "often (of data time; default 10, 0: not at all), and so the pose-fusion\n"
        "filter's of every robot with an IMU (source pose_fusion, its sensor-error\n"
        "estimates into pose_fusion)"},
       {"map-interval", "S",
        "record the map (SLAM features and the occupancy grid) into map_snapshots\n"
        "every S seconds (default 10, 0: only at the end)"},
       {"motion", "wheels|fused|calibrated",
        "SLAM's motion input: the robots' wheel dead reckoning (default), or wheels,\n"
        "gyro and compass through the pose-fusion filter for every robot that has\n"
        "an IMU (the others stay on wheels), or the filter's calibrated odometry\n"
        "(its sensor-error estimates applied, without its compass and vision\n"
        "heading jumps); the report's \"motion\" says which"},
       {"timing", "device|arrival",
        "what times the reports for SLAM: the robot's own clock, mapped onto the\n"
        "console's by its estimated offset and drift, each scan placed by the pose\n"
        "at its acquisition (default, firmware 1.2 on); or their arrival (as older\n"
        "firmware, for comparison)"},
       {"link-delay", "MS[,JITTER]",
        "every robot's link holds its reports MS ms (± JITTER ms) before they go\n"
        "out, in order (cairn-robot --link-delay), instead of the scenario's"},
       {"clock-drift", "PPM",
        "every robot's clock runs PPM parts per million fast (cairn-robot\n"
        "--clock-drift), instead of the scenario's"},
       {"grid-reinsert", nullptr,
        "when SLAM's correction jumps a robot by more than a grid cell, move its scans\n"
        "since the last jump by their share of it and insert them again (default: off;\n"
        "for drifted odometry whose loops SLAM closes)"},
       {"seed-offset", "N",
        "add N to every robot's noise seed (the scenario's, else its id): the same\n"
        "scenario with other sensor noise and wheel slip, for spreads over seeds;\n"
        "with --deployment, every coordinator's"},
       {"localize-against", "LINES.xml",
        "localization mode: a line map (SPEC §6 XML, e.g. from cairn lines-from-plan)\n"
        "is the fixed map; scan lines correct the poses only, nothing is mapped"},
       {"center", "udp:HOST:PORT",
        "report to a control center (`cairn center`) as coordinator --coordinator, with\n"
        "the deployment's --key: robots' poses and the local map in the frame of the\n"
        "first robot's start pose; the center's tours and stops are carried out"},
       {"coordinator", "N", "this team's coordinator ID in the deployment (1-249)"},
       {"key", "FILE", "the deployment's shared secret (`cairn key FILE`)"},
       {"deployment", "FILE|NAME",
        "run a whole deployment instead (resources/deployments: building-3,\n"
        "building-3-unknown): the center and every coordinator as separate processes\n"
        "of this machine; the report holds the global map against the true walls,\n"
        "each recovered coordinator frame against the truth, the link's figures"},
       {"work-dir", "DIR", "with --deployment: keep the parts' reports, logs and databases here"},
       {"loss", "P", "with --deployment: a relay between coordinators and center drops this share"},
       {"duplicate", "P", "… sends this share twice"},
       {"reorder", "P", "… holds this share back and sends it later"},
       {"corrupt", "P", "… flips a byte in this share"},
       {"replay", "P", "… records this share and sends it again 3 s later (replays)"},
       {"relay-seed", "N", "the relay's random seed (default 1)"},
       {"restart-center-at", "S", "with --deployment: kill the center S seconds in, start it again"},
       {"explore-at", "S",
        "with --deployment: S seconds in, the center explores its fused grid with every robot\n"
        "(report: center.explore, free m² of the fused grid at every plan)"},
       {"restart-coordinator", "N@S", "with --deployment: kill coordinator N S seconds in, start it again"},
       {"attack", nullptr,
        "with --deployment: send the center forged datagrams (a guessed key) and\n"
        "ones from a coordinator not in the deployment, every second"},
       {"center-port", "PORT", "with --deployment: the center's UDP port instead of the deployment's"}},
      {}};
  return spec;
}

void printFigures(const runtime::ScenarioRunResult &r, const QString &priorMap);
/// --seed-offset into `offset` (0 when not given); an exit code on bad usage.
std::optional<int> seedOffsetOf(const OptionParser &parser, quint64 *offset) {
  *offset = 0;
  if (!parser.isSet("seed-offset")) return std::nullopt;
  bool ok = false;
  const QString v = parser.value("seed-offset");
  *offset = v.toULongLong(&ok);
  if (!ok || *offset > (quint64(1) << 40)) return parser.usageError("--seed-offset needs a whole number ≥ 0, not '" + v + "'");
  return std::nullopt;
}
int runDeploymentCommand(const OptionParser &parser, double duration);
/// The uplink to a control center that --center asks for: nothing when not asked, an exit
/// code on bad usage.
std::optional<int> centerUplink(const OptionParser &parser, const runtime::Scenario &scenario,
                                runtime::ScenarioRunOptions &options);

}  // namespace

int runRunCommand(const QStringList &args) {
  OptionParser parser(runSpec());
  if (const auto exit = parser.parse(args)) return *exit;
  double duration = 0;
  if (parser.isSet("duration")) {
    bool ok = false;
    const QString v = parser.value("duration");
    duration = v.toDouble(&ok);
    if (!ok || duration <= 0 || duration > 24 * 3600)
      return parser.usageError("--duration needs a positive number of seconds, not '" + v + "'");
  }
  double estimateRate = 10.0, mapInterval = 10.0;
  for (auto [name, target] : {std::pair{"estimate-rate", &estimateRate}, std::pair{"map-interval", &mapInterval}}) {
    if (!parser.isSet(name)) continue;
    bool ok = false;
    const QString v = parser.value(name);
    *target = v.toDouble(&ok);
    if (!ok || *target < 0 || *target > 1e6)
      return parser.usageError(QStringLiteral("--%1 needs a number of 0 or more, not '%2'").arg(QLatin1String(name), v));
  }
  runtime::MotionSource motion = runtime::MotionSource::Wheels;
  if (parser.isSet("motion")) {
    const QString v = parser.value("motion");
    const auto m = runtime::motionSourceFromName(v.toUtf8().constData());
    if (!m) return parser.usageError("--motion needs wheels, fused or calibrated, not '" + v + "'");
    motion = *m;
  }
  ReportTiming timing = ReportTiming::Device;
  if (parser.isSet("timing")) {
    const QString v = parser.value("timing");
    if (v != "device" && v != "arrival") return parser.usageError("--timing needs device or arrival, not '" + v + "'");
    timing = v == "device" ? ReportTiming::Device : ReportTiming::Arrival;
  }
  std::optional<std::pair<int, int>> linkDelay;
  if (parser.isSet("link-delay")) {
    const QString v = parser.value("link-delay");
    const QStringList parts = v.split(',');
    bool ok = false;
    const int latency = parts.value(0).toInt(&ok);
    bool jitterOk = true;
    const int jitter = parts.size() == 2 ? parts[1].toInt(&jitterOk) : 0;
    if (!ok || !jitterOk || parts.size() > 2 || latency < 0 || latency > 2000 || jitter < 0 || jitter > latency)
      return parser.usageError("--link-delay needs MS or MS,JITTER (0-2000 ms, jitter at most the delay), not '" + v + "'");
    linkDelay = {latency, jitter};
  }
  std::optional<double> clockDrift;
  if (parser.isSet("clock-drift")) {
    const QString v = parser.value("clock-drift");
    bool ok = false;
    clockDrift = v.toDouble(&ok);
    if (!ok || !(std::abs(*clockDrift) <= 1000))
      return parser.usageError("--clock-drift needs ppm from -1000 to 1000, not '" + v + "'");
  }
  std::optional<double> speed;
  if (parser.isSet("speed")) {
    const QString v = parser.value("speed");
    bool ok = v == "max";
    speed = ok ? 0.0 : v.toDouble(&ok);
    if (!ok || !(*speed >= 0) || *speed > 1e4 || (*speed == 0 && v != "max"))
      return parser.usageError("--speed needs a positive factor or max, not '" + v + "'");
    if (parser.isSet("center") || parser.isSet("deployment"))
      return parser.usageError("--speed goes without --center and --deployment: those parts run on wall time");
  }
  if (parser.isSet("deployment")) return runDeploymentCommand(parser, duration);
  if (const auto exit = parser.require({"scenario", "report"})) return *exit;
  const QString scenarioArg = parser.value("scenario"), reportPath = parser.value("report"), db = parser.value("db");
  const QString priorMap = parser.value("localize-against");
  const QString gridOut = parser.value("grid-out");
  if (!gridOut.isEmpty() && !gridOut.endsWith(".xml") && !gridOut.endsWith(".yaml"))
    return parser.usageError("--grid-out needs a .xml (MAPINFO) or .yaml (map_server) file, not '" + gridOut + "'");
  const bool trajectories = parser.isSet("trajectories"), poseCorrection = !parser.isSet("no-pose-correction");

  QString error;
  const auto scenario = runtime::loadScenario(runtime::resolveScenarioPath(scenarioArg), &error);
  if (!scenario) return parser.failure(error);
  runtime::ScenarioRunOptions options;
  options.scenario = *scenario;
  quint64 seedOffset = 0;
  if (const auto exit = seedOffsetOf(parser, &seedOffset)) return *exit;
  if (seedOffset > 0)
    for (runtime::ScenarioRobot &robot : options.scenario.robots)
      robot.seed = robot.seed.value_or(quint64(robot.id)) + seedOffset;
  for (runtime::ScenarioRobot &robot : options.scenario.robots) {
    if (linkDelay) robot.linkLatencyMs = linkDelay->first, robot.linkJitterMs = linkDelay->second;
    if (clockDrift) robot.clockDriftPpm = *clockDrift;
  }
  options.duration = duration;
  options.databaseUri = db;
  options.withTrajectories = trajectories;
  options.poseCorrection = poseCorrection;
  options.gridReinsert = parser.isSet("grid-reinsert");
  options.localizeAgainst = priorMap;
  options.estimateRateHz = estimateRate;
  options.mapSnapshotInterval = mapInterval;
  options.motion = motion;
  options.timing = timing;
  options.speed = speed;
  if (const auto exit = centerUplink(parser, *scenario, options)) return *exit;
  err() << "cairn run: " << scenario->name << ": " << scenario->robots.size() << " robots for "
        << (duration > 0 ? duration : scenario->duration) << " s" << (poseCorrection ? "" : ", without pose correction")
        << (motion != runtime::MotionSource::Wheels ? QStringLiteral(", %1 motion input").arg(runtime::motionSourceName(motion))
                                                    : QString())
        << (!speed       ? QString()
            : *speed > 0 ? QStringLiteral(", at %1x on a stepped clock").arg(*speed)
                         : QStringLiteral(", as fast as possible"))
        << (priorMap.isEmpty() ? QString() : ", localized against " + priorMap) << "…\n";
  err().flush();
  const runtime::ScenarioRunResult r = runtime::runScenario(options);
  if (!r.ok) return parser.failure(r.error);

  if (!eval::writeReport(r.report, reportPath, true, &error)) return parser.failure(error);
  if (!gridOut.isEmpty()) {
    const maps::MapStatus saved = gridOut.endsWith(".xml") ? maps::writeMapInfoFile(r.grid, gridOut.toStdString())
                                                           : maps::writeMapServerYaml(r.grid, gridOut.toStdString());
    if (!saved) return parser.failure("--grid-out: " + QString::fromStdString(saved.error));
  }
  printFigures(r, priorMap);
  // The figures stand, but the recording is incomplete: not a success for a script.
  if (r.rowsRefused || r.rowsLost) {
    err() << "cairn run: the recording of session " << r.sessionId << " in " << r.database << " is incomplete: " << r.rowsRefused
          << " rows refused (the writer's queue was full), " << r.rowsLost
          << " rows lost (could not be written: disk full or database gone); see recorder in " << reportPath << "\n";
    err().flush();
    return 1;
  }
  return 0;
}

namespace {

std::optional<int> centerUplink(const OptionParser &parser, const runtime::Scenario &scenario,
                                runtime::ScenarioRunOptions &options) {
  if (!parser.isSet("center")) {
    if (parser.isSet("coordinator") || parser.isSet("key")) return parser.usageError("--coordinator and --key go with --center");
    return std::nullopt;
  }
  if (const auto exit = parser.require({"coordinator", "key"})) return *exit;
  bool idOk = false;
  const int id = parser.value("coordinator").toInt(&idOk);
  QString error;
  const auto uplinkOrNot = center::uplinkOptions(parser.value("center"), idOk ? id : 0, parser.value("key"), &scenario, &error);
  if (!uplinkOrNot) return parser.usageError(error);
  const center::CoordinatorUplinkOptions uplink = *uplinkOrNot;
  options.coordinator = QStringLiteral("coordinator %1").arg(id);
  options.attach = [uplink](runtime::TeamRuntime &runtime) -> std::unique_ptr<QObject> {
    auto link = std::make_unique<center::CoordinatorUplink>(runtime, uplink);
    if (const QString error = link->start(); !error.isEmpty()) err() << "cairn run: --center: " << error << "\n";
    return link;
  };
  return std::nullopt;
}

/// A rate option 0 … 1, or an exit code.
std::optional<int> rate(const OptionParser &parser, const char *name, double *out) {
  if (!parser.isSet(name)) return std::nullopt;
  bool ok = false;
  *out = parser.value(name).toDouble(&ok);
  if (!ok || *out < 0 || *out > 1)
    return parser.usageError(QStringLiteral("--%1 needs a share 0-1, not '%2'").arg(QLatin1String(name), parser.value(name)));
  return std::nullopt;
}

int runDeploymentCommand(const OptionParser &parser, double duration) {
  if (const auto exit = parser.require({"report"})) return *exit;
  if (parser.isSet("scenario") || parser.isSet("center"))
    return parser.usageError("--deployment runs its own scenarios and center");
  QString error;
  const auto deployment = center::loadDeployment(center::resolveDeploymentPath(parser.value("deployment")), &error);
  if (!deployment) return parser.failure(error);
  center::DeploymentRunOptions options;
  options.deployment = *deployment;
  options.duration = duration;
  options.workDirectory = parser.value("work-dir");
  options.databaseUri = parser.value("db");
  if (const auto exit = seedOffsetOf(parser, &options.seedOffset)) return *exit;
  for (auto [name, target] : {std::pair{"loss", &options.relay.loss}, std::pair{"duplicate", &options.relay.duplicate},
                              std::pair{"reorder", &options.relay.reorder}, std::pair{"corrupt", &options.relay.corrupt},
                              std::pair{"replay", &options.relay.replay}})
    if (const auto exit = rate(parser, name, target)) return *exit;
  if (parser.isSet("relay-seed")) {
    bool ok = false;
    options.relay.seed = parser.value("relay-seed").toULongLong(&ok);
    if (!ok) return parser.usageError("--relay-seed needs a whole number");
  }
  if (parser.isSet("restart-center-at")) {
    bool ok = false;
    options.restartCenterAt = parser.value("restart-center-at").toDouble(&ok);
    if (!ok || !(options.restartCenterAt > 0)) return parser.usageError("--restart-center-at needs seconds above 0");
  }
  if (parser.isSet("restart-coordinator")) {
    const QStringList parts = parser.value("restart-coordinator").split('@');
    bool idOk = false, atOk = false;
    options.restartCoordinator = parts.value(0).toInt(&idOk);
    options.restartCoordinatorAt = parts.value(1).toDouble(&atOk);
    if (parts.size() != 2 || !idOk || !atOk || !deployment->coordinator(options.restartCoordinator) ||
        !(options.restartCoordinatorAt > 0))
      return parser.usageError("--restart-coordinator needs N@S: a coordinator of the deployment and seconds above 0");
  }
  options.attack = parser.isSet("attack");
  if (parser.isSet("explore-at")) {
    bool ok = false;
    options.exploreAt = parser.value("explore-at").toDouble(&ok);
    if (!ok || options.exploreAt < 0) return parser.usageError("--explore-at needs a number of seconds, 0 or more");
  }
  if (parser.isSet("center-port")) {
    bool ok = false;
    const uint port = parser.value("center-port").toUInt(&ok);
    if (!ok || port == 0 || port > 65534) return parser.usageError("--center-port needs a UDP port 1-65534");
    options.centerPort = quint16(port);
  }
  err() << "cairn run: deployment " << deployment->name << ": " << deployment->coordinators.size() << " coordinators, frames "
        << (deployment->framesKnown ? "known" : "unknown") << (options.relay.any() ? ", through a faulty relay" : "") << "…\n";
  err().flush();
  const center::DeploymentRunResult r = center::runDeployment(options);
  if (!r.ok) return parser.failure(r.error);
  QSaveFile f(parser.value("report"));
  if (!f.open(QIODevice::WriteOnly) || f.write(QJsonDocument(r.report).toJson()) < 0 || !f.commit())
    return parser.failure(QStringLiteral("cannot write %1: %2").arg(parser.value("report"), f.errorString()));
  out() << center::deploymentSummary(r.report);
  out().flush();
  return 0;
}

void printFigures(const runtime::ScenarioRunResult &r, const QString &priorMap) {
  for (const auto &[id, f] : r.report.robots)
    out() << QString(
                 "robot %1: ATE %2 m (unaligned %3 m), %8 %4 m (unaligned %5 m), %6 m driven%7; NEES %9 (%10 % above its 95 % "
                 "bound)\n")
                 .arg(id)
                 .arg(f.ateRmse, 0, 'f', 3)
                 .arg(f.ateRmseUnaligned, 0, 'f', 3)
                 .arg(f.deadReckoningAteRmse, 0, 'f', 3)
                 .arg(f.deadReckoningAteUnaligned, 0, 'f', 3)
                 .arg(f.distance, 0, 'f', 1)
                 .arg(f.tourSent ? "" : " (its tour was not sent)")
                 .arg(f.motion == "wheels" || f.motion.empty()
                          ? QStringLiteral("dead reckoning")
                          : QString::fromStdString(f.motion) + QStringLiteral(" dead reckoning"))
                 .arg(f.neesMean, 0, 'f', 2)
                 .arg(100.0 * f.neesShareAbove, 0, 'f', 1);
  for (const auto &[id, f] : r.report.robots)
    if (f.waypoints > 0)
      out() << QString("robot %1: tour %2/%3 waypoints%4, true error at arrival mean %5 m, max %6 m, %7 uploads\n")
                   .arg(id)
                   .arg(f.waypointsReached)
                   .arg(f.waypoints)
                   .arg(f.tourFinished ? " (finished)" : " (not finished)")
                   .arg(f.waypointErrorMean, 0, 'f', 3)
                   .arg(f.waypointErrorMax, 0, 'f', 3)
                   .arg(f.uploads);
  if (const auto &c = r.clock)
    out() << QString("clock: %1 s simulated in %2 s of wall time (%3x), %4 advances, %5 held back for SLAM\n")
                 .arg(c->simulatedSeconds, 0, 'f', 1)
                 .arg(c->wallSeconds, 0, 'f', 1)
                 .arg(c->wallSeconds > 0 ? c->simulatedSeconds / c->wallSeconds : 0.0, 0, 'f', 1)
                 .arg(c->advances)
                 .arg(c->slamWaits);
  if (!priorMap.isEmpty())
    out() << QString("localization: %1 walls in %2; %3 scan lines paired with a wall, %4 matched none (left out)\n")
                 .arg(r.priorWalls)
                 .arg(priorMap)
                 .arg(r.priorMatched)
                 .arg(r.priorUnmatched);
  const auto &m = r.report.map;
  out() << QString(
               "map: %1 lines (%2 on true walls, %3 on none), line RMSE %4 m, angle RMSE %5°, %6 duplicate pairs; "
               "walls: %7 seen of %8, %9 mapped, %10 missed\n")
               .arg(m.lines)
               .arg(m.matchedLines)
               .arg(m.spuriousLines)
               .arg(m.lineRmse, 0, 'f', 3)
               .arg(m.angleRmseDeg, 0, 'f', 2)
               .arg(m.duplicates)
               .arg(m.wallsSeen)
               .arg(m.walls)
               .arg(m.wallsMapped)
               .arg(m.missedWalls);
  if (const auto &l = r.report.landmarks; l.landmarks > 0)
    out() << QString(
                 "landmarks: %1 points for %2 tags (%3 seen), %4 mapped, %5 missed, %6 spurious, %7 duplicates; "
                 "landmark RMSE %8 m, max %9 m\n")
                 .arg(l.points)
                 .arg(l.landmarks)
                 .arg(l.seen)
                 .arg(l.mapped)
                 .arg(l.missed)
                 .arg(l.spurious)
                 .arg(l.duplicates)
                 .arg(l.rmse, 0, 'f', 3)
                 .arg(l.maxError, 0, 'f', 3);
  if (const auto &g = r.report.grid)
    out() << QString(
                 "grid: %1 %2 cm cells seen of %3 (%4 %), %5 % agreeing with the true grid, walls found %6 %; %7 scans, "
                 "%9 jumps of the correction beyond a cell, %8 scans re-inserted\n")
                 .arg(g->seen)
                 .arg(g->resolution * 100.0, 0, 'f', 0)
                 .arg(g->referenceCells)
                 .arg(100.0 * g->seenShare(), 0, 'f', 1)
                 .arg(100.0 * g->agreement(), 0, 'f', 1)
                 .arg(100.0 * g->wallsFound(), 0, 'f', 1)
                 .arg(g->scans)
                 .arg(g->scansReinserted)
                 .arg(g->jumps);
  out()
      << QString(
             "recorded: session %1 in %2, %3 rows%4%10; %5 s wall, %6 s CPU (robots %7 s), %8 us per SLAM update; %9 problems\n")
             .arg(r.sessionId)
             .arg(r.database)
             .arg(r.rowsWritten)
             .arg(r.rowsRefused ? QString(" (%1 refused)").arg(r.rowsRefused) : QString())
             .arg(r.report.wallSeconds, 0, 'f', 1)
             .arg(r.report.processTimes->cpuSeconds, 0, 'f', 1)
             .arg(r.report.processTimes->robotCpuSeconds, 0, 'f', 1)
             .arg(r.report.updateMicrosMean, 0, 'f', 0)
             .arg(r.report.problems->first)
             .arg(r.rowsLost ? QString(" (%1 lost)").arg(r.rowsLost) : QString());
  if (r.report.problems->first) out() << "last problem: " << QString::fromStdString(r.report.problems->second) << "\n";
  out().flush();
}

}  // namespace

}  // namespace cairn::cli
