// `cairn run` at any speed (issue 19): a shipped scenario over several seeds in real time
// (each robot on its own clock) and on the stepped clock (--speed max, or a factor), with
// the same robots, tours and seeds. Prints, per mode, the wall time of each run, the team's
// mean SLAM ATE, the dead-reckoning ATE and the line-map RMSE: median and range over the
// seeds, so a faster mode can be seen to give the same figures in distribution. Figures,
// no assertions.
//   bench_run_speed [--scenario NAME|FILE] [--seeds N] [--first-seed S] [--duration S]
//                   [--modes real,max,20] [--per-seed]
// Default: thesis-office, 10 seeds from 11, its 120 s, modes real and max.
#include "runtime/scenario.h"
#include "runtime/scenario_run.h"
#include "support/seed_spread.h"

#include <QCoreApplication>
#include <QStandardPaths>
#include <QStringList>
#include <QTemporaryDir>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <vector>

namespace {

using namespace cairn;
using cairn::testing::spreadOf;

struct Mode {
  QString name;
  std::optional<double> speed;  ///< none: real time
};

struct Figures {
  std::vector<double> wall, ate, deadReckoning, lineRmse, missedWalls;
  int failures = 0;
};

void printSpread(const char *name, const std::vector<double> &values, const char *unit, int precision) {
  const auto r = spreadOf(values);
  if (r.n == 0) {
    std::printf("    %-22s none\n", name);
    return;
  }
  std::printf("    %-22s median %8.*f %-2s range %8.*f … %-8.*f (n=%zu)\n", name, precision, r.median, unit, precision, r.min,
              precision, r.max, r.n);
}

}  // namespace

int main(int argc, char **argv) {
  QCoreApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);  // nothing lands in the user's data folder
  QString scenarioName = QStringLiteral("thesis-office");
  int seeds = 10;
  quint64 firstSeed = 11;
  double duration = 0.0;
  bool perSeed = false;
  std::vector<Mode> modes{{QStringLiteral("real time"), std::nullopt}, {QStringLiteral("max"), 0.0}};
  for (int i = 1; i < argc; ++i) {
    const bool more = i + 1 < argc;
    if (!std::strcmp(argv[i], "--scenario") && more)
      scenarioName = QString::fromLocal8Bit(argv[++i]);
    else if (!std::strcmp(argv[i], "--seeds") && more)
      seeds = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--first-seed") && more)
      firstSeed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--duration") && more)
      duration = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--per-seed"))
      perSeed = true;
    else if (!std::strcmp(argv[i], "--modes") && more) {
      modes.clear();
      for (const QString &m : QString::fromLocal8Bit(argv[++i]).split(',', Qt::SkipEmptyParts)) {
        bool ok = false;
        const double x = m.toDouble(&ok);
        if (m == "real")
          modes.push_back({QStringLiteral("real time"), std::nullopt});
        else if (m == "max")
          modes.push_back({QStringLiteral("max"), 0.0});
        else if (ok && x > 0)
          modes.push_back({QStringLiteral("%1x").arg(x), x});
        else {
          std::fprintf(stderr, "bench_run_speed: --modes takes real, max or factors, not '%s'\n", qPrintable(m));
          return 2;
        }
      }
    } else {
      std::fprintf(stderr, "bench_run_speed: unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  QString error;
  const auto scenario = runtime::loadScenario(runtime::resolveScenarioPath(scenarioName), &error);
  if (!scenario) {
    std::fprintf(stderr, "bench_run_speed: %s\n", qPrintable(error));
    return 1;
  }
  const double seconds = duration > 0 ? duration : scenario->duration;
  std::printf("%s, %zu robots, %.0f s simulated, seeds %llu–%llu\n", qPrintable(scenario->name), size_t(scenario->robots.size()),
              seconds, (unsigned long long)firstSeed, (unsigned long long)(firstSeed + quint64(seeds) - 1));
  QTemporaryDir dir;
  for (const Mode &mode : modes) {
    Figures f;
    for (int k = 0; k < seeds; ++k) {
      runtime::ScenarioRunOptions options;
      options.scenario = *scenario;
      // One seed per run for the whole team: robot i gets seed·16 + i, so no two runs share noise.
      for (runtime::ScenarioRobot &r : options.scenario.robots) r.seed = (firstSeed + quint64(k)) * 16 + quint64(r.id);
      options.duration = seconds;
      options.speed = mode.speed;
      options.databaseUri = dir.filePath(QStringLiteral("run-%1-%2.sqlite").arg(mode.name.left(4)).arg(k));
      const runtime::ScenarioRunResult r = runtime::runScenario(options);
      if (!r.ok) {
        ++f.failures;
        std::printf("  %s seed %llu: failed: %s\n", qPrintable(mode.name), (unsigned long long)(firstSeed + k),
                    qPrintable(r.error));
        continue;
      }
      double ate = 0, dr = 0;
      for (const auto &[id, rf] : r.report.robots) {
        ate += rf.ateRmse;
        dr += rf.deadReckoningAteRmse;
      }
      ate /= double(r.report.robots.size());
      dr /= double(r.report.robots.size());
      const double wall = r.clock ? r.clock->wallSeconds : r.report.wallSeconds;
      f.wall.push_back(wall);
      f.ate.push_back(ate);
      f.deadReckoning.push_back(dr);
      f.lineRmse.push_back(r.report.map.lineRmse);
      f.missedWalls.push_back(r.report.map.missedWalls);
      if (perSeed)
        std::printf("  %-9s seed %3llu: wall %6.1f s, ATE %.3f m, dead reckoning %.3f m, line RMSE %.3f m, %d missed walls\n",
                    qPrintable(mode.name), (unsigned long long)(firstSeed + k), wall, ate, dr, r.report.map.lineRmse,
                    r.report.map.missedWalls);
      std::fflush(stdout);
    }
    std::printf("  %s (%d runs, %d failed):\n", qPrintable(mode.name), seeds, f.failures);
    printSpread("wall time", f.wall, "s", 1);
    printSpread("ATE (team mean)", f.ate, "m", 3);
    printSpread("dead-reckoning ATE", f.deadReckoning, "m", 3);
    printSpread("line RMSE", f.lineRmse, "m", 3);
    printSpread("missed walls", f.missedWalls, "", 0);
    std::fflush(stdout);
  }
  return 0;
}
