#pragma once
// One real robot for the end-to-end tests: `cairn-robot` on a pseudo-terminal in a
// temporary folder, and, for the headless tests, the console side a test needs around it
// (a serial Link with fast reconnect, a Coordinator with the built-in layout, optionally
// an SQLite ReportWriter and SessionRecorder). Like QGroundControl's MockLink, but with
// the firmware's real host build behind the link.

#include "support/fake_robot_pty.h"
#include "links/link.h"
#include "store/store_settings.h"
#include "team/coordinator.h"

#include <QProcess>
#include <QString>
#include <QStringList>
#include <QTemporaryDir>

#include <memory>

namespace cairn {
class ReportWriter;
class SessionRecorder;
}  // namespace cairn

namespace cairn::testing {

/// The firmware's host build in the build tree (CAIRN_BIN_DIR "/cairn-robot").
QString robotProgram();
/// Empty when robotProgram() is there and executable, else why not ("… is not built").
QString robotProgramProblem();
/// Points CAIRN_ROBOT_BIN (where the console and the team runtime look for the robot
/// program) at robotProgram(); returns robotProgramProblem(), for a QSKIP.
QString simulateWithRobotProgram();

/// A `cairn-robot --id ID --pty --pty-link PTY --eeprom EEPROM [more…]` process. The
/// terminal and the EEPROM file sit in a temporary folder of its own (or `folder`); the
/// destructor stops the robot (SIGTERM, then kill).
class RobotProcess {
 public:
  explicit RobotProcess(uint8_t id, QStringList moreArguments = {}, const QString &folder = {});
  ~RobotProcess();
  RobotProcess(const RobotProcess &) = delete;
  RobotProcess &operator=(const RobotProcess &) = delete;

  /// Starts the robot; empty, or why it did not start (program missing, failed to start,
  /// its terminal did not appear within `ptyTimeoutMs`). `ptyTimeoutMs` 0: do not wait.
  QString start(int ptyTimeoutMs = 5000);
  /// Stops it (SIGTERM); false if it was still running after `timeoutMs` (then killed).
  bool stop(int timeoutMs = 5000);
  bool isRunning() const { return process_.state() != QProcess::NotRunning; }

  uint8_t id() const { return id_; }
  /// The symlink to the robot's side of the terminal (what a serial link opens).
  QString ptyPath() const { return ptyPath_; }
  /// `serial:PTY@baud`, the link URI for the console.
  QString serialUri(int baud = 57600) const;
  /// A file in the robot's folder (a database beside it, …).
  QString filePath(const QString &name) const;
  QProcess &process() { return process_; }

 private:
  uint8_t id_;
  QStringList moreArguments_;
  std::unique_ptr<QTemporaryDir> ownDir_;
  QString folder_, ptyPath_, eepromPath_;
  QProcess process_;
};

/// The scripted robot's side of a headless test: a FakeRobotPty, a serial Link to it and a
/// Coordinator on that link. Construct, check start(), write reports into `pty`.
struct ScriptedTeam {
  FakeRobotPty pty;
  std::unique_ptr<Link> link;
  std::unique_ptr<Coordinator> coordinator;
  /// Builds the link and coordinator and waits for the link to be up; empty, or what failed.
  QString start(ProtocolLayoutPtr layout, CoordinatorOptions options = {});
  ~ScriptedTeam();  ///< the coordinator first, then the link, then the terminal
};

/// A robot process and the console side of a headless end-to-end test. Construct, check
/// start(), connect to coordinator() (and recordTo()), then startLink().
class TeamHarness {
 public:
  /// Robot `robot` started with `robotArguments` (after --id, --pty, --pty-link and
  /// --eeprom); with `databaseFile` (a file name in the temporary folder) the reports are
  /// recorded there as session `sessionName`.
  explicit TeamHarness(uint8_t robot, QStringList robotArguments = {}, QString databaseFile = {},
                       QString sessionName = QStringLiteral("test"));
  ~TeamHarness();
  TeamHarness(const TeamHarness &) = delete;
  TeamHarness &operator=(const TeamHarness &) = delete;

  /// Starts the robot, creates the link and the coordinator, and (with databaseFile) the
  /// writer and recorder with a session begun and attached. Empty, or what failed. The
  /// link is not started yet, so that the test connects its signals first.
  QString start();
  /// Starts the link (reconnects every 50–200 ms while the terminal is not there).
  void startLink();
  /// Ends the session (if recording) and stops the robot; false if it did not stop.
  bool stop(int timeoutMs = 5000);

  RobotProcess &robot() { return robot_; }
  Link *link() { return link_.get(); }
  Coordinator *coordinator() { return coordinator_.get(); }
  ReportWriter *writer() { return writer_.get(); }
  SessionRecorder *recorder() { return recorder_.get(); }
  const StoreSettings &store() const { return store_; }
  QString filePath(const QString &name) const { return robot_.filePath(name); }

 private:
  QString databaseFile_, sessionName_;
  RobotProcess robot_;
  std::unique_ptr<Link> link_;
  std::unique_ptr<Coordinator> coordinator_;
  StoreSettings store_;
  std::unique_ptr<ReportWriter> writer_;
  std::unique_ptr<SessionRecorder> recorder_;
  bool recording_ = false;
};

}  // namespace cairn::testing
