#pragma once
// A scenario run without a window (`cairn run`, the end-to-end test): the scenario's
// simulated robots on pseudo-terminals → serial links → Coordinator → session recorder and
// SLAM (TeamRuntime) for `duration` seconds of real time, then the evaluation against the
// simulator's ground truth: per-robot ATE of SLAM and of dead reckoning, and the line map
// against the world's true walls (distance and angle errors, missed walls, duplicates),
// and per robot how far along its tour it got and how far its true pose was from each
// waypoint when it reported arriving there.
// Needs a running QCoreApplication; blocks in a local event loop for the duration.

#include "runtime/scenario.h"

#include <QJsonObject>

#include <Eigen/Core>
#include <QString>

#include <map>
#include <utility>
#include <vector>

namespace cairn::runtime {

struct ScenarioRunOptions {
  Scenario scenario;
  double duration = 0.0;         ///< seconds; ≤ 0: the scenario's
  QString databaseUri;           ///< empty: the default SQLite file
  bool withTrajectories = false; ///< put the trajectories into the JSON
  double matchDistance = 0.25;   ///< [m] a map line lies on a true wall when both its end points are this close …
  double matchAngleDeg = 10.0;   ///< … and its direction is within this angle
  double minWallLength = 0.5;    ///< [m] shorter true walls are not counted as missed
  int minBeamsSeen = 12;         ///< a true wall counts as seen after this many beams of one scan hit it
  double joinTimeout = 15.0;     ///< [s] every robot must be heard within this
  double landmarkMatchDistance = 0.5;  ///< [m] a map point without a known signature lies on the nearest true landmark this close
  bool poseCorrection = true;    ///< false: tours driven by dead reckoning alone (for comparison)
  bool stopWhenToursFinished = false;  ///< end the run early once every robot finished its tour
  QString localizeAgainst;       ///< a line-map XML: localization mode (walls fixed, poses estimated) instead of SLAM
};

struct RobotRunFigures {
  double ateRmse = 0.0;               ///< [m] SE(2)-aligned, SLAM
  double ateRmseUnaligned = 0.0;      ///< [m] in the world frame
  double rpe = 0.0;                   ///< [m] over 1 s
  double deadReckoningAteRmse = 0.0;  ///< [m] aligned
  double deadReckoningAteUnaligned = 0.0;
  double neesMean = 0.0;
  double distance = 0.0;              ///< [m] driven (ground truth)
  int samples = 0;
  bool tourSent = false;
  int waypoints = 0;                  ///< in the tour
  int waypointsReached = 0;           ///< the robot reported done
  bool tourFinished = false;
  int uploads = 0;                    ///< Waypoints lists sent (1 without re-sends)
  std::vector<double> waypointErrors; ///< [m] true position − waypoint when the robot reported it, per waypoint reached
  double waypointErrorMean = 0.0;     ///< [m]
  double waypointErrorMax = 0.0;      ///< [m]
  double finalGoalDistance = 0.0;     ///< [m] true end position − the tour's last waypoint (NaN without a tour)
};

struct MapRunFigures {
  int lines = 0;            ///< line features in the final map
  int matchedLines = 0;     ///< lying on a true wall
  int spuriousLines = 0;    ///< on no true wall
  int duplicates = 0;       ///< pairs of map lines on the same true wall that overlap along it
  int walls = 0;            ///< true walls at least minWallLength long
  int wallsSeen = 0;        ///< … hit by the simulated laser along the true paths
  int wallsMapped = 0;      ///< … of those, with a map line on them
  int missedWalls = 0;      ///< seen but not mapped
  double lineRmse = 0.0;    ///< [m] RMS distance of matched lines' end points from their wall
  double angleRmseDeg = 0.0;///< [deg] RMS direction error of matched lines
  std::vector<std::pair<int, int>> duplicatePairs;  ///< feature ids
};

/// Point features against the scenario's landmarks (its "landmarks" file). A map point is
/// paired with the true landmark its signature names, else with the nearest one within
/// landmarkMatchDistance; the error of a landmark is that of its nearest paired point.
struct LandmarkRunFigures {
  int landmarks = 0;   ///< in the scenario's file
  int seen = 0;        ///< … in reach (the firmware's 8 m, no wall between) of a robot carrying the reader, at 4 or more truth samples 0.5 s apart
  int points = 0;      ///< point features in the final map
  int mapped = 0;      ///< true landmarks with a map point
  int missed = 0;      ///< seen but not mapped
  int spurious = 0;    ///< map points paired with no true landmark
  int duplicates = 0;  ///< extra map points on a landmark that already has one
  double rmse = 0.0;   ///< [m] RMS position error of the mapped landmarks
  double maxError = 0.0;  ///< [m]
  struct Pair {
    int id = 0;  ///< true landmark
    Eigen::Vector2d truth = Eigen::Vector2d::Zero(), mapped = Eigen::Vector2d::Zero();
    int observations = 0;
  };
  std::vector<Pair> pairs;
};

struct ScenarioRunResult {
  bool ok = false;
  QString error;
  std::map<int, RobotRunFigures> robots;
  MapRunFigures map;
  LandmarkRunFigures landmarks;  ///< all zero for a scenario without landmarks
  qint64 sessionId = 0;
  QString database;
  quint64 rowsWritten = 0;
  quint64 rowsRefused = 0;
  double wallSeconds = 0.0;
  double cpuSeconds = 0.0;       ///< this process (links, decoder, recorder, SLAM threads)
  double robotCpuSeconds = 0.0;  ///< the cairn-robot processes
  double updateMicrosMean = 0.0; ///< SLAM: mean thread CPU time of one observation call
  long scans = 0;
  long odometryReports = 0;
  int priorWalls = 0;            ///< localization mode: walls of the prior map
  long priorMatched = 0;         ///< … scan lines paired with one of them
  long priorUnmatched = 0;
  int problems = 0;
  QString lastProblem;
  QJsonObject json;              ///< the report (the shape of `cairn slam --report`)
};

ScenarioRunResult runScenario(const ScenarioRunOptions &options);

}  // namespace cairn::runtime
