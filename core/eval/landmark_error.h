#pragma once
// Point features against the true landmarks. A map point is paired with the true landmark
// its signature names, else with the nearest one within the match distance; the error of a
// landmark is that of its nearest paired point. A landmark counts as seen when it was in
// the range-bearing reader's reach (the firmware's 8 m, no wall between) at 4 or more
// truth samples 0.5 s apart.

#include "eval/map_error.h"
#include "eval/run_report.h"
#include "eval/trajectory_error.h"
#include "slam/slam_snapshot.h"

#include <map>
#include <vector>

namespace cairn::eval {

struct TrueLandmark {
  int id = 0;
  double x = 0.0, y = 0.0;
};

/// `readerTruth`: the true paths of the robots that carry the landmark reader. Fills every
/// LandmarkFigures field but file.
LandmarkFigures evaluateLandmarks(const slam::SlamSnapshot &snapshot, const std::vector<TrueLandmark> &landmarks,
                                  const std::map<int, std::vector<TruthSample>> &readerTruth, const RayCast &castRay,
                                  double matchDistance);

}  // namespace cairn::eval
