#pragma once
// The one report of a run against ground truth and its one JSON writer: `cairn slam` and
// the dataset runners (MRCLAM, CARMEN) fill the dataset shape, `cairn run` the scenario
// shape (the same sections, plus the map against the true walls, the landmarks against the
// scenario's file and each robot's tour). The keys are those of issue #4 and README.md.

#include "eval/trajectory_metrics.h"

#include <Eigen/Core>
#include <QJsonObject>

#include <array>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

class QString;

namespace cairn::eval {

/// Where the figures come from; it decides which keys are written.
enum class ReportSource {
  Dataset,   ///< an offline dataset run (`cairn slam`): robots' errors, landmarks {rmse, count}
  Scenario,  ///< a simulated team (`cairn run`): also the tours, the map and the landmark file
};

struct Arrival {
  int index = 0;       ///< in the tour
  double time = 0.0;   ///< [s] when the robot reported it
  double error = 0.0;  ///< [m] true position − waypoint
};

struct RobotFigures {
  double ateRmse = 0.0;                           ///< [m] SE(2)-aligned, SLAM
  double ateRmseUnaligned = 0.0;                  ///< [m] in the map frame
  double rpe = 0.0;                               ///< [m] translational, over the RPE window
  double deadReckoningAteRmse = 0.0;              ///< [m] SE(2)-aligned ATE of odometry alone
  double neesMean = 0.0;                          ///< 3-dof pose NEES, 3 when consistent
  double neesShareAbove = 0.0;                    ///< share of samples above χ²₃'s 97.5 % (0.025 when consistent)
  double neesShareBelow = 0.0;                    ///< … below its 2.5 %
  std::vector<std::array<double, 4>> trajectory;  ///< (t, x, y, θ)
  // A robot driven through a scenario:
  double deadReckoningAteUnaligned = 0.0;
  double distance = 0.0;  ///< [m] driven (ground truth)
  int samples = 0;
  bool tourSent = false;
  int waypoints = 0;         ///< in the tour
  int waypointsReached = 0;  ///< the robot reported done
  bool tourFinished = false;
  int uploads = 0;                     ///< Waypoints lists sent (1 without re-sends)
  std::vector<double> waypointErrors;  ///< [m] true position − waypoint when the robot reported it, per waypoint reached
  std::vector<Arrival> arrivals;
  double waypointErrorMean = 0.0;  ///< [m]
  double waypointErrorMax = 0.0;   ///< [m]
  double finalGoalDistance = 0.0;  ///< [m] true end position − the tour's last waypoint (NaN without a tour)
  /// SLAM's motion input for this robot ("wheels", "fused"; written when not empty):
  /// dead_reckoning_ate_rmse is the ATE of that input.
  std::string motion;
  std::map<std::string, long> motionCounters;  ///< the pose-fusion adapter's counts (fused), under motion_counters
};

/// A line feature of the final map: id, ρ, α, end points, observations.
struct MapLine {
  int id = 0;
  double rho = 0.0, alpha = 0.0;
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  int observations = 0;
};

/// The line map against the true walls (eval/map_error.h).
struct MapFigures {
  std::string wallsFile;                            ///< empty: no true walls (only `lines` is written)
  int lines = 0;                                    ///< line features in the final map
  int matchedLines = 0;                             ///< lying on a true wall
  int spuriousLines = 0;                            ///< on no true wall
  int duplicates = 0;                               ///< pairs of map lines on the same true wall that overlap along it
  int walls = 0;                                    ///< true walls at least minWallLength long
  int wallsSeen = 0;                                ///< … hit by the simulated laser along the true paths
  int wallsMapped = 0;                              ///< … of those, with a map line on them
  int missedWalls = 0;                              ///< seen but not mapped
  std::vector<int> seenWalls;                       ///< indices (walls file order) of the walls counted in wallsSeen
  double lineRmse = 0.0;                            ///< [m] RMS distance of matched lines' end points from their wall
  double angleRmseDeg = 0.0;                        ///< [deg] RMS direction error of matched lines
  double matchDistance = 0.0;                       ///< [m] the settings the lines were matched with
  double matchAngleDeg = 0.0;                       ///< [deg]
  std::vector<std::pair<int, int>> duplicatePairs;  ///< feature ids
  std::vector<MapLine> lineFeatures;
};

/// Point features against the true landmarks (eval/landmark_error.h). A dataset run fills
/// rmse and mapped only (written as landmarks.rmse and landmarks.count).
struct LandmarkFigures {
  std::string file;            ///< the scenario's landmark file; empty: none (only `points` is written)
  int landmarks = 0;           ///< in the file
  int seen = 0;                ///< … in reach of a robot carrying the reader, at 4 or more truth samples 0.5 s apart
  int points = 0;              ///< point features in the final map
  int mapped = 0;              ///< true landmarks with a map point
  int missed = 0;              ///< seen but not mapped
  int spurious = 0;            ///< map points paired with no true landmark
  int duplicates = 0;          ///< extra map points on a landmark that already has one
  double rmse = 0.0;           ///< [m] RMS position error of the mapped landmarks
  double maxError = 0.0;       ///< [m]
  double matchDistance = 0.0;  ///< [m] the setting the points were paired with
  struct Pair {
    int id = 0;  ///< true landmark
    Eigen::Vector2d truth = Eigen::Vector2d::Zero(), mapped = Eigen::Vector2d::Zero();
    int observations = 0;
  };
  std::vector<Pair> pairs;
};

/// The online occupancy grid against the world's true grid (eval/grid_truth.h), at the
/// same cells; written under "grid" when a run built one.
struct GridFigures {
  double resolution = 0.0;            ///< metres per cell
  std::size_t referenceCells = 0;     ///< known in the true grid (inside the building)
  std::size_t seen = 0;               ///< … of those known in the online grid
  std::size_t agreeing = 0;           ///< … of those seen, the same state
  std::size_t referenceOccupied = 0;  ///< wall cells in the true grid
  std::size_t occupiedFound = 0;      ///< … of those occupied in the online grid
  long scans = 0;                     ///< range scans and ring reports inserted
  long jumps = 0;                     ///< corrections that moved a robot beyond the re-insertion tolerances
  long scansReinserted = 0;           ///< scans moved and inserted again after those
  double seenShare() const { return referenceCells ? double(seen) / double(referenceCells) : 0.0; }
  double agreement() const { return seen ? double(agreeing) / double(seen) : 0.0; }
  double wallsFound() const { return referenceOccupied ? double(occupiedFound) / double(referenceOccupied) : 0.0; }
};

struct FeatureCounts {
  int lines = 0;
  int planes = 0;
  int points = 0;
  int duplicates = 0;            ///< mapped features beyond one per real landmark or wall (see README)
  std::optional<int> tentative;  ///< written when known
};

/// Process times of a scenario run (under "timing" beside wall_s and update_us_mean).
struct ProcessTimes {
  double cpuSeconds = 0.0;         ///< this process (links, decoder, recorder, SLAM threads)
  double robotCpuSeconds = 0.0;    ///< the cairn-robot processes
  double observeCpuSeconds = 0.0;  ///< SLAM observation calls
};

struct RunReport {
  ReportSource source = ReportSource::Dataset;
  bool ok = false;
  std::string error;
  std::map<int, RobotFigures> robots;
  FeatureCounts features;
  MapFigures map;  ///< written for a scenario run
  LandmarkFigures landmarks;
  std::optional<GridFigures> grid;
  double wallSeconds = 0.0;
  double updateMicrosMean = 0.0;  ///< mean time of one observation call (association + update)
  std::optional<ProcessTimes> processTimes;
  // Extras that help reading the figures; written under "diagnostics".
  std::string mode;    ///< the runner's filter mode (written when not empty)
  std::string motion;  ///< the motion input asked for ("wheels", "fused"), top-level "motion" (when not empty)
  std::map<std::string, long> rejected;
  long recoveries = 0;
  long consistencyFailures = 0;
  std::map<std::string, long> counters;                 ///< runner-specific counts, under diagnostics.counters (when any)
  std::map<std::string, long> totals;                   ///< counts written beside recoveries (a scenario run: scans, …)
  std::optional<std::pair<int, std::string>> problems;  ///< count and the last one (a scenario run)
  QJsonObject context;  ///< top-level keys of the run's settings (scenario, mode, recorder, …), as they are
};

/// The report as JSON; trajectories are written when `withTrajectories` (else empty arrays).
/// A SLAM trajectory's errors into a robot's figures: ATE aligned and not, RPE, NEES and
/// its shares outside the 95 % bounds, samples.
void setSlamErrors(RobotFigures &figures, const TrajectoryErrors &slam);

QJsonObject reportJson(const RunReport &report, bool withTrajectories = true);
/// Indented JSON text of reportJson.
QByteArray reportText(const RunReport &report, bool withTrajectories = true);
/// Writes reportText to `path`; false with `error` set when the file cannot be written.
bool writeReport(const RunReport &report, const QString &path, bool withTrajectories, QString *error);

}  // namespace cairn::eval
