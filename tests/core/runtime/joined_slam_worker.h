#pragma once
// The SLAM worker of the headless end-to-end tests (test_depth_pipeline,
// test_landmark_pipeline): on the test's thread, so its slots are called directly as the
// runtime's queued calls would be on the SLAM thread, keeping its latest snapshot and its
// problems; the robot joins at its known start pose (the filter works in the world frame)
// when the coordinator first hears from it. Header-only, for the tests of this folder.

#include "runtime/slam_worker.h"
#include "team/coordinator.h"

#include <QDateTime>
#include <QStringList>

#include <optional>

namespace cairn::testing {

struct JoinedSlamWorker {
  JoinedSlamWorker(Coordinator &coordinator, uint8_t robot, double x, double y, double theta) {
    QObject::connect(&worker, &runtime::SlamWorker::snapshotReady, &worker, [this](const slam::SlamSnapshot &s) { latest = s; });
    QObject::connect(&worker, &runtime::SlamWorker::problem, &worker, [this](const QString &m) { problems << m; });
    QObject::connect(&coordinator, &Coordinator::robotDiscovered, &worker, [this, robot, x, y, theta](uint8_t id) {
      if (id != robot || joined) return;
      joined = true;
      worker.addRobot(robot, x, y, theta, QDateTime::currentMSecsSinceEpoch() / 1000.0);
    });
  }

  runtime::SlamWorker worker;
  std::optional<slam::SlamSnapshot> latest;
  QStringList problems;
  bool joined = false;  ///< the robot was added: feed the worker from now on
};

}  // namespace cairn::testing
