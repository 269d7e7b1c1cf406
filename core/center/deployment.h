#pragma once
// A deployment: one control center and the coordinators that report to it, as one file
// (resources/deployments/*.json). `cairn run --deployment` starts every part of it as its own
// process on this machine; on several machines each runs its part (`cairn center
// --deployment F`, `cairn run --scenario S --center udp:HOST:PORT --coordinator N`).
//
// Format (paths relative to the file):
//   { "name": "building-3", "description": "…",
//     "center": {"port": 47800,          // UDP port the center listens on
//                "key": "FILE"},         // optional: the shared secret (64 hex digits, mode
//                                        // 0600); without it `cairn run --deployment`
//                                        // makes a fresh one for the run
//     "frames": "known" | "unknown",     // does the center get each coordinator's frame?
//     "duration": 180,                   // optional: seconds (default: the longest scenario)
//     "coordinators": [ {"id": 1, "scenario": "../scenarios/building-west.json"}, … ] }
//
// A coordinator's frame is its first robot's start pose (the coordinator maps in the frame
// its first robot starts in, as a real team does). With "known" frames the center is given
// them (x, y, θ of each coordinator's frame in the deployment's world frame); with
// "unknown" ones it must find them from the maps, and they are used only to judge it.

#include "center/center_messages.h"
#include "runtime/scenario.h"

#include <QList>
#include <QString>

#include <Eigen/Core>

#include <optional>

namespace cairn::center {

struct DeploymentCoordinator {
  int id = 0;            ///< 1 … kMaxCoordinatorId (center_messages.h), unique in the deployment
  QString scenarioPath;  ///< absolute
  runtime::Scenario scenario;
  Eigen::Vector3d frame = Eigen::Vector3d::Zero();  ///< its first robot's start pose, world frame
};

struct Deployment {
  QString path;  ///< absolute
  QString name;
  QString description;
  quint16 centerPort = 47800;
  QString keyPath;  ///< absolute, or empty: a key made for the run
  bool framesKnown = false;
  double duration = 0.0;  ///< seconds
  QList<DeploymentCoordinator> coordinators;

  const DeploymentCoordinator *coordinator(int id) const;
  /// The true walls every coordinator's scenario names (one building), or empty.
  QString wallsPath() const;
};

/// Errors read "SOURCE: FIELD: what is wrong"; every scenario is loaded and checked, robot IDs
/// are unique across the deployment and all scenarios share one world.
std::optional<Deployment> parseDeployment(const QByteArray &json, const QString &baseDir, const QString &sourceName,
                                          QString *error);
std::optional<Deployment> loadDeployment(const QString &path, QString *error);
/// A deployment given by file name, or by the name of a shipped one ("building-3").
QString resolveDeploymentPath(const QString &nameOrPath);

}  // namespace cairn::center
