#include "runtime/simulated_team.h"

#include "runtime/scenario.h"

#include <QCoreApplication>
#include <QDeadlineTimer>
#include <QDir>
#include <QFileInfo>
#include <QLoggingCategory>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>

#include <algorithm>

#ifdef Q_OS_LINUX
#include <csignal>
#include <sys/prctl.h>
#endif

namespace cairn::runtime {

Q_LOGGING_CATEGORY(lcSim, "cairn.runtime.sim")

SimulatedTeam::SimulatedTeam(QObject *parent) : QObject(parent) {}

SimulatedTeam::~SimulatedTeam() { stop(); }

QString SimulatedTeam::findRobotProgram(QString *why) {
  const QString fromEnv = qEnvironmentVariable("CAIRN_ROBOT_BIN");
  const QString path = fromEnv.isEmpty() ? QCoreApplication::applicationDirPath() + QStringLiteral("/cairn-robot") : fromEnv;
  const QFileInfo info(path);
  if (info.isFile() && info.isExecutable()) return info.absoluteFilePath();
  if (why)
    *why =
        fromEnv.isEmpty()
            ? QStringLiteral("no simulated robots: %1 not found (build the cairn-robot target or set CAIRN_ROBOT_BIN)").arg(path)
            : QStringLiteral("no simulated robots: CAIRN_ROBOT_BIN=%1 is not an executable file").arg(path);
  return {};
}

bool SimulatedTeam::start(int count, QString *error) {
  QList<Spec> specs;
  for (int id = 1; id <= count; ++id) specs.append(Spec{id, {}, {}});
  return startRobots(specs, error);
}

bool SimulatedTeam::start(const Scenario &scenario, QString *error) {
  if (!truthDirectory_.isEmpty() && !QDir().mkpath(truthDirectory_)) {
    if (error) *error = QStringLiteral("no simulated robots: cannot make %1").arg(truthDirectory_);
    return false;
  }
  QList<Spec> specs;
  for (const ScenarioRobot &r : scenario.robots) {
    Spec spec;
    spec.id = r.id;
    spec.extraArguments = {QStringLiteral("--world"), scenario.worldPath, QStringLiteral("--pose"),
                           QStringLiteral("%1,%2,%3").arg(r.x, 0, 'g', 10).arg(r.y, 0, 'g', 10).arg(r.theta, 0, 'g', 10)};
    if (r.seed) spec.extraArguments << QStringLiteral("--seed") << QString::number(*r.seed);
    if (r.wheelError) spec.extraArguments << QStringLiteral("--wheel-error") << QString::number(*r.wheelError, 'g', 10);
    for (auto [option, mount] : {std::pair{"--laser-mount", &r.laserMount}, std::pair{"--depth-mount", &r.depthMount},
                                 std::pair{"--landmark-mount", &r.landmarkMount}})
      if (*mount)
        spec.extraArguments << QLatin1String(option)
                            << QStringLiteral("%1,%2,%3")
                                   .arg((*mount)->x(), 0, 'g', 10)
                                   .arg((*mount)->y(), 0, 'g', 10)
                                   .arg((*mount)->z() * 180.0 / M_PI, 0, 'g', 10);
    if (r.linkLatencyMs)
      spec.extraArguments << QStringLiteral("--link-delay")
                          << QStringLiteral("%1,%2").arg(*r.linkLatencyMs).arg(r.linkJitterMs.value_or(0));
    if (r.clockDriftPpm) spec.extraArguments << QStringLiteral("--clock-drift") << QString::number(*r.clockDriftPpm, 'g', 10);
    if (!r.sensors.isEmpty()) spec.extraArguments << QStringLiteral("--sensors") << r.sensors.join(QLatin1Char(','));
    if (r.vision)
      spec.extraArguments << QStringLiteral("--vision")
                          << QStringLiteral("%1,%2,%3,%4,%5")
                                 .arg(r.vision->rateHz, 0, 'g', 10)
                                 .arg(r.vision->latency, 0, 'g', 10)
                                 .arg(r.vision->sigmaDeg, 0, 'g', 10)
                                 .arg(r.vision->boundDeg, 0, 'g', 10)
                                 .arg(r.vision->dropout, 0, 'g', 10);
    // The default sensor set carries the landmark reader; a listed set only when it names it.
    if (!scenario.landmarksPath.isEmpty() && (r.sensors.isEmpty() || r.sensors.contains(QStringLiteral("landmarks"))))
      spec.extraArguments << QStringLiteral("--landmarks") << scenario.landmarksPath;
    if (!truthDirectory_.isEmpty()) {
      spec.truthPath = QDir(truthDirectory_).absoluteFilePath(QStringLiteral("robot-%1.truth").arg(r.id));
      spec.extraArguments << QStringLiteral("--truth") << spec.truthPath;
    }
    specs.append(spec);
  }
  return startRobots(specs, error);
}

bool SimulatedTeam::startRobots(const QList<Spec> &specs, QString *error) {
  auto fail = [error](const QString &why) {
    if (error) *error = why;
    return false;
  };
  if (!robots_.isEmpty()) return fail(QStringLiteral("the simulated team is already running"));
  program_ = findRobotProgram(error);
  if (program_.isEmpty()) return false;

  QString runtimeBase = QStandardPaths::writableLocation(QStandardPaths::RuntimeLocation);
  if (runtimeBase.isEmpty()) runtimeBase = QDir::tempPath();
  runtimeDir_ = std::make_unique<QTemporaryDir>(runtimeBase + QStringLiteral("/cairn-sim-XXXXXX"));
  if (!runtimeDir_->isValid())
    return fail(
        QStringLiteral("no simulated robots: cannot make a folder in %1: %2").arg(runtimeBase, runtimeDir_->errorString()));
  const QString dataDir = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/sim");
  if (!QDir().mkpath(dataDir)) return fail(QStringLiteral("no simulated robots: cannot make %1").arg(dataDir));

  stopping_ = false;
  for (int index = 0; index < specs.size(); ++index) {
    const Spec &spec = specs[index];
    const int id = spec.id;
    Robot robot;
    robot.id = id;
    robot.truthPath = spec.truthPath;
    robot.ptyLink = runtimeDir_->filePath(QStringLiteral("robot-%1.pty").arg(id));
    robot.process = new QProcess(this);
    robot.process->setProcessChannelMode(QProcess::MergedChannels);
    robot.process->setProgram(program_);
#ifdef Q_OS_LINUX
    // If the console dies without stop() (a crash, SIGKILL), the kernel ends the robots too.
    robot.process->setChildProcessModifier([] { ::prctl(PR_SET_PDEATHSIG, SIGTERM); });
#endif
    // Scenario robots start from the firmware defaults every run (an EEPROM in the private
    // folder), so a scenario is repeatable; the plain team keeps its settings between runs.
    const QString eeprom = spec.extraArguments.isEmpty() ? dataDir + QStringLiteral("/robot-%1.eeprom").arg(id)
                                                         : runtimeDir_->filePath(QStringLiteral("robot-%1.eeprom").arg(id));
    QStringList arguments{QStringLiteral("--id"),
                          QString::number(id),
                          QStringLiteral("--pty"),
                          QStringLiteral("--pty-link"),
                          robot.ptyLink,
                          QStringLiteral("--eeprom"),
                          eeprom};
    arguments += spec.extraArguments;
    // On a stepped clock robot k takes slot k of its file (SteppedClock::start waits for all).
    if (!clockPath_.isEmpty()) arguments << QStringLiteral("--clock") << QStringLiteral("%1:%2").arg(clockPath_).arg(index);
    robot.process->setArguments(arguments);
    QProcess *process = robot.process;
    connect(process, &QProcess::readyRead, this, [this, process] {
      if (Robot *r = robotOf(process)) readOutput(*r);
    });
    connect(process, &QProcess::errorOccurred, this, [this, process](QProcess::ProcessError e) {
      if (e != QProcess::FailedToStart) return;  // crashes arrive through finished()
      if (Robot *r = robotOf(process))
        emit robotFailed(
            r->id, QStringLiteral("simulated robot %1: cannot start %2: %3").arg(r->id).arg(program_, process->errorString()));
    });
    connect(process, &QProcess::finished, this, [this, process](int code, QProcess::ExitStatus status) {
      Robot *r = robotOf(process);
      if (!r || stopping_) return;
      readOutput(*r);
      const QString how =
          status == QProcess::CrashExit ? QStringLiteral("crashed") : QStringLiteral("exited with code %1").arg(code);
      emit robotFailed(r->id, QStringLiteral("simulated robot %1 %2%3")
                                  .arg(r->id)
                                  .arg(how)
                                  .arg(r->lastOutput.isEmpty() ? QString() : QStringLiteral(": ") + r->lastOutput));
    });
    robots_.append(robot);
    qCInfo(lcSim) << "starting" << program_ << process->arguments().join(QLatin1Char(' '));
    process->start();
  }
  return true;
}

SimulatedTeam::Robot *SimulatedTeam::robotOf(QProcess *process) {
  for (Robot &r : robots_)
    if (r.process == process) return &r;
  return nullptr;
}

void SimulatedTeam::readOutput(Robot &robot) {
  while (robot.process->canReadLine()) {
    const QString line = QString::fromLocal8Bit(robot.process->readLine()).trimmed();
    if (line.isEmpty()) continue;
    if (line.startsWith(QLatin1String("PTY "))) {
      emit robotStarted(robot.id, line.mid(4));
      continue;
    }
    robot.lastOutput = line;
    qCInfo(lcSim).noquote() << QStringLiteral("robot %1: %2").arg(robot.id).arg(line);
  }
}

void SimulatedTeam::stop(int graceMs) {
  stopping_ = true;
  for (Robot &r : robots_)
    if (r.process->state() != QProcess::NotRunning) r.process->terminate();
  const QDeadlineTimer deadline(graceMs);
  for (Robot &r : robots_) {
    if (r.process->state() == QProcess::NotRunning) continue;
    if (!r.process->waitForFinished(static_cast<int>(std::max<qint64>(1, deadline.remainingTime())))) {
      qCWarning(lcSim) << "robot" << r.id << "ignored SIGTERM; killing it";
      r.process->kill();
      r.process->waitForFinished(1000);
    }
  }
  for (Robot &r : robots_) delete r.process;
  robots_.clear();
  runtimeDir_.reset();
}

QString SimulatedTeam::ptyLinkPath(int id) const {
  for (const Robot &r : robots_)
    if (r.id == id) return r.ptyLink;
  return {};
}

QString SimulatedTeam::truthPath(int id) const {
  for (const Robot &r : robots_)
    if (r.id == id) return r.truthPath;
  return {};
}

QList<int> SimulatedTeam::robotIds() const {
  QList<int> ids;
  for (const Robot &r : robots_) ids << r.id;
  return ids;
}

int SimulatedTeam::runningCount() const {
  int n = 0;
  for (const Robot &r : robots_) n += r.process->state() != QProcess::NotRunning;
  return n;
}

}  // namespace cairn::runtime
