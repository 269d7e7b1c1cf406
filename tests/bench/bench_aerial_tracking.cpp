// The aerial–ground experiment (issue 18's Figs. 5.19–5.20 must-show): in the office, the
// ground robot drives a 3 m square twice by its SLAM pose; the quad-rotor tracks it from
// 3 m (core/eval/aerial_tracking.h), the ground robot at the Pioneer's 0.3 m/s and at
// 0.8 m/s. Printed per configuration, median and range over the
// seeds: the quad-rotor's position error with the tracking observations in the filter
// against its IMU alone, the ground robot's error with and without the aerial
// observations, the share of the tour the ground robot stays inside the image (goal
// ≥ 95 %), the tracking error and the quad's NEES. Figures, no assertions.
// Seeds 1–10 are for tuning (--tuning-seeds); the figures are seeds 11–30 (--seeds N to
// change the count); --per-seed prints every run; --altitude A flies at A metres.
#include "eval/aerial_tracking.h"
#include "support/seed_spread.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace {

using cairn::eval::AerialTrackingFigures;

void printSpread(const char *name, const std::vector<AerialTrackingFigures> &runs,
                 const std::function<double(const AerialTrackingFigures &)> &value, const char *unit, double scale = 1.0) {
  std::vector<double> v;
  for (const auto &r : runs) v.push_back(value(r) * scale);
  const cairn::testing::SeedSpread s = cairn::testing::spreadOf(v);
  std::printf("  %-44s median %8.3f %-2s  range %8.3f … %-8.3f\n", name, s.median, unit, s.min, s.max);
}

}  // namespace

int main(int argc, char **argv) {
  int seeds = 20;
  unsigned firstSeed = 11;
  bool perSeed = false;
  double altitude = 3.0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc)
      seeds = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--tuning-seeds"))
      firstSeed = 1, seeds = 10;
    else if (!std::strcmp(argv[i], "--per-seed"))
      perSeed = true;
    else if (!std::strcmp(argv[i], "--altitude") && i + 1 < argc)
      altitude = std::atof(argv[++i]);
    else if (!std::strncmp(argv[i], "--benchmark", 11))
      continue;  // test-all's Google Benchmark flag
    else {
      std::fprintf(stderr, "usage: %s [--seeds N] [--tuning-seeds] [--per-seed] [--altitude M]\n", argv[0]);
      return 2;
    }
  }
  const std::string world = std::string(CAIRN_SOURCE_DIR) + "/resources/maps/office.xml";
  std::printf("aerial-ground tracking: office, 3 m square x2, quad-rotor at %.1f m, seeds %u-%u\n", altitude, firstSeed,
              firstSeed + static_cast<unsigned>(seeds) - 1);
  int failed = 0;
  for (const double speed : {0.3, 0.8}) {
    std::printf("ground robot at up to %.1f m/s\n", speed);
    std::vector<AerialTrackingFigures> runs;
    for (int k = 0; k < seeds; ++k) {
      cairn::eval::AerialTrackingOptions o;
      o.worldPath = world;
      o.seed = firstSeed + static_cast<unsigned>(k);
      o.altitude = altitude;
      o.groundSpeed = speed;
      const AerialTrackingFigures f = cairn::eval::runAerialTracking(o);
      if (perSeed || !f.error.empty())
        std::printf(
            "  seed %3llu: %s quad %.3f m (IMU %.3f m) ground %.3f/%.3f m in view %.1f %% track %.3f m NEES %.1f "
            "sightings %ld used %ld false %ld %s\n",
            static_cast<unsigned long long>(o.seed), f.tourCompleted ? "done" : "DNF", f.aerialAteTracked, f.aerialAteImu,
            f.groundAteWith, f.groundAteWithout, 100.0 * f.inViewShare, f.trackingErrorRms, f.aerialNees, f.sightings,
            f.sightingsUsed, f.falseDetections, f.error.c_str());
      if (f.tourCompleted)
        runs.push_back(f);
      else
        ++failed;
    }
    std::printf("  runs completed: %zu of %d\n", runs.size(), seeds);
    if (runs.empty()) continue;
    printSpread(
        "quad-rotor ATE, tracking in the filter", runs, [](const auto &f) { return f.aerialAteTracked; }, "m");
    printSpread(
        "quad-rotor ATE, IMU alone", runs, [](const auto &f) { return f.aerialAteImu; }, "m");
    printSpread(
        "quad-rotor mean NEES (3 = consistent)", runs, [](const auto &f) { return f.aerialNees; }, "");
    printSpread(
        "ground ATE with the aerial observations", runs, [](const auto &f) { return f.groundAteWith; }, "m");
    printSpread(
        "ground ATE without", runs, [](const auto &f) { return f.groundAteWithout; }, "m");
    printSpread(
        "ground robot inside the image", runs, [](const auto &f) { return f.inViewShare; }, "%", 100.0);
    printSpread(
        "tracking error (RMS, horizontal)", runs, [](const auto &f) { return f.trackingErrorRms; }, "m");
    printSpread(
        "sightings used by the filter", runs,
        [](const auto &f) { return f.sightings ? double(f.sightingsUsed) / double(f.sightings) : 0.0; }, "%", 100.0);
    printSpread(
        "tour duration", runs, [](const auto &f) { return f.duration; }, "s");
  }
  return failed ? 1 : 0;
}
