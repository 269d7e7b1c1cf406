#pragma once
// `cairn run --deployment FILE`: the control center and every coordinator of a deployment
// as separate processes on this machine, exactly as they run on several machines (`cairn
// center …`, `cairn run --scenario … --center udp:…`), optionally through a fault-injecting
// UDP relay (`cairn relay`) between the coordinators and the center; then the figures of
// the global map against the true walls, of each recovered coordinator frame against the
// deployment's, and of the link.
// Needs a running QCoreApplication; blocks in a local event loop until the processes end.

#include "center/deployment.h"

#include <QJsonObject>
#include <QString>

#include <optional>

namespace cairn::center {

/// The relay's rates (each 0 … 1) and seed; all 0: no relay.
struct RelayFaults {
  double loss = 0.0, duplicate = 0.0, reorder = 0.0, corrupt = 0.0;
  double replay = 0.0;  ///< share recorded and sent again 3 s later (an attacker's replays)
  quint64 seed = 1;
  bool any() const { return loss > 0 || duplicate > 0 || reorder > 0 || corrupt > 0 || replay > 0; }
};

struct DeploymentRunOptions {
  Deployment deployment;
  double duration = 0.0;  ///< seconds; ≤ 0: the deployment's
  QString executable;     ///< the `cairn` to start; empty: this process's own executable
  QString workDirectory;  ///< keys, the parts' reports and logs; empty: a temporary folder
  QString databaseUri;    ///< the central database every part writes to; empty: one SQLite file each in workDirectory
  RelayFaults relay;
  /// Kill the center this many seconds into the run and start it again (≤ 0: never).
  double restartCenterAt = 0.0;
  /// Kill this coordinator at restartCoordinatorAt and start it again (0: none).
  int restartCoordinator = 0;
  double restartCoordinatorAt = 0.0;
  /// Attack the center while it runs: every second a datagram sealed with a guessed key that
  /// claims to be coordinator 1 and carries walls 500 m away, and a hello and such a map from
  /// a coordinator the deployment does not list, sealed with the right key.
  bool attack = false;
  quint16 centerPort = 0;   ///< 0: the deployment's (two runs side by side need two ports)
  quint64 seedOffset = 0;   ///< added to every coordinator's robots' noise seeds (cairn run --seed-offset)
  double exploreAt = -1.0;  ///< ≥ 0: the center explores with every robot from this many seconds in
};

struct DeploymentRunResult {
  bool ok = false;
  QString error;
  QJsonObject report;  ///< the deployment's figures (docs/center.md lists the keys)
};

DeploymentRunResult runDeployment(const DeploymentRunOptions &options);
/// The report's figures as lines for people (what `cairn run --deployment` prints).
QString deploymentSummary(const QJsonObject &report);

}  // namespace cairn::center
