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
// Waypoint tours are given in the world frame and sent in the robot's odometry frame
// (start⁻¹ ⊕ waypoint) with the Mode command "autonomous", as soon as the robot is heard.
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

// Not included: coordinator.h declares the LaserScan meta-type, which must come before any
// moc code that uses it (slam_worker's), and moc compiles this header after that one.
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
  /// The point of the walls' bounding box farthest from every wall's infinite line.
  static Eigen::Vector2d originAwayFromWalls(const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> &walls);
  /// The scenario's start poses and tours, and a map origin away from its walls.
  void useScenario(const Scenario &scenario);
  /// Sends the tour (world frame) when the robot is heard, or now if it is already known.
  void setTour(int robot, const QList<ScenarioWaypoint> &tour);
  /// Stops everything in order; safe to call twice.
  void shutDown();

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

 private:
  void onReport(const DecodedReport &report);
  void onLaserScan(const LaserScan &scan);
  void onSnapshot(const slam::SlamSnapshot &filterFrame);
  void sendTourNow(int robot);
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
  qint64 sessionId_ = 0;
  QHash<int, Eigen::Vector3d> startPoses_;
  QHash<int, QList<ScenarioWaypoint>> tours_;   ///< not sent yet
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
