#pragma once
// A scenario run without a window (`cairn run`, the end-to-end test): the scenario's
// simulated robots on pseudo-terminals → serial links → Coordinator → session recorder and
// SLAM (TeamRuntime) for `duration` seconds of real time (or of a stepped clock's time, at
// any speed), then the evaluation against the
// simulator's ground truth: per-robot ATE of SLAM and of dead reckoning, and the line map
// against the world's true walls (distance and angle errors, missed walls, duplicates),
// and per robot how far along its tour it got and how far its true pose was from each
// waypoint when it reported arriving there.
// Needs a running QCoreApplication; blocks in a local event loop for the duration.

#include "eval/run_report.h"
#include "maps/occupancy_grid.h"
#include "runtime/pose_fusion_feed.h"
#include "runtime/scenario.h"
#include "runtime/stepped_clock.h"
#include "team/device_clock.h"

#include <QJsonObject>
#include <QObject>

#include <QString>

#include <functional>
#include <memory>
#include <optional>

namespace cairn::runtime {

class TeamRuntime;

struct ScenarioRunOptions {
  Scenario scenario;
  double duration = 0.0;               ///< seconds; ≤ 0: the scenario's
  QString databaseUri;                 ///< empty: the default SQLite file
  QString coordinator;                 ///< who writes the session (TeamRuntimeOptions::coordinator)
  bool withTrajectories = false;       ///< put the trajectories into the JSON
  double matchDistance = 0.25;         ///< [m] a map line lies on a true wall when both its end points are this close …
  double matchAngleDeg = 10.0;         ///< … and its direction is within this angle
  double minWallLength = 0.5;          ///< [m] shorter true walls are not counted as missed
  int minBeamsSeen = 12;               ///< a true wall counts as seen after this many beams of one scan hit it
  double joinTimeout = 15.0;           ///< [s] every robot must be heard within this
  double landmarkMatchDistance = 0.5;  ///< [m] a map point without a known signature lies on the nearest true landmark this close
  bool poseCorrection = true;          ///< false: tours driven by dead reckoning alone (for comparison)
  bool gridReinsert = false;           ///< true: the online grid re-inserts scans when a correction jumps (team_grid.h)
  bool stopWhenToursFinished = false;  ///< end the run early once every robot finished its tour
  QString localizeAgainst;             ///< a line-map XML: localization mode (walls fixed, poses estimated) instead of SLAM
  double estimateRateHz = 10.0;        ///< [Hz] SLAM poses per robot recorded (TeamRuntimeOptions); 0: none
  double mapSnapshotInterval = 10.0;   ///< [s] between recorded map snapshots; 0: only the final one
  MotionSource motion = MotionSource::Wheels;  ///< SLAM's motion input (TeamRuntimeOptions::motion)
  ReportTiming timing = ReportTiming::Device;  ///< what times the reports (TeamRuntimeOptions::timing)
  /// None: real time, each robot on its own clock. A value: the robots and the console on one
  /// stepped clock (SteppedClock) at that many simulated seconds per wall second, 0 = as fast
  /// as the machine allows; `duration` is then simulated time.
  std::optional<double> speed;
  /// Called once the runtime has started, before the robots: what else the run drives the
  /// team with (the uplink to a control center). What it returns lives until the run ends.
  std::function<std::unique_ptr<QObject>(TeamRuntime &runtime)> attach;
};

/// The figures of a run (eval/run_report.h, the scenario shape) and where it was recorded.
struct ScenarioRunResult {
  bool ok = false;
  QString error;
  eval::RunReport report;  ///< robots, map, landmarks, features, timing, diagnostics
  qint64 sessionId = 0;
  QString database;
  quint64 rowsWritten = 0;
  quint64 rowsRefused = 0;       ///< by the writer's full queue
  quint64 rowsLost = 0;          ///< accepted but never written (disk full, server gone)
  long estimatedPoses = 0;       ///< SLAM poses handed to the recorder (estimated_poses, source ekf)
  long poseFusionEstimates = 0;  ///< pose-fusion estimates (estimated_poses, source pose_fusion, and pose_fusion)
  long mapSnapshots = 0;         ///< map snapshots handed to it (map_snapshots; the final one included)
  int priorWalls = 0;            ///< localization mode: walls of the prior map
  long priorMatched = 0;         ///< … scan lines paired with one of them
  long priorUnmatched = 0;
  std::optional<SteppedClockFigures> clock;  ///< with a speed: how the stepped clock ran
  /// Per robot: its link delay and clock drift as simulated, and the offset and drift its
  /// DeviceClock estimated (the report's "timing_source" object).
  QJsonObject deviceClocks;
  QJsonObject json;          ///< the report as written (eval::reportJson)
  maps::OccupancyGrid grid;  ///< the team's online occupancy grid at the end (free / occupied / unknown)
};

ScenarioRunResult runScenario(const ScenarioRunOptions &options);

}  // namespace cairn::runtime
