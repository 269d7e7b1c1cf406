// Global map fusion (issue 17): three coordinators' local maps cut from the building world
// (tests/core/globalmap/building_local_maps.h: true walls, EKF-like noise, 10 % missed walls,
// spurious short lines, each map in its own frame at a random heading), fused by GlobalMap.
// Prints, over seeds 11–40 (seeds 1–10 are the tests' and were the only ones looked at while
// choosing options; --tuning-seeds prints those instead):
//  - the recovered transforms' translation and heading errors (median, max);
//  - the share of pairwise alignments aligned / ambiguous / refused, and of coordinators placed;
//  - the fused map's line RMSE and duplicate walls against the true walls;
//  - thread CPU time per GlobalMap::update() with three coordinators: the first (search) and
//    an incremental one after one coordinator's map grew (refit), median and p95.
#include "core/globalmap/building_local_maps.h"
#include "globalmap/global_map.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace cairn;
using namespace cairn::globalmap;
using namespace cairn::globalmap::testing;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char **argv) {
  int first = 11, last = 40;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--tuning-seeds")) first = 1, last = 10;
  const auto walls = buildingWalls(CAIRN_SOURCE_DIR);
  if (walls.empty()) {
    std::fprintf(stderr, "building_lines.xml not found under %s\n", CAIRN_SOURCE_DIR);
    return 1;
  }
  const auto regions = buildingRegions();
  const auto seen = wallsInRegions(walls, regions, 0.5);
  std::vector<double> dt, dh, rmse, firstCpu, refitCpu;
  std::map<AlignmentStatus, int> pairStatus;
  int pairs = 0, coordinators = 0, placed = 0, wrong = 0, duplicates = 0, maps = 0, hypotheses = 0;
  for (int seed = first; seed <= last; ++seed) {
    std::mt19937 rng(seed);
    std::vector<Eigen::Vector3d> frames;
    std::vector<slam::SlamSnapshot> local;
    for (const auto &r : regions) frames.push_back(randomFrame(r, rng));
    for (size_t i = 0; i < regions.size(); ++i) local.push_back(makeLocalMap(walls, regions[i], frames[i], rng));
    GlobalMap g;
    for (int c = 0; c < 3; ++c) g.setLocalMap(c, local[c], 1);
    g.update();
    firstCpu.push_back(g.lastUpdateSeconds());
    for (const auto &[key, st] : g.pairStates()) {
      ++pairs;
      ++pairStatus[st.alignment.status];
      hypotheses += st.alignment.hypotheses;
    }
    for (int c = 1; c < 3; ++c) {
      ++coordinators;
      const Placement p = g.placement(c);
      if (!p.placed()) continue;
      ++placed;
      const Eigen::Vector3d truth = trueTransform(frames[0], frames[c]);
      const double et = (p.pose.head<2>() - truth.head<2>()).norm();
      const double eh = std::abs(slam::normaliseAngle(p.pose.z() - truth.z())) * 180.0 / M_PI;
      dt.push_back(et);
      dh.push_back(eh);
      if (et > 0.05 || eh > 0.5) ++wrong;
    }
    const auto fig = evaluateInWorld(g.fused(), frames[0], walls, seen);
    rmse.push_back(fig.lineRmse);
    duplicates += fig.duplicates;
    ++maps;
    // One coordinator sends a new version of its map (new noise draw, same area): refit.
    std::mt19937 again(seed + 1000);
    g.setLocalMap(1, makeLocalMap(walls, regions[1], frames[1], again), 2);
    g.update();
    refitCpu.push_back(g.lastUpdateSeconds());
  }
  std::printf("Global map fusion (issue 17): building world, 3 coordinators, seeds %d–%d\n", first, last);
  std::printf("  recovered transforms (placed coordinators): %d of %d placed, %d outside 0.05 m / 0.5°\n", placed, coordinators, wrong);
  std::printf("    translation error median %.3f m  max %.3f m\n", quantile(dt, 0.5), quantile(dt, 1.0));
  std::printf("    heading error     median %.3f°  max %.3f°\n", quantile(dh, 0.5), quantile(dh, 1.0));
  std::printf("  pairwise alignments tried: %d — aligned %.0f %%, ambiguous %.0f %%, refused (not enough overlap) %.0f %%, invalid %.0f %%; %d hypotheses on average\n",
              pairs, 100.0 * pairStatus[AlignmentStatus::Aligned] / pairs, 100.0 * pairStatus[AlignmentStatus::Ambiguous] / pairs,
              100.0 * pairStatus[AlignmentStatus::NotEnoughOverlap] / pairs, 100.0 * pairStatus[AlignmentStatus::InvalidInput] / pairs,
              pairs ? hypotheses / pairs : 0);
  std::printf("  fused map vs true walls: line RMSE median %.4f m  max %.4f m (goal ≤ 0.03); duplicate walls %d in %d maps\n",
              quantile(rmse, 0.5), quantile(rmse, 1.0), duplicates, maps);
  std::printf("  CPU per GlobalMap::update() (thread time): first (search) median %.0f ms p95 %.0f ms; after one map grew (refit) median %.0f ms p95 %.0f ms\n",
              1e3 * quantile(firstCpu, 0.5), 1e3 * quantile(firstCpu, 0.95), 1e3 * quantile(refitCpu, 0.5), 1e3 * quantile(refitCpu, 0.95));
  return 0;
}
