#pragma once
// Runs the cooperative EKF-SLAM core (core/slam) for the console, fed with decoded data by
// queued signals, and publishes a copy of the map (SlamSnapshot) at most `maxSnapshotRate`
// times a second. SPEC Table 6.1: odometry → predict that robot; scan → segment, fit lines,
// associate, update or queue as tentative.
//
// Placement in time: an observation with a takenAt (SlamFeed: the robot's clock at
// acquisition) is applied at the robot's pose of that instant. Taken after the robot's last
// odometry report, it waits for the report that passes its time, and the prediction is
// split there (the odometry pose interpolated at takenAt). Taken before it, it is moved into
// the robot's current frame by the odometry between the two instants (a virtual mount, as a
// sensor mount is), from the last `placementHistorySeconds` of odometry. Without takenAt
// (older firmware), or after waiting `maxPlacementWaitSeconds` of data time for odometry,
// it is applied at the current pose, as of its arrival.
//
// Thread affinity: create it, then moveToThread() onto its own QThread (it is not a
// QThread); call its slots only through queued connections or QMetaObject::invokeMethod.
// Everything inside runs on that thread; no locks. snapshotReady carries a value copy, so the
// receiver may keep it on any thread. Delete it on its thread (connect QThread::finished to
// deleteLater).

#include "protocol/laser_scan_assembler.h"

#include "team/coordinator.h"
#include "team/depth_cloud_assembler.h"

#include "slam/ekf_slam_options.h"
#include "slam/laser_line_extractor.h"
#include "slam/plane_extractor.h"
#include "slam/prior_map.h"
#include "slam/slam_snapshot.h"

#include <QElapsedTimer>
#include <QObject>
#include <QString>

#include <Eigen/Core>

#include <deque>
#include <functional>
#include <map>
#include <memory>

class QTimer;

namespace cairn::slam {
class EkfSlam;
}

namespace cairn::runtime {

/// Where the depth camera sits on the robot: metres and radians (roll, pitch, yaw about
/// x, y, z). The default is the simulator's camera, 0.3 m above the robot's origin.
struct DepthMount {
  double x = 0.0, y = 0.0, z = 0.3, roll = 0.0, pitch = 0.0, yaw = 0.0;
};

/// Plane extraction tuned for the radio-sized clouds of the depth_camera module (40 × 30
/// points): RANSAC, a few planes of at least 80 points, every point used.
slam::PlaneExtractionOptions smallCloudPlaneOptions();

struct SlamWorkerOptions {
  slam::EkfSlamOptions filter;                                     ///< association, gates, motion noise
  slam::LineExtractionOptions lines;                               ///< laser line pipeline
  double rhoSigmaFloor = slam::kLineRhoSigmaFloor;                 ///< [m] added to each fitted line's σ_ρ
  double alphaSigmaFloor = slam::kLineAlphaSigmaFloor;             ///< [rad] added to σ_α
  double initialPoseSigma = 0.05;                                  ///< [m, rad] of a robot that joins
  double maxSnapshotRate = 30.0;                                   ///< [Hz] snapshots published at most this often
  double duplicateCheckPeriod = 10.0;                              ///< [s] of data time between duplicate fusions
  slam::PlaneExtractionOptions planes = smallCloudPlaneOptions();  ///< depth pipeline
  /// Camera → robot. The EKF's plane model has one sensor height for every robot, so the
  /// worker sets filter.planeSensorHeight to depthMount.z; x, y and the angles move the points.
  DepthMount depthMount;
  double planeRhoSigmaFloor = 0.03;    ///< [m] added to each extracted plane's σ_ρ
  double planeAngleSigmaFloor = 0.03;  ///< [rad] added to σ_θ and σ_φ
  /// Landmark sightings (range_bearing): the simulator's reader has σ 0.03 m and 1°; the
  /// filter's pose at a sighting is up to one odometry period (0.1 s) old, which these
  /// cover for a robot driving or turning at tour speed.
  double landmarkRangeSigma = 0.05;     ///< [m]
  double landmarkBearingSigma = 0.035;  ///< [rad]
  /// Range-bearing sightings whose subject is a robot of the team (subject → robot ID, a
  /// dataset's barcode table: MRCLAM's robots carry markers like its landmarks) are
  /// robot-to-robot observations, not landmarks; a robot is a wider target than a tag.
  std::map<int, int> robotSubjects;
  double robotRangeSigma = 0.2;          ///< [m]
  double robotBearingSigma = 0.06;       ///< [rad]
  double placementHistorySeconds = 2.0;  ///< [s] odometry kept to place late observations
  double maxPlacementWaitSeconds = 0.5;  ///< [s] an observation waits at most this for odometry
  /// Localization mode (issue 7): set, the scans' lines are matched against these fixed
  /// walls (in the filter's frame) and correct the robot poses only; nothing is mapped.
  std::shared_ptr<const slam::PriorMap> priorMap;
};

/// The worker's settings for a replayed MRCLAM session: the offline runner's noise models
/// (eval::MrclamOptions — ranges of 0.3 m, robots as wider targets, its motion noise and
/// gate), so the live path maps the dataset as the runner does (bench_mrclam_live).
SlamWorkerOptions mrclamWorkerOptions();

/// What the worker did, for a status line.
struct SlamWorkerCounters {
  long odometryReports = 0;
  long odometryBeforeJoin = 0;  ///< reports of robots that have not joined (used as reference only)
  long scans = 0;
  long scansOfUnknownRobots = 0;
  long clouds = 0;
  long cloudsOfUnknownRobots = 0;
  long planeObservations = 0;  ///< planes extracted from the clouds and handed to the filter
  long landmarkReports = 0;    ///< range-bearing reports (also empty ones)
  long landmarkSightings = 0;  ///< sightings handed to the filter as point observations
  long landmarksOfUnknownRobots = 0;
  long robotSightings = 0;          ///< sightings of team robots handed to the filter as robot observations
  long robotSightingsRejected = 0;  ///< … of those, refused by the filter (gate, robot not joined yet)
  long priorMatched = 0;            ///< localization mode: lines paired with a wall of the prior map
  long priorUnmatched = 0;          ///< … and lines that matched no wall (left out)
  long timeWentBackwards = 0;       ///< reports older than the robot's last one, dropped
  long placedAtAcquisition = 0;     ///< observations applied at the pose of their takenAt
  long placedAtArrival = 0;         ///< … applied at the current pose: no takenAt, waited too long, older than the history
  long snapshots = 0;
};

class SlamWorker : public QObject {
  Q_OBJECT
 public:
  explicit SlamWorker(SlamWorkerOptions options = {}, QObject *parent = nullptr);
  ~SlamWorker() override;

  /// Valid on the worker's thread only (tests call it after the thread has stopped).
  const SlamWorkerCounters &counters() const { return counters_; }

 public slots:
  /// A robot joins the map at a known pose (x, y [m], θ [rad]) with the configured σ.
  void addRobot(int robot, double x, double y, double theta, double time);
  /// A DeadReckoningData report: the robot's own pose estimate (x, y, θ) at `time` [s].
  /// The increment since the previous report of that robot drives the prediction.
  void deadReckoning(int robot, double x, double y, double theta, double time);
  /// A reassembled laser scan (scanner frame, beams at angleMin + i·angleStep): its lines
  /// are put into the robot frame by the robot's laser mount.
  void laserScan(const cairn::LaserScan &scan);
  /// Where robot `robot` carries its laser (x, y [m], yaw [rad]); the centre until set.
  void setLaserMount(int robot, const Eigen::Vector3d &mount) { laserMounts_[robot] = mount; }
  /// The robot's depth camera, instead of options.depthMount (whose height stays the
  /// filter's plane sensor height: a camera higher or lower has its points moved to it).
  void setDepthMount(int robot, const DepthMount &mount) { depthMounts_[robot] = mount; }
  /// Where the robot's range-bearing sensor sits (x, y [m], yaw [rad]): its sightings are
  /// turned into ones from the robot's origin (RangeBearingModel::fromMount).
  void setRangeBearingMount(int robot, const Eigen::Vector3d &mount) { rangeBearingMounts_[robot] = mount; }
  void setRobotSubjects(std::map<int, int> subjects) { options_.robotSubjects = std::move(subjects); }
  /// Localization mode from now on (walls in the filter's frame); null: back to mapping.
  void setPriorMap(std::shared_ptr<const slam::PriorMap> walls) { options_.priorMap = std::move(walls); }
  /// A reassembled depth cloud (camera frame): into the robot frame by the depth mount,
  /// planes extracted (PlaneExtractor), fed to the filter as plane observations.
  void depthCloud(const cairn::DepthCloud &cloud);
  /// A range-bearing report: each sighting becomes a point observation (range, bearing)
  /// with the landmark σ of the options, signed by its subject (else its barcode).
  void rangeBearing(const cairn::RangeBearingSightings &sightings);
  /// Forgets the map and every robot.
  void reset();
  /// Publishes a snapshot now (e.g. when a view opens).
  void publishNow();
  /// Applies every observation still waiting for odometry at the current pose (the feed
  /// stops: no more odometry will come).
  void applyAllWaiting() { applyWaiting(true); }

 signals:
  void snapshotReady(const cairn::slam::SlamSnapshot &snapshot);
  /// Something a person may need to act on: a failed consistency check, bad input.
  void problem(const QString &message);

 private:
  /// After an observation call: a new consistency failure becomes a problem, a snapshot is due.
  void observed();
  /// Applies one observation: `delta` is the robot's pose when it was taken, in the frame
  /// of the filter's current pose of it (zero: now), `time` the filter time to apply it at.
  using Placement = std::function<void(const Eigen::Vector3d &delta, double time)>;
  /// Applies `apply` at the pose of `takenAt` now, later (once odometry passes it), or at
  /// the current pose (see the header's "Placement in time").
  void place(int robot, double takenAt, double arrivalTime, Placement apply);
  /// A scan, cloud or sighting of a robot in the filter is placed (place()) and applied by
  /// `apply`; one of a robot not in it is counted in `ofUnknownRobots`.
  template <typename Observation>
  void admit(const Observation &observation, long &ofUnknownRobots,
             void (SlamWorker::*apply)(const Observation &, const Eigen::Vector3d &, double));
  /// Waiting observations at the current pose: those that waited past
  /// maxPlacementWaitSeconds of data time, or with `all` every one.
  void applyWaiting(bool all);
  void applyLaser(const cairn::LaserScan &scan, const Eigen::Vector3d &delta, double time);
  void applyDepth(const cairn::DepthCloud &cloud, const Eigen::Vector3d &delta, double time);
  void applyRangeBearing(const cairn::RangeBearingSightings &sightings, const Eigen::Vector3d &delta, double time);
  void changed();
  void publish();

  SlamWorkerOptions options_;
  std::unique_ptr<slam::EkfSlam> slam_;
  slam::LaserLineExtractor extractor_;
  slam::PlaneExtractor planeExtractor_;
  struct Waiting {
    double takenAt = 0.0;
    Placement apply;
  };
  struct RobotTrack {
    Eigen::Vector3d lastReport = Eigen::Vector3d::Zero();
    double lastTime = 0.0;
    bool hasReport = false;
    std::deque<std::pair<double, Eigen::Vector3d>> history;  ///< (time, odometry pose), oldest first
    std::deque<Waiting> waiting;                             ///< taken after lastTime, by takenAt
  };
  std::map<int, RobotTrack> tracks_;
  std::map<int, Eigen::Vector3d> laserMounts_;
  std::map<int, DepthMount> depthMounts_;
  std::map<int, Eigen::Vector3d> rangeBearingMounts_;
  QTimer *throttle_ = nullptr;  ///< child, so it moves with the worker
  QElapsedTimer clock_;         ///< monotonic, for the snapshot rate
  qint64 lastPublishMs_ = -1;
  double lastPublishDataTime_ = 0.0;  ///< data time of the last snapshot (the rate on a simulated clock)
  double lastDataTime_ = 0.0;
  double lastDuplicateCheck_ = 0.0;
  bool dirty_ = false;
  /// Set while one odometry step is split for the observations inside it: no snapshot then,
  /// since the robot's pose is not yet at the odometry pose it will be paired with.
  bool splitting_ = false;
  long reportedConsistencyFailures_ = 0;
  SlamWorkerCounters counters_;
};

}  // namespace cairn::runtime
