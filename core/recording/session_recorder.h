#pragma once
// Records a live session (issue 3): every raw packet of the attached links, and every
// decoded report mapped by its layout name onto the sensor tables as their descriptions
// say (store/sensor_tables.h: DeadReckoningData → odometry + encoders, CompassData →
// compass, …; laser scans and depth clouds as the coordinator reassembles them). A report
// no table takes is kept in generic_reports with its decoded fields (and in raw_packets). Rows go to a ReportWriter, never to the
// disk from here. SLAM's estimates come in through recordEstimatedPoses and recordMapSnapshots
// (the runtime decimates them, runtime/slam_recording.h), the operator's confirmed hazardous
// commands through recordOperatorAction (operator_actions). A robot of the team (team_robots) is recorded under its own robots
// row; replay links are not recorded again (SessionRecorderOptions::recordReplays). Thread affinity: the thread that created it
// (the coordinator's). The catalog connection (robots, sensors, the session's end) is reopened when a call on it fails, so a
// database server that went away and came back is used again; a report whose robot cannot be added is counted (unrecordedRows),
// not written robot-less.

#include "links/link.h"
#include "store/catalog.h"
#include "store/report_writer.h"
#include "store/store_connection.h"
#include "team/coordinator.h"

#include <QHash>
#include <QObject>
#include <QPointer>
#include <QSet>

#include <functional>
#include <memory>

namespace cairn {

struct SessionRecorderOptions {
  double speedOfSound = 343.0;  ///< m/s: ultrasonic echo times become ranges (SPEC §3)
  bool recordRawPackets = true;
  /// Record what replay links deliver as well (a test copying a session); the console
  /// does not: a replayed session is in the database already.
  bool recordReplays = false;
};

/// One robot's pose as an estimator (SLAM) gave it, for estimated_poses.
struct EstimatedPose {
  int robot = 0;     ///< network ID
  double timeS = 0;  ///< seconds since the Unix epoch
  double x = 0, y = 0, theta = 0;
  std::vector<float> covariance;  ///< 3×3 row-major (x, y, θ), empty when unknown
};

/// The pose-fusion filter's state for one robot at one instant (issue 16): its pose (world
/// frame) → estimated_poses (source pose_fusion), its sensor-error estimates → pose_fusion.
struct PoseFusionEstimate {
  EstimatedPose pose;
  std::vector<double> errors;  ///< pose_fusion's columns in order: value, σ, value, σ, …
};

/// A hazardous command an operator confirmed, for operator_actions (issue 21).
struct OperatorAction {
  int robot = 0;     ///< network ID
  double timeS = 0;  ///< seconds since the Unix epoch
  QString operatorName;
  QString command;
  QString hazard;
  QString outcome;  ///< "sent", or why it was not sent
};

struct SessionRecorderStatistics {
  quint64 rawPackets = 0;
  quint64 mappedReports = 0;    ///< reports stored in a sensor table
  quint64 unmappedReports = 0;  ///< reports no sensor table takes, stored in generic_reports
  quint64 laserScans = 0;
  quint64 pointClouds = 0;      ///< depth clouds stored in point_clouds
  quint64 estimatedPoses = 0;   ///< rows for estimated_poses
  quint64 mapSnapshots = 0;     ///< rows for map_snapshots
  quint64 operatorActions = 0;  ///< rows for operator_actions
  quint64 refusedRows = 0;      ///< the writer's queue was full
  /// Not handed to the writer: the robot could not be added to the catalog (the database
  /// unreachable when it was first heard). Counted, never a row that no robot owns.
  quint64 unrecordedRows = 0;
};

class SessionRecorder : public QObject {
  Q_OBJECT
 public:
  SessionRecorder(StoreSettings settings, ReportWriter *writer, SessionRecorderOptions options = {}, QObject *parent = nullptr);
  ~SessionRecorder() override;

  /// Opens the catalog connection and creates the session. Returns an error message.
  QString begin(const QString &sessionName, const QString &source = QStringLiteral("live"));
  /// Marks the session ended; the writer keeps writing what it holds. Returns what failed
  /// (also emitted as recordingError), empty when the end is recorded.
  QString end();
  qint64 sessionId() const { return sessionId_; }

  void attachCoordinator(Coordinator *coordinator);
  void attachLink(Link *link);
  const SessionRecorderStatistics &statistics() const { return stats_; }
  /// False for a robot of a replay link (its session is in the database already).
  bool recordsRobot(int networkId) const { return sessionId_ && !fromReplay(static_cast<uint8_t>(networkId)); }

 public slots:
  void recordPackets(const QString &linkName, const QList<cairn::ReceivedPacket> &packets);
  void recordReport(const cairn::DecodedReport &report);
  void recordLaserScan(const cairn::LaserScan &scan);
  /// A reassembled depth cloud → point_clouds (camera frame, as sent; sensor depth_camera).
  void recordDepthCloud(const cairn::DepthCloud &cloud);
  /// An estimator's poses → estimated_poses, one batch (robots of replay links left out).
  void recordEstimatedPoses(const std::vector<cairn::EstimatedPose> &poses, const QString &source = QStringLiteral("ekf"));
  /// The filters' estimates → estimated_poses and pose_fusion, one batch (replay robots left out).
  void recordPoseFusion(const std::vector<cairn::PoseFusionEstimate> &estimates);
  /// Rows for map_snapshots, one batch; the session is filled in here.
  void recordMapSnapshots(std::vector<cairn::MapSnapshotRow> rows);
  /// A confirmed hazardous command → operator_actions, through the writer like every row.
  /// False when it is not recorded: no session, a robot of a replay link, a robot the
  /// catalog cannot take (counted in unrecordedRows) or a full queue (refusedRows).
  bool recordOperatorAction(const cairn::OperatorAction &action);

 signals:
  /// A robot or sensor could not be added, or the writer refused rows.
  void recordingError(const QString &message);

 private:
  qint64 robotId(uint8_t networkId);
  bool fromReplay(uint8_t networkId) const;
  qint64 sensorId(uint8_t networkId, const QString &sensorType);
  /// False when the writer refused the batch (counted in refusedRows).
  bool submit(ReportBatch batch);
  /// Runs a catalog call; when it fails, reopens the connection (a server that went away
  /// and came back drops it for good) and tries once more, at most once a second.
  QString withCatalog(const std::function<QString(StoreConnection &)> &call);
  qint64 lastReopenMs_ = 0;

  const StoreSettings settings_;
  ReportWriter *writer_;
  const SessionRecorderOptions options_;
  std::unique_ptr<StoreConnection> connection_;
  qint64 sessionId_ = 0;
  QHash<uint8_t, qint64> robots_;
  QPointer<Coordinator> coordinator_;
  QSet<QString> replayLinks_;       ///< names of attached replay links (not recorded)
  QHash<QString, qint64> sensors_;  ///< "network id/sensor type" → sensor row
  SessionRecorderStatistics stats_;
};

}  // namespace cairn
