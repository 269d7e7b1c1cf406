#pragma once
// Frontier exploration in the built-in simulator, without the network (issue 17's
// "Explore" must-show): N robots in a line-map world drive the tours the FrontierExplorer
// hands out; their laser scans, inserted at their true poses, build one team OnlineGrid
// (the runtime's log-odds grid); every replanPeriod of simulated time — sooner when a
// robot has finished its tour or is stuck — the explorer plans again on that grid. The
// share of the reachable free area seen is sampled against simulated time: the free cells
// of the true grid (eval::trueGridOfWalls) that a robot's body reaches from the start poses
// and covers, known (free or occupied) in the team grid. The true grid's own flood (a
// point's) is reported at the end too; it leaks through joints of the line map. Runs as fast
// as the machine allows (no wall-clock pacing). Shared by test_frontier_explorer and
// bench_explore.

#include "globalmap/frontier_explorer.h"
#include "maps/map_result.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace cairn::explore_sim {

struct RobotStart {
  int id = 0;
  double x = 0.0, y = 0.0, theta = 0.0;  ///< metres, radians (the world's frame)
};

struct Options {
  std::string linesPath;                  ///< the world: a line map (walls)
  std::vector<RobotStart> robots;
  /// Where the reachable free area is flood-filled from; empty: the robots' starts. Give
  /// the same here to runs with different teams so they share one denominator.
  std::vector<RobotStart> reachableFrom;
  globalmap::ExplorerOptions explorer;
  /// Plan with the body's radius plus a cell's diagonal instead of explorer.robotRadius.
  bool inflateBody = true;
  double resolution = 0.1;     ///< team grid cell, metres
  double replanPeriod = 3.0;   ///< s of simulated time
  double maxTime = 900.0;      ///< s; the run stops here if the explorer is not done
  double sampleStep = 1.0;     ///< s between samples of the share
  double speed = 0.5;          ///< m/s on straight legs
  double turnRate = 1.0;       ///< rad/s at most
  uint64_t seed = 1;           ///< the simulator's noise and the robots' wheel errors
  bool trace = false;          ///< every plan's assignments to stderr (diagnostics)
};

struct Result {
  std::vector<std::pair<double, double>> share;  ///< (s, share of the reachable free area seen)
  std::size_t reachableCells = 0;
  std::size_t pointReachableCells = 0;  ///< the true grid's free cells (a point's flood)
  double finalPointShare = 0.0;         ///< of those, known at the end
  double endTime = 0.0;          ///< s: done, or maxTime
  bool done = false;
  std::string doneReason;
  std::vector<std::pair<int, double>> distance;  ///< per robot id, metres driven
  std::size_t plans = 0;
  double planMsMean = 0.0, planMsMax = 0.0;      ///< wall time of FrontierExplorer::plan
  double wallSeconds = 0.0;
  double finalShare() const { return share.empty() ? 0.0 : share.back().second; }
  /// First sampled time the share reached `level`; negative when it never did.
  double timeTo(double level) const;
};

maps::MapResult<Result> run(const Options &options);

/// The robots' starts of scenario files (resources/scenarios/*.json: "robots"[i].id, .start).
maps::MapResult<std::vector<RobotStart>> scenarioStarts(const std::vector<std::string> &paths);

}  // namespace cairn::explore_sim
