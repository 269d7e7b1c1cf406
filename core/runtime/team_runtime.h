#pragma once
// The team's headless runtime, shared by the console window, `cairn run` and (later) the
// control center: three parts with one job each, wired to one Coordinator —
//   SlamFeed          reports → the SLAM thread; snapshots back in the world frame
//   TourController    the one sender of tours and modes, steering by the corrected pose
//   RecordingSession  the session recorded to the team database on the writer's thread
//   SlamRecording     SLAM's poses (decimated) and map snapshots into that session
// and the choice of the map origin from a scenario's walls (map_frame.h). Each part's header
// says how it works.
//
// Thread affinity: the Coordinator's thread (the GUI thread in the console). The SLAM
// worker and the report writer run on threads of their own; snapshotReady carries a copy.
// shutDown() stops in order: no more commands or feeding, SLAM thread stopped (its last
// snapshot delivered), session ended, writer flushed.

#include "runtime/recording_session.h"
#include "runtime/scenario.h"
#include "runtime/slam_feed.h"
#include "runtime/slam_recording.h"
#include "fleet/robot_definition.h"
#include "runtime/team_grid.h"
#include "runtime/tour_controller.h"

#include "slam/slam_snapshot.h"

#include <Eigen/Core>

#include <memory>

namespace cairn {
struct OperatorAction;  // recording/session_recorder.h
}  // namespace cairn

namespace cairn::runtime {

struct TeamRuntimeOptions {
  QString databaseUri;  ///< StoreSettings::fromUri syntax; empty: the default SQLite file
  bool record = true;   ///< false: no database at all
  QString sessionName;  ///< empty: "live <date time>"
  QString sessionSource = QStringLiteral("live");
  QString coordinator;  ///< RecordingOptions::coordinator: who wrote the session
  SlamWorkerOptions slam;
  /// SLAM's motion input per robot: its wheel dead reckoning, or wheels + gyro + compass
  /// fused (pose_fusion_feed.h) for a robot that sends ImuData (the others stay on wheels).
  MotionSource motion = MotionSource::Wheels;
  /// What times the reports for SLAM (slam_feed.h): the robot's clock where it sends one.
  ReportTiming timing = ReportTiming::Device;
  bool keepTrajectories = false;     ///< remember every SLAM and dead-reckoning pose (for `cairn run`)
  bool poseCorrection = true;        ///< false: tours stay in the odometry frame of the start pose
  double correctionDistance = 0.05;  ///< [m] re-send when the correction moves the robot this much …
  double correctionAngle = 2.0 * 3.14159265358979323846 / 180.0;  ///< [rad] … or turns it this much
  double correctionInterval = 1.0;                                ///< [s] between two uploads of one robot at least
  TeamGridOptions grid;               ///< the online occupancy grid's cells and extent (a scenario sets the extent)
  double estimateRateHz = 10.0;       ///< [Hz] SLAM poses per robot into estimated_poses; 0: none
  double mapSnapshotInterval = 10.0;  ///< [s] between map snapshots (map_snapshots); 0: only the final one
};

/// For a status line; a plain copy.
struct TeamRuntimeStatus {
  bool recording = false;
  qint64 sessionId = 0;
  QString database;  ///< describe() of the store, no password
  quint64 rowsWritten = 0;
  quint64 rowsQueued = 0;
  quint64 rowsRefused = 0;  ///< by a full writer queue
  quint64 rowsLost = 0;     ///< accepted but never written (disk full, server gone): see RecordingCounters
  bool slamRunning = false;
  int slamRobots = 0;
  int lineFeatures = 0;
  int pointFeatures = 0;
  int tentativeFeatures = 0;
  double slamTime = 0.0;  ///< data time of the last snapshot
  int problems = 0;
  QString lastProblem;
  /// Per robot: the corrected pose minus the pose dead reckoning alone gives (dx, dy [m], dθ [rad]).
  std::map<int, Eigen::Vector3d> corrections;
  QString summary() const;  ///< "session 3 · 1 234 rows · SLAM 2 robots, 31 lines · 0 problems"
};

class TeamRuntime : public QObject {
  Q_OBJECT
 public:
  TeamRuntime(Coordinator *coordinator, TeamRuntimeOptions options = {}, QObject *parent = nullptr);
  ~TeamRuntime() override;  ///< shutDown()

  /// Opens the database and begins the session (when recording), starts the SLAM thread.
  /// Returns what failed, empty when all is well; SLAM runs even when the database fails.
  QString start();
  /// Records this link's raw packets too.
  void attachLink(Link *link);
  /// Range-bearing subjects that are robots of the team (SlamFeed::setRobotSubjects).
  void setRobotSubjects(const QHash<int, int> &subjects);
  /// Where robot `robot` carries its laser (x, y [m], yaw [rad] in the robot frame): its
  /// scans reach SLAM and the online grid from there. The centre until set.
  void setLaserMount(int robot, const Eigen::Vector3d &mount);
  /// Every sensor mount of the robot's definition (wizard, team database) where SLAM and
  /// the grid use it: laser (SLAM and grid), depth_camera and range_bearing (SLAM),
  /// ultrasonic and infrared rings (grid). The first sensor of a type counts; the rest of
  /// the types are used by neither. Takes effect from the robot's next report, also while
  /// running (an edit in the wizard).
  void setSensorMounts(int robot, const QList<SensorDefinition> &sensors);
  /// Robot `robot` joins SLAM at this world pose (x, y [m], θ [rad]) at its first report.
  void setStartPose(int robot, double x, double y, double theta);
  /// Where the filter's frame origin lies in the world frame (map_frame.h); call before start().
  void setMapOrigin(double x, double y) { slam_->setMapOrigin(Eigen::Vector2d(x, y)); }
  Eigen::Vector2d mapOrigin() const { return slam_->mapOrigin(); }
  /// Localization mode: the team is localized against these walls (world frame) instead of
  /// mapping. Call after useScenario() (which may move the map origin), before or after start().
  void setPriorMap(slam::PriorMap walls) { slam_->setPriorMap(std::move(walls)); }
  /// The scenario's start poses and tours, and a map origin away from its walls.
  void useScenario(const Scenario &scenario);
  /// Sends the tour (world frame) with the autonomous mode when the robot is heard, or now.
  void setTour(int robot, const QList<ScenarioWaypoint> &tour) { tours_->setTour(robot, tour); }
  /// Stops everything in order; safe to call twice.
  void shutDown();

  /// The one sender of tours and modes (the Waypoints tab and the map editor use it too).
  TourController *tours() const { return tours_; }
  const SlamFeed *slamFeed() const { return slam_; }
  std::optional<Eigen::Vector3d> odometryCorrection(int robot) const { return tours_->odometryCorrection(robot); }
  std::optional<Eigen::Vector3d> correctedPose(int robot) const { return tours_->correctedPose(robot); }
  std::optional<Eigen::Vector3d> uncorrectedPose(int robot) const { return tours_->uncorrectedPose(robot); }
  TourProgress tourProgress(int robot) const { return tours_->tourProgress(robot); }
  /// How far SLAM moves the robot from where its dead reckoning alone puts it: the corrected
  /// pose minus the uncorrected one (dx, dy [m], dθ [rad]); none before SLAM's first correction.
  std::optional<Eigen::Vector3d> mapCorrection(int robot) const;

  TeamRuntimeStatus status() const;
  const std::optional<slam::SlamSnapshot> &latestSnapshot() const { return slam_->latestSnapshot(); }
  /// Valid after shutDown(): what the worker counted.
  const SlamWorkerCounters &slamCounters() const { return slam_->counters(); }
  /// Calls queued for the SLAM thread (SlamFeed::backlog).
  std::shared_ptr<const std::atomic<int>> slamBacklog() const { return slam_->backlog(); }
  /// Epoch seconds of time 0 (start()).
  double timeOrigin() const { return originMs_ / 1000.0; }
  /// With keepTrajectories: SLAM pose estimates per robot (one per snapshot) and the
  /// dead-reckoning poses put into the world frame by the start pose.
  const std::map<int, std::vector<TimedPose>> &slamTrajectories() const { return slam_->slamTrajectories(); }
  const std::map<int, std::vector<TimedPose>> &deadReckoningTrajectories() const { return slam_->deadReckoningTrajectories(); }
  MotionSource motionSource() const { return slam_->motionSource(); }
  /// Whether the robot's motion input went through the pose-fusion filter (Fused and ImuData seen).
  bool fusedRobot(int robot) const { return slam_->fusedRobot(robot); }
  /// The pose-fusion adapter with every robot's filter (it runs with Wheels too).
  const PoseFusionFeed *poseFusion() const { return slam_->poseFusion(); }
  /// The team's online occupancy grid, fed by every range sensor at the corrected poses.
  TeamGrid *grid() const { return grid_; }
  SessionRecorder *recorder() const { return recording_->recorder(); }
  /// A confirmed hazardous command into the session (operator_actions), through the writer.
  /// False when not recording, or when the recorder does not take it (a replayed robot, …).
  bool recordOperatorAction(const OperatorAction &action);
  /// What of SLAM's estimates went to the recorder.
  const SlamRecordingCounters &slamRecordingCounters() const { return slamRecording_->counters(); }
  ReportWriter *writer() const { return recording_->writer(); }

 signals:
  void snapshotReady(const cairn::slam::SlamSnapshot &snapshot);
  /// Something a person may need to act on (database, SLAM, a refused tour).
  void problem(const QString &message);
  /// A robot took its tour and the autonomous mode.
  void tourSent(int robot, int waypoints);
  /// The robot reported waypoint `index` of its tour (world-frame numbering) done at `time`.
  void waypointReached(int robot, int index, double time);
  /// The remaining waypoints went out again, moved by a changed correction.
  void tourResent(int robot, int remaining);

 private:
  void report(const QString &message);

  Coordinator *coordinator_;
  TeamRuntimeOptions options_;
  SlamFeed *slam_;
  TourController *tours_;
  RecordingSession *recording_;
  TeamGrid *grid_;
  std::unique_ptr<SlamRecording> slamRecording_;
  qint64 originMs_ = 0;
  int problems_ = 0;
  QString lastProblem_;
  bool started_ = false;
  bool shutDown_ = false;
};

}  // namespace cairn::runtime
