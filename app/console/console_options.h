#pragma once
// What `cairn [window options]` asked for, parsed once so MainWindow and the tests share it.

#include <QString>
#include <QStringList>

namespace cairn::console {

struct ConsoleOptions {
  bool simulate = true;           ///< start the built-in simulated team
  int simulatedRobots = 3;        ///< ids 1..N
  QStringList linkUris;           ///< extra links, LinkSettings::fromUri() syntax
  QString screenshotPath;         ///< save a picture of the window before quitting
  double quitAfterSeconds = 0;    ///< 0: run until closed
  QString initialTab;             ///< "sensors", "waypoints", "settings", "packets" or "links": the tab shown first
};

struct ConsoleOptionsParse {
  ConsoleOptions options;
  QString error;        ///< for people; empty when the arguments were fine
  bool helpRequested = false;
  bool ok() const { return error.isEmpty(); }
};

/// Parses the window options (the arguments after the program name). Qt's own
/// single-dash options (-platform X, -style X, …) are skipped and left to QApplication.
ConsoleOptionsParse parseConsoleOptions(const QStringList &arguments);
/// The help text of the window options.
QString consoleOptionsHelp();

constexpr int kMaxSimulatedRobots = 32;

}  // namespace cairn::console
