// The control center (issue 17) on the shipped three-coordinator deployment, each run as
// separate processes of this machine exactly as `cairn run --deployment` starts them (the
// center, the relay, three coordinators with two simulated robots each), four runs side by
// side on their own ports:
//   known       building-3: frames given by the deployment;
//   unknown     building-3-unknown: the center finds every coordinator's frame;
//   faults      building-3 through a relay losing, duplicating and reordering 20 % of the
//               datagrams each and corrupting 1 %, with an attacker sending forged datagrams
//               and datagrams of a coordinator not in the deployment every second;
//   restarts    building-3 with the center killed and started again at 1/3 of the run and
//               coordinator 2 at 1/2.
// Printed per run: the global map against the true walls, each coordinator's placement and
// frame error, bytes per second per coordinator on the link, the datagrams refused by reason
// and the center's CPU time per global-map update; then the faulty run's line RMSE against
// the fault-free one. Figures, not assertions. --duration S (default 180) shortens the runs.
#include "center/deployment_run.h"

#include <QCoreApplication>
#include <QJsonObject>

#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

using namespace cairn;

namespace {

struct Run {
  const char *name;
  const char *deployment;
  center::DeploymentRunOptions options;
  center::DeploymentRunResult result;
};

}  // namespace

int main(int argc, char **argv) {
  QCoreApplication app(argc, argv);
  double duration = 180.0;
  for (int i = 1; i + 1 < argc; ++i)
    if (QByteArray(argv[i]) == "--duration") duration = std::atof(argv[i + 1]);
  const QString executable = QStringLiteral(CAIRN_BIN_DIR "/cairn");

  std::vector<Run> runs(4);
  runs[0] = {"known", "building-3", {}, {}};
  runs[1] = {"unknown", "building-3-unknown", {}, {}};
  runs[2] = {"faults", "building-3", {}, {}};
  runs[3] = {"restarts", "building-3", {}, {}};
  runs[2].options.relay = {0.2, 0.2, 0.2, 0.01, 7};
  runs[2].options.attack = true;
  runs[3].options.restartCenterAt = duration / 3.0;
  runs[3].options.restartCoordinator = 2;
  runs[3].options.restartCoordinatorAt = duration / 2.0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    QString error;
    const auto d = center::loadDeployment(center::resolveDeploymentPath(runs[i].deployment), &error);
    if (!d) {
      std::printf("bench_center: %s\n", qPrintable(error));
      return 1;
    }
    runs[i].options.deployment = *d;
    runs[i].options.duration = duration;
    runs[i].options.executable = executable;
    runs[i].options.centerPort = quint16(47920 + 10 * i);
  }
  std::printf("bench_center: 4 deployments of 3 coordinators x 2 robots, %.0f s each, side by side…\n", duration);
  std::fflush(stdout);
  std::vector<std::thread> threads;
  for (Run &r : runs) threads.emplace_back([&r] { r.result = center::runDeployment(r.options); });
  for (auto &t : threads) t.join();

  for (const Run &r : runs) {
    std::printf("\n== %s (%s%s)\n", r.name, r.deployment, r.options.relay.any() ? ", faulty relay, attacker" : "");
    if (!r.result.ok) {
      std::printf("failed: %s\n", qPrintable(r.result.error));
      continue;
    }
    std::printf("%s", qPrintable(center::deploymentSummary(r.result.report)));
  }
  if (runs[0].result.ok && runs[2].result.ok) {
    const double clean = runs[0].result.report.value("global_map").toObject().value("line_rmse").toDouble();
    const double faulty = runs[2].result.report.value("global_map").toObject().value("line_rmse").toDouble();
    std::printf("\nfaulty relay vs fault-free: line RMSE %.4f m vs %.4f m (difference %.4f m)\n", faulty, clean,
                std::abs(faulty - clean));
  }
  return 0;
}
