#include "runtime/team_runtime.h"

#include "common/run_clock.h"
#include "eval/grid_truth.h"
#include "recording/session_recorder.h"
#include "slam/angle.h"
#include "team/coordinator.h"

#include <QLoggingCategory>
#include <QSet>
#include <QStringList>

#include <cmath>

namespace cairn::runtime {

Q_LOGGING_CATEGORY(lcRuntime, "cairn.runtime")

namespace {
constexpr double kGridMarginM = 1.0;  // the grid reaches this far past the outermost walls
}  // namespace

QString TeamRuntimeStatus::summary() const {
  QStringList parts;
  if (recording)
    parts << QStringLiteral("session %1 · %2 rows written").arg(sessionId).arg(rowsWritten) +
                 (rowsRefused ? QStringLiteral(" (%1 refused)").arg(rowsRefused) : QString()) +
                 (rowsLost ? QStringLiteral(" (%1 lost)").arg(rowsLost) : QString());
  else
    parts << QStringLiteral("not recording");
  if (slamRunning)
    parts << QStringLiteral("map of %1 robot%2: %3 walls, %4 awaiting a second sighting")
                 .arg(slamRobots)
                 .arg(slamRobots == 1 ? "" : "s")
                 .arg(lineFeatures)
                 .arg(tentativeFeatures);
  else
    parts << QStringLiteral("SLAM stopped");
  parts << (problems == 1 ? QStringLiteral("1 problem") : QStringLiteral("%1 problems").arg(problems));
  if (!corrections.empty()) {
    // How far SLAM moves each robot from where its dead reckoning alone puts it.
    QStringList c;
    for (const auto &[id, d] : corrections)
      c << QStringLiteral("robot %1 by %2 cm, %3°")
               .arg(id)
               .arg(d.head<2>().norm() * 100.0, 0, 'f', 0)
               .arg(d.z() * 180.0 / M_PI, 0, 'f', 1);
    parts << QStringLiteral("the map moves ") + c.join(QStringLiteral("; ")) + QStringLiteral(" from odometry");
  }
  return parts.join(QStringLiteral(" · "));
}

TeamRuntime::TeamRuntime(Coordinator *coordinator, TeamRuntimeOptions options, QObject *parent)
    : QObject(parent), coordinator_(coordinator), options_(std::move(options)) {
  slam_ = new SlamFeed(coordinator_, options_.slam, options_.keepTrajectories, this);
  slam_->setMotionSource(options_.motion);
  slam_->setReportTiming(options_.timing);
  tours_ = new TourController(
      coordinator_, {options_.poseCorrection, options_.correctionDistance, options_.correctionAngle, options_.correctionInterval},
      this);
  recording_ =
      new RecordingSession({options_.databaseUri, options_.sessionName, options_.sessionSource, options_.coordinator}, this);
  // Dead reckoning put into the world by SLAM's correction once it has one, by the start
  // pose before (the origin when that is unknown too).
  grid_ = new TeamGrid(
      coordinator_,
      [tours = tours_](int robot) -> std::optional<GridPose> {
        const auto odometry = tours->deadReckoning(robot);
        if (!odometry) return std::nullopt;
        return GridPose{*odometry, tours->odometryCorrection(robot).value_or(Eigen::Vector3d::Zero())};
      },
      options_.grid, this);
  connect(slam_, &SlamFeed::deadReckoningFed, tours_, &TourController::setDeadReckoning);
  connect(slam_, &SlamFeed::correctionEstimated, tours_, &TourController::setCorrection);
  slamRecording_ =
      std::make_unique<SlamRecording>(SlamRecordingOptions{options_.estimateRateHz, options_.mapSnapshotInterval, true},
                                      [grid = grid_] { return grid->occupancy(); });
  // Recorded before the views see it, so what is drawn has been handed to the writer.
  connect(slam_, &SlamFeed::snapshotReady, this, [this](const slam::SlamSnapshot &s) { slamRecording_->onSnapshot(s); });
  connect(slam_, &SlamFeed::snapshotReady, this, &TeamRuntime::snapshotReady);
  connect(slam_, &SlamFeed::poseFused, this, [this](int robot, double time, const Eigen::Vector3d &pose, double turn) {
    if (const fusion::PoseFusionFilter *filter = slam_->poseFusion()->filter(robot))
      slamRecording_->onPoseFusion(robot, time, pose, turn, *filter);
  });
  connect(slam_, &SlamFeed::problem, this, &TeamRuntime::report);
  connect(tours_, &TourController::problem, this, &TeamRuntime::report);
  connect(recording_, &RecordingSession::problem, this, &TeamRuntime::report);
  connect(tours_, &TourController::tourSent, this, &TeamRuntime::tourSent);
  connect(tours_, &TourController::waypointReached, this, &TeamRuntime::waypointReached);
  connect(tours_, &TourController::tourResent, this, &TeamRuntime::tourResent);
}

TeamRuntime::~TeamRuntime() { shutDown(); }

void TeamRuntime::report(const QString &message) {
  ++problems_;
  lastProblem_ = message;
  qCWarning(lcRuntime).noquote() << message;
  emit problem(message);
}

QString TeamRuntime::start() {
  if (started_) return QStringLiteral("the team runtime is already running");
  started_ = true;
  originMs_ = runClockMs();
  tours_->setTimeOrigin(originMs_);
  grid_->setTimeOrigin(originMs_ / 1000.0);
  QString failure;
  if (options_.record) {
    failure = recording_->begin(coordinator_);
    if (!failure.isEmpty())
      report(failure);
    else
      slamRecording_->begin(recording_->recorder(), originMs_ / 1000.0);
  }
  slam_->start(originMs_);
  return failure;
}

void TeamRuntime::attachLink(Link *link) { recording_->attachLink(link); }

void TeamRuntime::setRobotSubjects(const QHash<int, int> &subjects) { slam_->setRobotSubjects(subjects); }

void TeamRuntime::setLaserMount(int robot, const Eigen::Vector3d &mount) {
  slam_->setLaserMount(robot, mount);
  grid_->setMount(robot, RangeSensorKind::Laser, maps::SensorMount{mount.x(), mount.y(), mount.z()});
}

void TeamRuntime::setSensorMounts(int robot, const QList<SensorDefinition> &sensors) {
  QSet<QString> placed;
  for (const SensorDefinition &s : sensors) {
    if (placed.contains(s.type)) continue;
    const SensorMount &m = s.mount;
    const Eigen::Vector3d planar(m.x, m.y, m.yaw);
    if (s.type == QLatin1String("laser"))
      setLaserMount(robot, planar);
    else if (s.type == QLatin1String("depth_camera"))
      slam_->setDepthMount(robot, DepthMount{m.x, m.y, m.z, m.roll, m.pitch, m.yaw});
    else if (s.type == QLatin1String("range_bearing"))
      slam_->setRangeBearingMount(robot, planar);
    else if (s.type == QLatin1String("ultrasonic"))
      grid_->setMount(robot, RangeSensorKind::Ultrasonic, maps::SensorMount{m.x, m.y, m.yaw});
    else if (s.type == QLatin1String("infrared"))
      grid_->setMount(robot, RangeSensorKind::Infrared, maps::SensorMount{m.x, m.y, m.yaw});
    else
      continue;
    placed.insert(s.type);
  }
}

void TeamRuntime::setStartPose(int robot, double x, double y, double theta) {
  slam_->setStartPose(robot, Eigen::Vector3d(x, y, theta));
  tours_->setStartPose(robot, Eigen::Vector3d(x, y, theta));
}

void TeamRuntime::useScenario(const Scenario &scenario) {
  if (!scenario.wallsPath.isEmpty())
    if (const WallSegments walls = wallsOfLineMapFile(scenario.wallsPath); !walls.empty()) {
      slam_->setMapOrigin(originAwayFromWalls(walls));
      qCInfo(lcRuntime) << "SLAM frame origin at" << mapOrigin().x() << mapOrigin().y() << "of the world";
      const auto [min, max] = eval::boundsOfWalls(walls, kGridMarginM);
      grid_->setExtent(min, max);
    }
  for (const ScenarioRobot &r : scenario.robots) {
    setStartPose(r.id, r.x, r.y, r.theta);
    if (r.laserMount) setLaserMount(r.id, *r.laserMount);
    if (r.depthMount) {  // planar: the camera keeps the simulator's (and the filter's) height
      DepthMount m = options_.slam.depthMount;
      m.x = r.depthMount->x();
      m.y = r.depthMount->y();
      m.yaw = r.depthMount->z();
      slam_->setDepthMount(r.id, m);
    }
    if (r.landmarkMount) slam_->setRangeBearingMount(r.id, *r.landmarkMount);
    if (!r.tour.isEmpty()) setTour(r.id, r.tour);
  }
}

void TeamRuntime::shutDown() {
  if (shutDown_) return;
  shutDown_ = true;
  tours_->stop();
  slam_->stop();  // delivers the last snapshot
  slamRecording_->finish(slam_->latestSnapshot());
  recording_->end();
}

TeamRuntimeStatus TeamRuntime::status() const {
  TeamRuntimeStatus s;
  s.recording = recording_->recording();
  s.sessionId = recording_->sessionId();
  s.database = recording_->store().describe();
  const RecordingCounters rows = recording_->counters();
  s.rowsWritten = rows.written;
  s.rowsQueued = rows.queued;
  s.rowsRefused = rows.refused;
  s.rowsLost = rows.lost;
  s.slamRunning = slam_->running();
  if (const auto &latest = slam_->latestSnapshot()) {
    s.slamRobots = int(latest->robots.size());
    s.lineFeatures = int(latest->lines.size());
    s.pointFeatures = int(latest->points.size());
    s.tentativeFeatures = latest->tentativeFeatures;
    s.slamTime = latest->time;
  }
  s.problems = problems_;
  s.lastProblem = lastProblem_;
  for (const int robot : tours_->correctedRobots())
    if (const auto c = mapCorrection(robot)) s.corrections[robot] = *c;
  return s;
}

std::optional<Eigen::Vector3d> TeamRuntime::mapCorrection(int robot) const {
  const auto a = correctedPose(robot), b = uncorrectedPose(robot);
  if (!a || !b) return std::nullopt;
  return Eigen::Vector3d(a->x() - b->x(), a->y() - b->y(), slam::normaliseAngle(a->z() - b->z()));
}

bool TeamRuntime::recordOperatorAction(const OperatorAction &action) {
  SessionRecorder *recorder = recording_->recorder();
  return recorder && recorder->recordOperatorAction(action);
}

}  // namespace cairn::runtime
