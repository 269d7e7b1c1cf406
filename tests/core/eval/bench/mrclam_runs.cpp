// MRCLAM figures of issue #4 in one go: all robots together with known IDs, unknown association
// (nearest neighbour) and JCBB, one line per mode with every robot's aligned ATE, the landmark
// count and duplicates. The same core and defaults as `cairn slam --mrclam`; a plain program
// because its figures are accuracies, not times.
//   mrclam_runs DIR [-v] [--SETTING=VALUE ...] [known|unknown|jcbb ...]
//   -v: rejection reasons and counters; --report-prefix=P writes P<mode>.json (the cairn slam report); settings:
//   new-feature-probability, gate-probability, range-sigma-unknown, bearing-sigma, tentative-distance, validation,
//   range-sigma-per-metre, robot-range-sigma, robot-bearing-sigma, distance-variance, heading-variance,
//   heading-variance-per-metre, duplicate-probability (sensitivity studies).

#include "eval/mrclam_runner.h"
#include "eval/run_report.h"

#include <algorithm>
#include <QString>

#include <cstdio>
#include <cstdlib>
#include <utility>
#include <string>
#include <vector>

using namespace cairn::slam;
using namespace cairn::eval;

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MRCLAM_DIR [known|unknown|jcbb ...]\n", argv[0]);
    return 2;
  }
  const MrclamLoadResult loaded = loadMrclam(argv[1], {1, 2, 3, 4, 5});
  if (!loaded.dataset) {
    std::fprintf(stderr, "%s\n", loaded.error.c_str());
    return 1;
  }
  const MrclamDataset &data = *loaded.dataset;
  std::vector<std::string> modes;
  bool verbose = false;
  std::string reportPrefix;  // --report-prefix=P: each mode's JSON report to P<mode>.json
  std::vector<std::pair<std::string, double>> settings;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-v")
      verbose = true;
    else if (a.rfind("--report-prefix=", 0) == 0)
      reportPrefix = a.substr(16);
    else if (a.rfind("--", 0) == 0 && a.find('=') != std::string::npos)
      settings.emplace_back(a.substr(2, a.find('=') - 2), std::atof(a.c_str() + a.find('=') + 1));

    else
      modes.emplace_back(argv[i]);
  }
  if (modes.empty()) modes = {"known", "unknown", "jcbb"};
  for (const auto &mode : modes) {
    MrclamOptions o;
    for (const auto &[name, value] : settings) {
      if (name == "new-feature-probability")
        o.filter.association.newFeatureProbability = value;
      else if (name == "gate-probability")
        o.filter.association.gateProbability = value;
      else if (name == "range-sigma-unknown")
        o.rangeSigmaUnknownAssociation = value;
      else if (name == "bearing-sigma")
        o.bearingSigma = value;
      else if (name == "tentative-distance")
        o.filter.association.tentativeMatchDistance = value;
      else if (name == "validation")
        o.filter.association.validationObservations = static_cast<int>(value);
      else if (name == "range-sigma-per-metre")
        o.rangeSigmaPerMetre = value;
      else if (name == "robot-range-sigma")
        o.robotRangeSigma = value;
      else if (name == "robot-bearing-sigma")
        o.robotBearingSigma = value;
      else if (name == "distance-variance")
        o.filter.motion.distanceVariancePerMetre = value;
      else if (name == "heading-variance")
        o.filter.motion.headingVariancePerRadian = value;
      else if (name == "heading-variance-per-metre")
        o.filter.motion.headingVariancePerMetre = value;
      else if (name == "ambiguity-margin")
        o.filter.association.ambiguityMargin = value;
      else if (name == "ambiguity-distance")
        o.filter.association.ambiguityDistance = value;
      else if (name == "duplicate-probability")
        o.filter.association.duplicateProbability = value;
      else {
        std::fprintf(stderr, "unknown setting --%s\n", name.c_str());
        return 2;
      }
    }
    if (mode == "known")
      o.association = AssociationMethod::KnownIds;
    else if (mode == "unknown")
      o.association = AssociationMethod::NearestNeighbour;
    else if (mode == "jcbb")
      o.association = AssociationMethod::Jcbb;
    else {
      std::fprintf(stderr, "unknown mode '%s' (known, unknown or jcbb)\n", mode.c_str());
      return 2;
    }
    const RunReport r = runMrclam(data, o);
    if (!r.ok) {
      std::fprintf(stderr, "%s: %s\n", mode.c_str(), r.error.c_str());
      return 1;
    }
    if (!reportPrefix.empty()) {
      QString error;
      if (!writeReport(r, QString::fromStdString(reportPrefix + mode + ".json"), true, &error))
        std::fprintf(stderr, "%s\n", qPrintable(error));
    }
    std::printf("%-8s", mode.c_str());
    double worst = 0.0;
    for (const auto &[id, rr] : r.robots) {
      std::printf("  r%d %.3f (nees %.1f)", id, rr.ateRmse, rr.neesMean);
      worst = std::max(worst, rr.ateRmse);
    }
    std::printf("  | max %.3f  points %d  duplicates %d  landmark rmse %.3f  %.1f s\n", worst, r.features.points,
                r.features.duplicates, r.landmarks.rmse, r.wallSeconds);
    if (verbose) {
      for (const auto &[reason, count] : r.rejected) std::printf("    rejected %-50s %ld\n", reason.c_str(), count);
      for (const auto &[name, count] : r.counters) std::printf("    %-58s %ld\n", name.c_str(), count);
    }
    std::fflush(stdout);
  }
  return 0;
}
