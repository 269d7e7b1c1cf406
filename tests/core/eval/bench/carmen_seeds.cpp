// Seed sweep of the CARMEN runner (issue #4): one line per seed with the aligned ATE, the
// dead-reckoning ATE, their ratio, NEES and the duplicate count, then a summary. The same
// core and defaults as `cairn slam --carmen`; a plain program because its figures are
// accuracies, not times. The seeds run in parallel on every core (CAIRN_JOBS=N for fewer);
// the lines come out in seed order.
//   carmen_seeds LOG.gz [FIRST_SEED LAST_SEED [ODOMETRY_SPEC]]

#include "eval/carmen_runner.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

using namespace cairn::slam;
using namespace cairn::eval;

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s LOG.gz [FIRST_SEED LAST_SEED [ODOMETRY_SPEC]]\n", argv[0]);
    return 2;
  }
  CarmenLog log;
  if (const auto err = loadCarmenLog(argv[1], log)) {
    std::fprintf(stderr, "%s\n", err->c_str());
    return 1;
  }
  const unsigned first = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 1;
  const unsigned last = argc > 3 ? static_cast<unsigned>(std::atoi(argv[3])) : 10;
  CarmenOptions o;
  o.noise = {0.05, 0.02, 0.01, 0.005};  // the default of `cairn slam --carmen`
  if (argc > 4) {
    std::string why;
    const auto spec = OdometryNoiseSpec::parse(argv[4], &why);
    if (!spec) {
      std::fprintf(stderr, "%s\n", why.c_str());
      return 2;
    }
    o.noise = *spec;
  }
  if (last < first) {
    std::fprintf(stderr, "the last seed %u comes before the first %u\n", last, first);
    return 2;
  }
  // runCarmen reads the log and writes only its own report: one worker per core, each taking
  // the next seed not yet run.
  std::vector<RunReport> reports(last - first + 1);
  std::atomic<unsigned> next{0};
  const char *jobsVariable = std::getenv("CAIRN_JOBS");
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned jobs = std::clamp(jobsVariable ? unsigned(std::atoi(jobsVariable)) : cores, 1u, unsigned(reports.size()));
  std::vector<std::thread> workers;
  for (unsigned j = 0; j < jobs; ++j)
    workers.emplace_back([&] {
      for (unsigned i = next++; i < reports.size(); i = next++) {
        CarmenOptions mine = o;
        mine.seed = first + i;
        reports[i] = runCarmen(log, mine);
      }
    });
  for (std::thread &w : workers) w.join();
  std::vector<double> ates;
  int passed = 0, duplicates = 0, failures = 0;
  for (unsigned seed = first; seed <= last; ++seed) {
    const RunReport &r = reports[seed - first];
    if (!r.ok) {
      std::fprintf(stderr, "seed %u: %s\n", seed, r.error.c_str());
      return 1;
    }
    const RobotFigures &rr = r.robots.at(1);
    const double ratio = rr.deadReckoningAteRmse / std::max(rr.ateRmse, 1e-9);
    const auto counter = [&](const char *name) {
      const auto it = r.counters.find(name);
      return it == r.counters.end() ? 0L : it->second;
    };
    std::printf(
        "seed %3u  ate %7.3f m  dead reckoning %7.3f m  ratio %6.1f  nees %8.1f (%4.1f %% above bound)  lines %4d  "
        "duplicates %d (before final merge %ld)  consistency failures %ld  %.2f s\n",
        seed, rr.ateRmse, rr.deadReckoningAteRmse, ratio, rr.neesMean, 100.0 * rr.neesShareAbove, r.features.lines,
        r.features.duplicates, counter("duplicates_before_final_merge"), r.consistencyFailures, r.wallSeconds);
    std::fflush(stdout);
    ates.push_back(rr.ateRmse);
    passed += ratio >= 5.0 ? 1 : 0;
    duplicates += r.features.duplicates;
    failures += r.consistencyFailures > 0 ? 1 : 0;
  }
  std::sort(ates.begin(), ates.end());
  std::printf(
      "seeds %u-%u: ATE median %.3f m, max %.3f m, >= 5x below dead reckoning %d of %zu, "
      "duplicates %d, runs with a failed consistency check %d\n",
      first, last, ates[ates.size() / 2], ates.back(), passed, ates.size(), duplicates, failures);
  return 0;
}
