#pragma once
// The team's headless back end, shared by the console window and `cairn run`: the SLAM
// worker on its own thread fed from the Coordinator's decoded reports, and the session
// recorder writing raw packets and reports to the team database on the writer's thread.
// The mapping of report fields onto SLAM calls lives here only: a DeadReckoningData report
// (x, y, θ in the robot's own odometry frame) predicts that robot; a reassembled laser
// scan updates the map. A robot joins SLAM at its first dead-reckoning report, at the
// start pose given by setStartPose() composed with that report (the odometry frame
// starts at the true start pose on boot), or, without a start pose, at the report's pose.
// All times given to SLAM are seconds since start() on the console's clock (the time a
// report was received), so odometry and scans share one clock.
//
// The filter's own frame is the world frame shifted by a map origin (setMapOrigin; for a
// scenario, the point of the world farthest from every wall's line): a line through the
// frame's origin has ρ ≈ 0, where its Hessian normal flips and one wall becomes two
// features. Snapshots are turned back into the world frame before anyone sees them.
//
// Waypoint tours are given in the world frame and sent in the robot's odometry frame with
// the Mode command "autonomous", as soon as the robot is heard. The firmware's waypoint
// controller steers by dead reckoning, which drifts with every systematic wheel error; so
// the runtime keeps each robot's map→odometry correction C = S ⊕ D⁻¹ (the odometry frame's
// pose in the world: SLAM pose S ⊖ the dead-reckoning pose D it was estimated from; the
// start pose until the first snapshot) and sends the waypoints as C⁻¹ ⊕ waypoint. When C
// moves the robot's corrected pose by more than correctionDistance / correctionAngle from
// the C the robot's list was made with, the tour's remaining waypoints are uploaded again
// (a new Waypoints list replaces the firmware's), at most once per correctionInterval.
// Which waypoint the robot is on comes from its WaypointNavigationData reports (index
// into the list last uploaded; reports until that upload's Ack belong to the old list).
// The D a snapshot was estimated from is the last one handed to the SLAM thread before the
// snapshot was taken, recorded on that thread, so the pairing is exact.
//
// Thread affinity: the Coordinator's thread (the GUI thread in the console). The SLAM
// worker and the report writer run on threads of their own; snapshotReady carries a copy.
// shutDown() stops in order: no more feeding, SLAM thread stopped (its last snapshot
// delivered), session ended, writer flushed.

#include "scenario.h"
#include "slam_worker.h"

#include "SlamSnapshot.h"
#include "protocol/payload_codec.h"
#include "store/store_settings.h"

#include <QElapsedTimer>
#include <QHash>
#include <QObject>
#include <QString>

#include <Eigen/Core>

#include <map>
#include <utility>
#include <memory>
#include <optional>
#include <vector>

class QThread;

namespace cairn {
class Coordinator;
class Link;
class ReportWriter;
class SessionRecorder;
struct DecodedReport;
struct LaserScan;
}  // namespace cairn

namespace cairn::console {

struct TeamRuntimeOptions {
  QString databaseUri;          ///< StoreSettings::fromUri syntax; empty: the default SQLite file
  bool record = true;           ///< false: no database at all
  QString sessionName;          ///< empty: "live <date time>"
  QString sessionSource = QStringLiteral("live");
  SlamWorkerOptions slam;
  bool keepTrajectories = false;  ///< remember every SLAM and dead-reckoning pose (for `cairn run`)
  bool poseCorrection = true;     ///< false: tours stay in the odometry frame of the start pose
  double correctionDistance = 0.05;            ///< [m] re-send when the correction moves the robot this much …
  double correctionAngle = 2.0 * 3.14159265358979323846 / 180.0;  ///< [rad] … or turns it this much
  double correctionInterval = 1.0;             ///< [s] between two uploads of one robot at least
};

/// How far a robot is along its tour; a plain copy.
struct TourProgress {
  int waypoints = 0;     ///< in the tour (world frame)
  int reached = 0;       ///< waypoints the robot reported done
  int uploads = 0;       ///< Waypoints lists sent (the first one included)
  bool finished = false;
};

/// A pose with its time (seconds since start()) and covariance, world frame.
struct TimedPose {
  double time = 0.0;
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// For a status line; a plain copy.
struct TeamRuntimeStatus {
  bool recording = false;
  qint64 sessionId = 0;
  QString database;             ///< describe() of the store, no password
  quint64 rowsWritten = 0;
  quint64 rowsQueued = 0;
  quint64 rowsRefused = 0;      ///< by a full writer queue
  bool slamRunning = false;
  int slamRobots = 0;
  int lineFeatures = 0;
  int pointFeatures = 0;
  int tentativeFeatures = 0;
  double slamTime = 0.0;        ///< data time of the last snapshot
  int problems = 0;
  QString lastProblem;
  /// Per robot: the corrected pose minus the pose dead reckoning alone gives (dx, dy [m], dθ [rad]).
  std::map<int, Eigen::Vector3d> corrections;
  QString summary() const;      ///< "session 3 · 1 234 rows · SLAM 2 robots, 31 lines · 0 problems"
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
  /// Robot `robot` joins SLAM at this world pose (x, y [m], θ [rad]) at its first report.
  void setStartPose(int robot, double x, double y, double theta);
  /// Where the filter's frame origin lies in the world frame (see above); call before start().
  void setMapOrigin(double x, double y) { mapOrigin_ = Eigen::Vector2d(x, y); }
  Eigen::Vector2d mapOrigin() const { return mapOrigin_; }
  /// Localization mode: the team is localized against these walls (world frame) instead of
  /// mapping. Call after useScenario() (which may move the map origin), before or after start().
  void setPriorMap(slam::PriorMap walls);
  /// The point of the walls' bounding box farthest from every wall's infinite line.
  static Eigen::Vector2d originAwayFromWalls(const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> &walls);
  /// The scenario's start poses and tours, and a map origin away from its walls.
  void useScenario(const Scenario &scenario);
  /// Sends the tour (world frame) when the robot is heard, or now if it is already known.
  void setTour(int robot, const QList<ScenarioWaypoint> &tour);
  /// Stops everything in order; safe to call twice.
  void shutDown();

  /// The map→odometry correction C (the odometry frame's pose in the world) the runtime
  /// holds for the robot: the start pose before SLAM has seen the robot; none if unknown.
  std::optional<Eigen::Vector3d> odometryCorrection(int robot) const;
  /// The robot's last dead-reckoning pose put into the world frame by C, and by the start
  /// pose only (what the robot would believe without correction).
  std::optional<Eigen::Vector3d> correctedPose(int robot) const;
  std::optional<Eigen::Vector3d> uncorrectedPose(int robot) const;
  TourProgress tourProgress(int robot) const;

  TeamRuntimeStatus status() const;
  const std::optional<slam::SlamSnapshot> &latestSnapshot() const { return latest_; }
  /// Valid after shutDown(): what the worker counted.
  const SlamWorkerCounters &slamCounters() const { return finalCounters_; }
  /// Epoch seconds of time 0 (start()).
  double timeOrigin() const { return originMs_ / 1000.0; }
  /// With keepTrajectories: SLAM pose estimates per robot (one per snapshot) and the
  /// dead-reckoning poses put into the world frame by the start pose.
  const std::map<int, std::vector<TimedPose>> &slamTrajectories() const { return slamTrack_; }
  const std::map<int, std::vector<TimedPose>> &deadReckoningTrajectories() const { return drTrack_; }
  SessionRecorder *recorder() const { return recorder_.get(); }
  ReportWriter *writer() const { return writer_.get(); }

 signals:
  void snapshotReady(const cairn::slam::SlamSnapshot &snapshot);
  /// Something a person may need to act on (database, SLAM, a refused tour).
  void problem(const QString &message);
  /// A robot took its tour and the autonomous mode.
  void tourSent(int robot, int waypoints);
  /// The robot reported waypoint `index` of its tour (world-frame tour numbering) done at `time`.
  void waypointReached(int robot, int index, double time);
  /// The remaining waypoints went out again, moved by a changed correction.
  void tourResent(int robot, int remaining);

 private:
  void onReport(const DecodedReport &report);
  void onLaserScan(const LaserScan &scan);
  void onDepthCloud(const DepthCloud &cloud);
  void onRangeBearing(const RangeBearingSightings &sightings);
  void onSnapshot(const slam::SlamSnapshot &filterFrame, const std::map<int, Eigen::Vector3d> &fedDeadReckoning);
  void onNavigationReport(const DecodedReport &report);
  void sendTourNow(int robot);
  /// Uploads tour[first…] in the odometry frame of `correction`; false (and a problem) on failure.
  bool uploadWaypoints(int robot, const Eigen::Vector3d &correction, double now);
  void resendIfCorrectionMoved(int robot, double now);
  void report(const QString &message);
  double secondsOf(qint64 epochMs) const { return (epochMs - originMs_) / 1000.0; }

  Coordinator *coordinator_;
  TeamRuntimeOptions options_;
  std::unique_ptr<ReportWriter> writer_;
  std::unique_ptr<SessionRecorder> recorder_;
  StoreSettings store_;
  QThread *slamThread_ = nullptr;
  SlamWorker *worker_ = nullptr;  ///< lives on slamThread_, deleted there
  qint64 originMs_ = 0;
  Eigen::Vector2d mapOrigin_ = Eigen::Vector2d::Zero();
  std::optional<slam::PriorMap> priorMap_;  ///< world frame
  qint64 sessionId_ = 0;
  QHash<int, Eigen::Vector3d> startPoses_;
  QHash<int, QList<ScenarioWaypoint>> tours_;   ///< not sent yet
  struct Tour {
    QList<ScenarioWaypoint> waypoints;   ///< world frame
    int first = 0;                       ///< tour index of the robot's list[0]
    int reached = 0;                     ///< tour waypoints done
    int uploads = 0;
    int acksPending = 0;                 ///< Waypoints packets of the last upload not acknowledged yet
    int uploadedCount = 0;               ///< length of the list last uploaded
    double sentAt = -1e9;                ///< [s] of the last upload
    Eigen::Vector3d correction = Eigen::Vector3d::Zero();  ///< C the last upload was made with
    bool finished = false;
  };
  QHash<int, Tour> driving_;                    ///< tours sent, by robot
  QHash<int, Eigen::Vector3d> correction_;      ///< C per robot, once SLAM has estimated it
  QHash<int, Eigen::Vector3d> lastDeadReckoning_;  ///< raw, odometry frame
  /// The last dead-reckoning pose handed to the SLAM worker per robot: written and read on the
  /// SLAM thread only (in the call that feeds the worker and in the snapshot's emission).
  std::shared_ptr<std::map<int, Eigen::Vector3d>> fedToSlam_ = std::make_shared<std::map<int, Eigen::Vector3d>>();
  QHash<int, bool> joined_;
  std::optional<slam::SlamSnapshot> latest_;
  SlamWorkerCounters finalCounters_;
  quint64 finalRowsWritten_ = 0, finalRowsRefused_ = 0;  ///< the writer's, kept after shutDown()
  std::map<int, std::vector<TimedPose>> slamTrack_, drTrack_;
  int problems_ = 0;
  QString lastProblem_;
  bool recording_ = false;
  bool started_ = false;
  bool shutDown_ = false;
};

}  // namespace cairn::console
