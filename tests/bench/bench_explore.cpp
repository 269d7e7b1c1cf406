// Multi-robot exploration of the building (issue 17's "Explore" must-show), in the built-in
// simulator without the network (tests/core/globalmap/explore_sim.h): the three
// coordinators' six robots (resources/scenarios/building-west|south|east.json, robots 1–6)
// against one coordinator's two (building-west: robots 1 and 2), each with nearest-frontier
// and market-based assignment, over several seeds. Both teams are judged against the same
// reachable free area (what a robot's body reaches from all six starts and covers; the
// true grid's point flood, which leaks through joints of the line map, at the end too). Prints, per configuration, the
// time to 50 / 90 / 95 % of the reachable free area, the share at the end, the distance
// driven per robot, the ratio of the time to 95 % (one team / three teams, same seed and
// method) and the share against time; median and range over the seeds. Figures, no
// assertions.
// Seeds 1–10 are for tuning (--tuning-seeds); the figures are seeds 11… (--seeds N, 5 by
// default). --max-time S (default 1200) bounds each run; --per-seed prints every run.
#include "core/globalmap/explore_sim.h"
#include "support/seed_spread.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace {

using namespace cairn;

using Range = cairn::testing::SeedSpread;
using cairn::testing::spreadOf;

void printRange(const char *name, const Range &r, std::size_t runs, const char *unit, double scale = 1.0) {
  if (r.n == 0) {
    std::printf("    %-26s never (0 of %zu runs)\n", name, runs);
    return;
  }
  std::printf("    %-26s median %7.1f %-3s range %7.1f … %-7.1f", name, r.median * scale, unit, r.min * scale, r.max * scale);
  if (r.n < runs) std::printf("  (%zu of %zu runs)", r.n, runs);
  std::printf("\n");
}

struct Config {
  const char *name;
  const char *column;  ///< the share table's heading
  std::vector<explore_sim::RobotStart> robots;
};

}  // namespace

int main(int argc, char **argv) {
  uint64_t first = 11;
  int seeds = 5;
  double maxTime = 1200.0;
  bool perSeed = false, trace = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--tuning-seeds"))
      first = 1;
    else if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc)
      seeds = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--max-time") && i + 1 < argc)
      maxTime = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--per-seed"))
      perSeed = true;
    else if (!std::strcmp(argv[i], "--trace"))
      trace = true;
    else {
      std::fprintf(stderr, "usage: %s [--seeds N] [--tuning-seeds] [--max-time S] [--per-seed] [--trace]\n", argv[0]);
      return 2;
    }
  }
  const std::string dir = CAIRN_SOURCE_DIR "/resources/scenarios/";
  const auto all =
      explore_sim::scenarioStarts({dir + "building-west.json", dir + "building-south.json", dir + "building-east.json"});
  const auto west = explore_sim::scenarioStarts({dir + "building-west.json"});
  if (!all || !west) {
    std::fprintf(stderr, "%s\n", (!all ? all.error() : west.error()).c_str());
    return 1;
  }
  const std::vector<Config> configs{{"three coordinators, robots 1-6", "3 coord.", all.value()},
                                    {"one coordinator, robots 1-2", "1 coord.", west.value()}};
  const std::vector<globalmap::AssignmentMethod> methods{globalmap::AssignmentMethod::NearestFrontier,
                                                         globalmap::AssignmentMethod::Market};
  const explore_sim::Options defaults;
  std::printf("Exploration of the building (resources/maps/building_lines.xml), seeds %llu-%llu, %.0f s at most per run\n",
              static_cast<unsigned long long>(first), static_cast<unsigned long long>(first + uint64_t(seeds) - 1), maxTime);
  std::printf(
      "  team grid %.2f m cells from true-pose laser scans; re-plan every %.0f s (sooner when a robot waits); %.2f m/s;\n"
      "  planning radius the body's 0.2 m + a cell's diagonal, hysteresis %.1f m, market gain radius %.1f m, weight %.2f m per "
      "m²\n",
      defaults.resolution, defaults.replanPeriod, defaults.speed, defaults.explorer.switchMargin, defaults.explorer.gainRadius,
      defaults.explorer.informationWeight);

  // results[method][config][seed]
  std::map<int, std::map<int, std::vector<explore_sim::Result>>> results;
  for (std::size_t m = 0; m < methods.size(); ++m)
    for (std::size_t c = 0; c < configs.size(); ++c)
      for (int s = 0; s < seeds; ++s) {
        explore_sim::Options o;
        o.linesPath = CAIRN_SOURCE_DIR "/resources/maps/building_lines.xml";
        o.robots = configs[c].robots;
        o.reachableFrom = all.value();
        o.explorer.method = methods[m];
        o.maxTime = maxTime;
        o.seed = first + uint64_t(s);
        o.trace = trace;
        auto r = explore_sim::run(o);
        if (!r) {
          std::fprintf(stderr, "%s, %s, seed %llu: %s\n", configs[c].name, globalmap::assignmentName(methods[m]),
                       static_cast<unsigned long long>(o.seed), r.error().c_str());
          return 1;
        }
        if (perSeed)
          std::fprintf(
              stderr,
              "  [%s, %s, seed %llu] 95 %% at %.0f s, end %.1f %% at %.0f s (%s), %zu plans %.0f ms mean %.0f max, %.1f s wall\n",
              configs[c].name, globalmap::assignmentName(methods[m]), static_cast<unsigned long long>(o.seed), r->timeTo(0.95),
              100 * r->finalShare(), r->endTime, r->done ? r->doneReason.c_str() : "not done", r->plans, r->planMsMean,
              r->planMsMax, r->wallSeconds);
        results[int(m)][int(c)].push_back(std::move(r).value());
      }

  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::printf("\n%s assignment\n", globalmap::assignmentName(methods[m]));
    for (std::size_t c = 0; c < configs.size(); ++c) {
      const auto &runs = results[int(m)][int(c)];
      const double cellArea = defaults.resolution * defaults.resolution;
      std::printf("  %s (reachable free area %.0f m²; the true grid's point flood %.0f m²)\n", configs[c].name,
                  double(runs.front().reachableCells) * cellArea, double(runs.front().pointReachableCells) * cellArea);
      for (double level : {0.5, 0.9, 0.95}) {
        std::vector<double> t;
        for (const auto &r : runs) t.push_back(r.timeTo(level));
        const std::string name = "time to " + std::to_string(int(level * 100 + 0.5)) + " %";
        printRange(name.c_str(), spreadOf(t), runs.size(), "s");
      }
      std::vector<double> share, pointShare, end, done, plan, planMax, wall;
      std::map<int, std::vector<double>> driven;
      for (const auto &r : runs) {
        share.push_back(r.finalShare());
        pointShare.push_back(r.finalPointShare);
        end.push_back(r.endTime);
        done.push_back(r.done ? 1.0 : 0.0);
        plan.push_back(r.planMsMean);
        planMax.push_back(r.planMsMax);
        wall.push_back(r.wallSeconds);
        for (const auto &[id, d] : r.distance) driven[id].push_back(d);
      }
      printRange("share at the end", spreadOf(share), runs.size(), "%", 100.0);
      printRange("point-flood share at end", spreadOf(pointShare), runs.size(), "%", 100.0);
      printRange("end of the run", spreadOf(end), runs.size(), "s");
      std::printf("    %-26s %zu of %zu runs (%s)\n", "explorer said done",
                  std::size_t(std::count(done.begin(), done.end(), 1.0)), runs.size(),
                  runs.front().done ? runs.front().doneReason.c_str() : "first run: not done");
      for (const auto &[id, d] : driven) {
        const std::string name = "driven by robot " + std::to_string(id);
        printRange(name.c_str(), spreadOf(d), runs.size(), "m");
      }
      printRange("plan() mean", spreadOf(plan), runs.size(), "ms");
      printRange("plan() max", spreadOf(planMax), runs.size(), "ms");
      printRange("wall time of the run", spreadOf(wall), runs.size(), "s");
    }
    std::vector<double> ratio;
    for (int s = 0; s < seeds; ++s) {
      const double three = results[int(m)][0][std::size_t(s)].timeTo(0.95), one = results[int(m)][1][std::size_t(s)].timeTo(0.95);
      ratio.push_back(three > 0.0 && one > 0.0 ? one / three : -1.0);
    }
    printRange("ratio t95 one / three", spreadOf(ratio), std::size_t(seeds), "");
    // The share against time, median over the seeds, every 60 s.
    std::printf("  share of the reachable free area seen against time (median over seeds)\n    t/s  ");
    for (const auto &cfg : configs) std::printf(" %12s", cfg.column);
    std::printf("\n");
    for (double t = 0.0; t <= maxTime + 1e-9; t += 60.0) {
      std::printf("    %4.0f ", t);
      for (std::size_t c = 0; c < configs.size(); ++c) {
        std::vector<double> at;
        for (const auto &r : results[int(m)][int(c)]) {
          double v = r.share.front().second;  // the last sample at or before t; after the end, the end's
          for (const auto &[ts, sh] : r.share)
            if (ts <= t + 1e-9) v = sh;
          at.push_back(v);
        }
        std::printf(" %11.1f%%", 100.0 * spreadOf(at).median);
      }
      std::printf("\n");
    }
  }
  return 0;
}
