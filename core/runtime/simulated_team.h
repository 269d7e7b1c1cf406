#pragma once
// The built-in simulated team: N `cairn-robot` processes (the firmware's host build),
// each on a pseudo-terminal whose path is a symlink in a private runtime folder, so the
// console opens them as ordinary serial links. Owns the processes; stop() ends them.
// Either N robots in cairn-robot's default room, or the robots of a scenario (world, start
// pose, seed, wheel error; optionally each writing its ground truth to a file).
// Thread affinity: the thread that created it (QProcess signals).

#include <QList>
#include <QObject>
#include <QString>
#include <QStringList>

#include <memory>

class QProcess;
class QTemporaryDir;

namespace cairn::runtime {

struct Scenario;

class SimulatedTeam : public QObject {
  Q_OBJECT
 public:
  explicit SimulatedTeam(QObject *parent = nullptr);
  ~SimulatedTeam() override;  ///< stops the robots still running

  /// $CAIRN_ROBOT_BIN, else `cairn-robot` next to this executable; empty plus why when missing.
  static QString findRobotProgram(QString *why);

  /// Starts robots 1..count. False (with a message) when the program or the folders are
  /// missing; a robot that fails later is reported by robotFailed.
  bool start(int count, QString *error);
  /// Starts the scenario's robots in its world at their start poses. With a truth
  /// directory set, robot N writes its true pose to DIR/robot-N.truth (truthPath()).
  bool start(const Scenario &scenario, QString *error);
  /// Where robots started after this call write their ground truth; empty: nowhere.
  void setTruthDirectory(const QString &directory) { truthDirectory_ = directory; }
  /// Robots started after this call run on this clock file (SteppedClock), the k-th started
  /// in slot k; empty: real time.
  void setClockFile(const QString &path) { clockPath_ = path; }
  /// Robot `id`'s ground-truth file (lines "WALL_S DEVICE_S X Y THETA"), or empty.
  QString truthPath(int id) const;
  /// SIGTERM to every robot, then SIGKILL to those still running after `graceMs`.
  void stop(int graceMs = 1500);

  /// The symlink the console opens as robot `id`'s serial port.
  QString ptyLinkPath(int id) const;
  QList<int> robotIds() const;
  int runningCount() const;
  QString program() const { return program_; }

 signals:
  /// The robot printed its pseudo-terminal: the link can open it now.
  void robotStarted(int id, const QString &pty);
  /// The robot could not start or ended by itself; the message says what happened.
  void robotFailed(int id, const QString &message);

 private:
  struct Robot {
    int id = 0;
    QProcess *process = nullptr;
    QString ptyLink;
    QString truthPath;
    QString lastOutput;  ///< last line it printed, for the failure message
  };

  struct Spec {
    int id = 0;
    QStringList extraArguments;  ///< after the transport and EEPROM arguments
    QString truthPath;
  };
  bool startRobots(const QList<Spec> &specs, QString *error);
  void readOutput(Robot &robot);
  Robot *robotOf(QProcess *process);

  QString program_;
  QString truthDirectory_;
  QString clockPath_;
  std::unique_ptr<QTemporaryDir> runtimeDir_;
  QList<Robot> robots_;
  bool stopping_ = false;
};

}  // namespace cairn::runtime
