#pragma once
// What the console's window tests share (header-only, for the tests of this folder): the
// window's options for one real robot (a testing::RobotProcess the test started) or for
// the built-in simulated team, and showing and starting a window.

#include "console/console_options.h"
#include "console/main_window.h"
#include "support/team_harness.h"

namespace cairn::testing {

/// No simulated team, one serial link to `robot`.
inline console::ConsoleOptions consoleOn(const RobotProcess &robot) {
  console::ConsoleOptions options;
  options.simulate = false;
  options.linkUris = {robot.serialUri()};
  return options;
}

/// The built-in simulated team of `robots` cairn-robot processes (IDs 1…robots).
inline console::ConsoleOptions simulatedTeam(int robots) {
  console::ConsoleOptions options;
  options.simulatedRobots = robots;
  return options;
}

/// Shows and starts `window`; empty, or why its simulated team did not start.
inline QString showAndStart(console::MainWindow &window) {
  window.show();
  window.start();
  return window.simulationProblem();
}

}  // namespace cairn::testing
