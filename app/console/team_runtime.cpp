#include "team/coordinator.h"  // first: it declares the meta-types slam_worker.h uses

#include "team_runtime.h"
#include "waypoint_commands.h"

#include "Angle.h"
#include "PoseComposition.h"

#include "links/link.h"
#include "maps/line_map_format.h"
#include "store/report_writer.h"
#include "recording/session_recorder.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QLoggingCategory>
#include <QThread>

#include <cmath>
#include <limits>

namespace cairn::console {

Q_LOGGING_CATEGORY(lcRuntime, "cairn.console.runtime")

namespace {

constexpr int kModeCommand = 0x54;
constexpr int kWaypointsCommand = 0x55;

double field(const DecodedPayload &d, std::string_view name) {
  const FieldValue *f = d.find(name);
  return f && !f->values.empty() ? f->values.front() : std::nan("");
}

using slam::composePoses;
using slam::invertPose;
using slam::relativePose;

}  // namespace

QString TeamRuntimeStatus::summary() const {
  QStringList parts;
  if (recording)
    parts << QStringLiteral("session %1 · %2 rows written").arg(sessionId).arg(rowsWritten) +
                 (rowsRefused ? QStringLiteral(" (%1 refused)").arg(rowsRefused) : QString());
  else
    parts << QStringLiteral("not recording");
  if (slamRunning)
    parts << QStringLiteral("SLAM %1 robot%2, %3 lines, %4 tentative")
                 .arg(slamRobots).arg(slamRobots == 1 ? "" : "s").arg(lineFeatures).arg(tentativeFeatures);
  else
    parts << QStringLiteral("SLAM stopped");
  parts << (problems == 1 ? QStringLiteral("1 problem") : QStringLiteral("%1 problems").arg(problems));
  if (!corrections.empty()) {
    // How far SLAM moves each robot from where its dead reckoning alone puts it.
    QStringList c;
    for (const auto &[id, d] : corrections)
      c << QStringLiteral("%1: %2 cm %3°").arg(id).arg(d.head<2>().norm() * 100.0, 0, 'f', 0).arg(d.z() * 180.0 / M_PI, 0, 'f', 1);
    parts << QStringLiteral("correction ") + c.join(QStringLiteral(", "));
  }
  return parts.join(QStringLiteral(" · "));
}

TeamRuntime::TeamRuntime(Coordinator *coordinator, TeamRuntimeOptions options, QObject *parent)
    : QObject(parent), coordinator_(coordinator), options_(std::move(options)) {
  qRegisterMetaType<cairn::slam::SlamSnapshot>();
  qRegisterMetaType<cairn::LaserScan>();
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
  originMs_ = QDateTime::currentMSecsSinceEpoch();
  QString failure;

  if (options_.record) {
    QString why;
    const QString uri = options_.databaseUri.isEmpty() ? StoreSettings::defaultSqlitePath() : options_.databaseUri;
    if (const auto settings = StoreSettings::fromUri(uri, &why)) {
      store_ = *settings;
      // The user's data folder may not exist yet on a fresh machine.
      if (store_.engine == StoreEngine::Sqlite) QDir().mkpath(QFileInfo(store_.sqlitePath).absolutePath());
      writer_ = std::make_unique<ReportWriter>(store_);
      connect(writer_.get(), &ReportWriter::writeFailed, this, [this](const QString &m) { report(QStringLiteral("database: ") + m); });
      connect(writer_.get(), &ReportWriter::overloaded, this, [this](quint64, const QString &m) { report(QStringLiteral("database: ") + m); });
      if (QString error = writer_->start(); !error.isEmpty()) {
        failure = QStringLiteral("not recording: %1").arg(error);
        writer_.reset();
      } else {
        recorder_ = std::make_unique<SessionRecorder>(store_, writer_.get());
        const QString name = options_.sessionName.isEmpty()
                                 ? QStringLiteral("live %1").arg(QDateTime::currentDateTime().toString(Qt::ISODate))
                                 : options_.sessionName;
        if (QString error = recorder_->begin(name, options_.sessionSource); !error.isEmpty()) {
          failure = QStringLiteral("not recording: %1").arg(error);
          recorder_.reset();
          writer_.reset();
        } else {
          recorder_->attachCoordinator(coordinator_);
          connect(recorder_.get(), &SessionRecorder::recordingError, this, [this](const QString &m) { report(QStringLiteral("recorder: ") + m); });
          recording_ = true;
          sessionId_ = recorder_->sessionId();
        }
      }
    } else {
      failure = QStringLiteral("not recording: %1").arg(why);
    }
    if (!failure.isEmpty()) report(failure);
  }

  slamThread_ = new QThread(this);
  slamThread_->setObjectName(QStringLiteral("cairn-slam"));
  if (priorMap_) options_.slam.priorMap = std::make_shared<const slam::PriorMap>(priorMap_->translated(-mapOrigin_));
  worker_ = new SlamWorker(options_.slam);
  worker_->moveToThread(slamThread_);
  connect(slamThread_, &QThread::finished, worker_, &QObject::deleteLater);
  // Direct: runs on the SLAM thread as the snapshot is emitted, when fedToSlam_ holds exactly
  // the dead-reckoning poses the snapshot's robot poses were predicted from.
  connect(worker_, &SlamWorker::snapshotReady, worker_, [this, fed = fedToSlam_](const slam::SlamSnapshot &s) {
    QMetaObject::invokeMethod(this, [this, s, d = *fed] { onSnapshot(s, d); }, Qt::QueuedConnection);
  }, Qt::DirectConnection);
  connect(worker_, &SlamWorker::problem, this, &TeamRuntime::report);
  slamThread_->start();

  connect(coordinator_, &Coordinator::reportReceived, this, &TeamRuntime::onReport);
  connect(coordinator_, &Coordinator::laserScanReceived, this, &TeamRuntime::onLaserScan);
  connect(coordinator_, &Coordinator::depthCloudReceived, this, &TeamRuntime::onDepthCloud);
  connect(coordinator_, &Coordinator::rangeBearingReceived, this, &TeamRuntime::onRangeBearing);
  connect(coordinator_, &Coordinator::robotDiscovered, this, [this](uint8_t robot) { sendTourNow(robot); });
  connect(coordinator_, &Coordinator::ackReceived, this, [this](uint8_t robot, int command, int, int status) {
    if (command == kWaypointsCommand)
      if (const auto t = driving_.find(robot); t != driving_.end() && t->acksPending > 0) --t->acksPending;
    if ((command == kWaypointsCommand || command == kModeCommand) && status != 0)
      report(QStringLiteral("robot %1 refused the %2 command (status %3)")
                 .arg(robot).arg(command == kWaypointsCommand ? QStringLiteral("Waypoints") : QStringLiteral("Mode")).arg(status));
  });
  return failure;
}

void TeamRuntime::attachLink(Link *link) {
  if (recorder_) recorder_->attachLink(link);
}

void TeamRuntime::setStartPose(int robot, double x, double y, double theta) { startPoses_.insert(robot, Eigen::Vector3d(x, y, theta)); }

Eigen::Vector2d TeamRuntime::originAwayFromWalls(const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> &walls) {
  if (walls.empty()) return Eigen::Vector2d::Zero();
  Eigen::Vector2d lo = walls.front().first, hi = lo;
  for (const auto &[a, b] : walls) {
    lo = lo.cwiseMin(a).cwiseMin(b);
    hi = hi.cwiseMax(a).cwiseMax(b);
  }
  Eigen::Vector2d best = (lo + hi) / 2.0;
  double bestClearance = -1.0;
  const double step = std::max((hi - lo).maxCoeff() / 200.0, 0.05);
  for (double x = lo.x(); x <= hi.x(); x += step)
    for (double y = lo.y(); y <= hi.y(); y += step) {
      double clearance = std::numeric_limits<double>::infinity();
      for (const auto &[a, b] : walls) {
        const Eigen::Vector2d d = b - a;
        const double n = d.norm();
        if (n < 1e-9) continue;
        clearance = std::min(clearance, std::abs(d.x() * (y - a.y()) - d.y() * (x - a.x())) / n);
      }
      if (clearance > bestClearance) {
        bestClearance = clearance;
        best = {x, y};
      }
    }
  return best;
}

void TeamRuntime::setPriorMap(slam::PriorMap walls) {
  priorMap_ = std::move(walls);
  if (!worker_) return;  // start() hands it over
  auto inFilterFrame = std::make_shared<const slam::PriorMap>(priorMap_->translated(-mapOrigin_));
  QMetaObject::invokeMethod(worker_, [w = worker_, inFilterFrame] { w->setPriorMap(inFilterFrame); }, Qt::QueuedConnection);
}

void TeamRuntime::useScenario(const Scenario &scenario) {
  if (!scenario.wallsPath.isEmpty()) {
    if (const auto map = maps::readLineMapFile(scenario.wallsPath.toStdString())) {
      const Eigen::Vector2d shift(map->cornerFrameOffset().x, map->cornerFrameOffset().y);
      std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> walls;
      for (const auto &w : map->segments())
        walls.push_back({Eigen::Vector2d(w.start.x, w.start.y) + shift, Eigen::Vector2d(w.end.x, w.end.y) + shift});
      mapOrigin_ = originAwayFromWalls(walls);
      qCInfo(lcRuntime) << "SLAM frame origin at" << mapOrigin_.x() << mapOrigin_.y() << "of the world";
    }
  }
  for (const ScenarioRobot &r : scenario.robots) {
    setStartPose(r.id, r.x, r.y, r.theta);
    if (!r.tour.isEmpty()) setTour(r.id, r.tour);
  }
}

void TeamRuntime::setTour(int robot, const QList<ScenarioWaypoint> &tour) {
  tours_.insert(robot, tour);
  if (coordinator_->robot(uint8_t(robot))) sendTourNow(robot);
}

void TeamRuntime::sendTourNow(int robot) {
  const auto it = tours_.find(robot);
  if (it == tours_.end() || shutDown_) return;
  Tour tour;
  tour.waypoints = *it;
  tours_.erase(it);
  const int count = int(tour.waypoints.size());
  driving_.insert(robot, tour);  // replaces a tour still being driven
  const double now = secondsOf(QDateTime::currentMSecsSinceEpoch());
  const Eigen::Vector3d start = startPoses_.value(robot, Eigen::Vector3d::Zero());
  const Eigen::Vector3d correction = options_.poseCorrection ? correction_.value(robot, start) : start;
  if (!uploadWaypoints(robot, correction, now)) {
    driving_.remove(robot);
    return;
  }
  if (const QString error = coordinator_->sendCommand(uint8_t(robot), QStringLiteral("Mode"), modeInputs(ControlMode::Autonomous));
      !error.isEmpty()) {
    report(QStringLiteral("robot %1 not switched to autonomous: %2").arg(robot).arg(error));
    return;
  }
  qCInfo(lcRuntime) << "robot" << robot << "drives a tour of" << count << "waypoints";
  emit tourSent(robot, count);
}

bool TeamRuntime::uploadWaypoints(int robot, const Eigen::Vector3d &correction, double now) {
  Tour &tour = driving_[robot];
  tour.first = tour.reached;
  QList<ScenarioWaypoint> local;
  for (qsizetype i = tour.first; i < tour.waypoints.size(); ++i) {
    const ScenarioWaypoint &w = tour.waypoints[i];
    const Eigen::Vector3d p = relativePose(correction, Eigen::Vector3d(w.x, w.y, w.theta));
    local.append({p.x(), p.y(), p.z()});
  }
  const std::vector<FieldInputs> packets = waypointPackets(local);
  for (const FieldInputs &packet : packets) {
    if (const QString error = coordinator_->sendCommand(uint8_t(robot), QStringLiteral("Waypoints"), packet); !error.isEmpty()) {
      report(QStringLiteral("robot %1's tour not sent: %2").arg(robot).arg(error));
      return false;
    }
  }
  tour.acksPending = int(packets.size());
  tour.uploadedCount = int(local.size());
  tour.sentAt = now;
  tour.correction = correction;
  ++tour.uploads;
  return true;
}

void TeamRuntime::resendIfCorrectionMoved(int robot, double now) {
  const auto t = driving_.find(robot);
  const auto c = correction_.constFind(robot);
  const auto dr = lastDeadReckoning_.constFind(robot);
  if (!options_.poseCorrection || t == driving_.end() || c == correction_.constEnd() || dr == lastDeadReckoning_.constEnd()) return;
  if (t->finished || t->acksPending > 0 || now - t->sentAt < options_.correctionInterval) return;
  // The change measured where the robot is, not at the odometry frame's origin (far away,
  // a small turn of C would look like a large shift there).
  const Eigen::Vector3d d = relativePose(composePoses(t->correction, *dr), composePoses(*c, *dr));
  if (d.head<2>().norm() < options_.correctionDistance && std::abs(d.z()) < options_.correctionAngle) return;
  if (uploadWaypoints(robot, *c, now)) {
    qCDebug(lcRuntime) << "robot" << robot << "correction moved by" << d.head<2>().norm() << "m" << d.z() << "rad: "
                       << t->waypoints.size() - t->first << "waypoints sent again";
    emit tourResent(robot, int(t->waypoints.size() - t->first));
  }
}

void TeamRuntime::onNavigationReport(const DecodedReport &report) {
  const auto t = driving_.find(report.robot);
  if (t == driving_.end() || t->finished) return;
  const double index = field(report.values, "index"), count = field(report.values, "count");
  if (!std::isfinite(index) || !std::isfinite(count)) return;
  const double now = secondsOf(report.receivedAtMs);
  if (t->acksPending > 0) {
    // Still the previous list's reports, unless the robot sends no Acks at all.
    if (now - t->sentAt < 3.0 || int(count) != t->uploadedCount) return;
    t->acksPending = 0;
  }
  if (int(count) != t->uploadedCount) return;  // someone else's list (the waypoint panel): not ours to follow
  const int reached = std::min(t->first + int(index), int(t->waypoints.size()));
  for (int k = t->reached; k < reached; ++k) emit waypointReached(report.robot, k, now);
  t->reached = std::max(t->reached, reached);
  if (t->reached >= t->waypoints.size()) {
    t->finished = true;
    qCInfo(lcRuntime) << "robot" << report.robot << "finished its tour after" << t->uploads << "uploads";
  }
}

void TeamRuntime::onReport(const DecodedReport &report) {
  if (!worker_ || !report.packetLayout) return;
  if (report.packetLayout->name == "WaypointNavigationData") {
    onNavigationReport(report);
    return;
  }
  if (report.packetLayout->name != "DeadReckoningData") return;
  const int robot = report.robot;
  const Eigen::Vector3d dr(field(report.values, "x"), field(report.values, "y"), field(report.values, "theta"));
  const double t = secondsOf(report.receivedAtMs);
  const auto start = startPoses_.constFind(robot);
  const Eigen::Vector3d origin = start != startPoses_.constEnd() ? *start : Eigen::Vector3d::Zero();
  if (!joined_.value(robot) && dr.allFinite()) {
    joined_.insert(robot, true);
    const Eigen::Vector3d pose = composePoses(origin, dr) - Eigen::Vector3d(mapOrigin_.x(), mapOrigin_.y(), 0.0);
    QMetaObject::invokeMethod(worker_, [w = worker_, robot, pose, t] { w->addRobot(robot, pose.x(), pose.y(), pose.z(), t); },
                              Qt::QueuedConnection);
  }
  if (dr.allFinite()) lastDeadReckoning_.insert(robot, dr);
  if (options_.keepTrajectories && dr.allFinite()) drTrack_[robot].push_back({t, composePoses(origin, dr), Eigen::Matrix3d::Zero()});
  QMetaObject::invokeMethod(worker_, [w = worker_, fed = fedToSlam_, robot, dr, t] {
    if (dr.allFinite()) (*fed)[robot] = dr;
    w->deadReckoning(robot, dr.x(), dr.y(), dr.z(), t);
  }, Qt::QueuedConnection);
}

std::optional<Eigen::Vector3d> TeamRuntime::odometryCorrection(int robot) const {
  if (const auto c = correction_.constFind(robot); c != correction_.constEnd()) return *c;
  if (const auto s = startPoses_.constFind(robot); s != startPoses_.constEnd()) return *s;
  return std::nullopt;
}

std::optional<Eigen::Vector3d> TeamRuntime::correctedPose(int robot) const {
  const auto c = odometryCorrection(robot);
  const auto dr = lastDeadReckoning_.constFind(robot);
  if (!c || dr == lastDeadReckoning_.constEnd()) return std::nullopt;
  return composePoses(*c, *dr);
}

std::optional<Eigen::Vector3d> TeamRuntime::uncorrectedPose(int robot) const {
  const auto dr = lastDeadReckoning_.constFind(robot);
  if (dr == lastDeadReckoning_.constEnd()) return std::nullopt;
  return composePoses(startPoses_.value(robot, Eigen::Vector3d::Zero()), *dr);
}

TourProgress TeamRuntime::tourProgress(int robot) const {
  TourProgress p;
  if (const auto t = driving_.constFind(robot); t != driving_.constEnd()) {
    p.waypoints = int(t->waypoints.size());
    p.reached = t->reached;
    p.uploads = t->uploads;
    p.finished = t->finished;
  } else if (const auto w = tours_.constFind(robot); w != tours_.constEnd()) {
    p.waypoints = int(w->size());
  }
  return p;
}

void TeamRuntime::onLaserScan(const LaserScan &scan) {
  if (!worker_) return;
  LaserScan copy = scan;
  copy.receivedAt = scan.receivedAt - originMs_ / 1000.0;
  QMetaObject::invokeMethod(worker_, [w = worker_, copy] { w->laserScan(copy); }, Qt::QueuedConnection);
}

void TeamRuntime::onDepthCloud(const DepthCloud &cloud) {
  if (!worker_) return;
  DepthCloud copy = cloud;
  copy.receivedAt = cloud.receivedAt - originMs_ / 1000.0;
  QMetaObject::invokeMethod(worker_, [w = worker_, copy] { w->depthCloud(copy); }, Qt::QueuedConnection);
}

void TeamRuntime::onRangeBearing(const RangeBearingSightings &sightings) {
  if (!worker_) return;
  RangeBearingSightings copy = sightings;
  copy.receivedAt = sightings.receivedAt - originMs_ / 1000.0;
  QMetaObject::invokeMethod(worker_, [w = worker_, copy] { w->rangeBearing(copy); }, Qt::QueuedConnection);
}

void TeamRuntime::onSnapshot(const slam::SlamSnapshot &filterFrame, const std::map<int, Eigen::Vector3d> &fedDeadReckoning) {
  // Into the world frame: translate by the map origin; a line's ρ grows by the origin's
  // projection on its normal, which also couples ρ with α in the covariance.
  slam::SlamSnapshot snapshot = filterFrame;
  const Eigen::Vector2d o = mapOrigin_;
  if (!o.isZero()) {
    for (auto &r : snapshot.robots) r.pose.head<2>() += o;
    for (auto &p : snapshot.points) p.position += o;
    for (auto &l : snapshot.lines) {
      const double alpha = l.params(1);
      double rho = l.params(0) + o.x() * std::cos(alpha) + o.y() * std::sin(alpha);
      Eigen::Matrix2d J;
      J << 1.0, -o.x() * std::sin(alpha) + o.y() * std::cos(alpha), 0.0, 1.0;
      double a = alpha;
      if (rho < 0) {  // keep ρ ≥ 0: the same line with the opposite normal
        rho = -rho;
        a = slam::normaliseAngle(alpha + M_PI);
        J.row(0) *= -1.0;
      }
      l.params = Eigen::Vector2d(rho, a);
      l.covariance = J * l.covariance * J.transpose();
      l.segment.a += o;
      l.segment.b += o;
    }
    // Planes (depth camera): ρ grows by the origin's projection on the normal
    // n = (cos θ sin φ, sin θ sin φ, cos φ); the boundary moves with the origin.
    for (auto &p : snapshot.planes) {
      const double th = p.params(1), ph = p.params(2);
      const double along = o.x() * std::cos(th) + o.y() * std::sin(th);
      double rho = p.params(0) + std::sin(ph) * along;
      Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
      J(0, 1) = std::sin(ph) * (-o.x() * std::sin(th) + o.y() * std::cos(th));
      J(0, 2) = std::cos(ph) * along;
      double t = th, f = ph;
      if (rho < 0) {  // keep ρ ≥ 0: the same plane with the opposite normal
        rho = -rho;
        t = slam::normaliseAngle(th + M_PI);
        f = M_PI - ph;
        J.row(0) *= -1.0;
        J.row(2) *= -1.0;
      }
      p.params = Eigen::Vector3d(rho, t, f);
      p.covariance = J * p.covariance * J.transpose();
      for (auto &b : p.boundary) b.head<2>() += o;
    }
  }
  if (options_.keepTrajectories)
    for (const auto &r : snapshot.robots) {
      auto &track = slamTrack_[r.id];
      if (track.empty() || snapshot.time > track.back().time) track.push_back({snapshot.time, r.pose, r.covariance});
    }
  // The map→odometry correction: the SLAM pose ⊖ the dead-reckoning pose it was predicted from.
  const double now = secondsOf(QDateTime::currentMSecsSinceEpoch());
  for (const auto &r : snapshot.robots)
    if (const auto d = fedDeadReckoning.find(r.id); d != fedDeadReckoning.end() && r.pose.allFinite()) {
      correction_.insert(r.id, composePoses(r.pose, invertPose(d->second)));
      resendIfCorrectionMoved(r.id, now);
    }
  latest_ = snapshot;
  emit snapshotReady(snapshot);
}

void TeamRuntime::shutDown() {
  if (shutDown_) return;
  shutDown_ = true;
  disconnect(coordinator_, nullptr, this, nullptr);
  if (worker_ && slamThread_) {
    // Everything queued before this runs first; the last snapshot is then delivered below.
    SlamWorkerCounters counters;
    QMetaObject::invokeMethod(worker_, [w = worker_, &counters] {
      w->publishNow();
      counters = w->counters();
    }, Qt::BlockingQueuedConnection);
    finalCounters_ = counters;
    slamThread_->quit();
    slamThread_->wait();
    worker_ = nullptr;
    QCoreApplication::sendPostedEvents(this, QEvent::MetaCall);  // the snapshots still queued for us
  }
  if (recorder_) {
    recorder_->end();
    disconnect(recorder_.get(), nullptr, this, nullptr);
  }
  if (writer_ && !writer_->flush(10000)) qCWarning(lcRuntime) << "the database writer could not write everything before the end";
  recorder_.reset();
  if (writer_) {
    const WriterStatistics w = writer_->statistics();
    finalRowsWritten_ = w.writtenRows;
    finalRowsRefused_ = w.rejectedRows;
  }
  writer_.reset();  // writes what is left and stops its thread
  recording_ = false;
}

TeamRuntimeStatus TeamRuntime::status() const {
  TeamRuntimeStatus s;
  s.recording = recording_;
  s.sessionId = sessionId_;
  s.database = store_.describe();
  if (writer_) {
    const WriterStatistics w = writer_->statistics();
    s.rowsWritten = w.writtenRows;
    s.rowsQueued = w.queuedRows + w.inFlightRows;
    s.rowsRefused = w.rejectedRows;
  } else {
    s.rowsWritten = finalRowsWritten_;
    s.rowsRefused = finalRowsRefused_;
  }
  s.slamRunning = worker_ != nullptr;
  if (latest_) {
    s.slamRobots = int(latest_->robots.size());
    s.lineFeatures = int(latest_->lines.size());
    s.pointFeatures = int(latest_->points.size());
    s.tentativeFeatures = latest_->tentativeFeatures;
    s.slamTime = latest_->time;
  }
  s.problems = problems_;
  s.lastProblem = lastProblem_;
  for (auto it = correction_.constBegin(); it != correction_.constEnd(); ++it) {
    const auto a = correctedPose(it.key()), b = uncorrectedPose(it.key());
    if (a && b) s.corrections[it.key()] = Eigen::Vector3d(a->x() - b->x(), a->y() - b->y(), slam::normaliseAngle(a->z() - b->z()));
  }
  return s;
}

}  // namespace cairn::console
