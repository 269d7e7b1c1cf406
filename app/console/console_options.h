#pragma once
// What `cairn [window options]` asked for, parsed once so MainWindow and the tests share it.

#include "runtime/pose_fusion_feed.h"

#include <QString>
#include <QStringList>

namespace cairn::console {

struct ConsoleOptions {
  bool simulate = true;         ///< start the built-in simulated team
  int simulatedRobots = 3;      ///< ids 1..N
  QStringList linkUris;         ///< extra links, LinkSettings::fromUri() syntax
  QString screenshotPath;       ///< save a picture of the window before quitting
  double quitAfterSeconds = 0;  ///< 0: run until closed
  QString initialTab;           ///< "sensors", "waypoints", "settings", "packets" or "links": the tab shown first
  qint64 viewSession = 0;       ///< --view-session: the 3D tab shows this recorded session of --db (0: live)
  double viewSessionAt = 1.0;   ///< … up to this fraction of its length
  // The embedded defaults of the command line (parseConsoleOptions) differ from those of a
  // default-constructed struct, which the tests use: a window built in code records nothing
  // and starts plain robots unless asked.
  /// The simulated team's scenario (file or shipped name); empty: simulatedRobots plain
  /// robots in cairn-robot's room. The command line's default is kDefaultScenario unless
  /// --sim-robots is given.
  QString scenario;
  QString databaseUri;      ///< --db; empty: the default SQLite file
  bool record = false;      ///< record the session; the command line's default is true (--no-db: false)
  QString localizeAgainst;  ///< a line-map XML: SLAM in localization mode against it (walls fixed)
  runtime::MotionSource motion = runtime::MotionSource::Wheels;  ///< --motion: SLAM's motion input
  /// --center: a deployment (file or shipped name); the window is then the control center
  /// (center_window.h) instead of the coordinator's, with --key and --port for it.
  QString centerDeployment;
  QString centerKey;        ///< --key; empty: the deployment's
  quint16 centerPort = 0;   ///< --port; 0: the deployment's
  double exploreAt = -1.0;  ///< --explore-at: with --center, press Explore this many seconds in (< 0: never)
  bool isCenter() const { return !centerDeployment.isEmpty(); }
  /// --center udp:HOST:PORT --coordinator N --key FILE: this console reports to a control
  /// center as coordinator N (center/coordinator_uplink.h).
  QString reportTo;
  int coordinatorId = 0;
};

/// The scenario the console starts when nothing else is asked for.
inline constexpr const char *kDefaultScenario = "thesis-office";

struct ConsoleOptionsParse {
  ConsoleOptions options;
  QString error;  ///< for people; empty when the arguments were fine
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
