#include "support/team_harness.h"

#include "protocol/layout_loader.h"
#include "recording/session_recorder.h"
#include "store/report_writer.h"

#include <QDeadlineTimer>
#include <QFileInfo>
#include <QTest>

namespace cairn::testing {

QString robotProgram() { return QStringLiteral(CAIRN_BIN_DIR "/cairn-robot"); }

QString robotProgramProblem() {
  if (QFileInfo(robotProgram()).isExecutable()) return {};
  return QStringLiteral("cairn-robot is not built (ninja cairn-robot): no %1").arg(robotProgram());
}

QString simulateWithRobotProgram() {
  qputenv("CAIRN_ROBOT_BIN", robotProgram().toLocal8Bit());
  return robotProgramProblem();
}

QString ScriptedTeam::start(ProtocolLayoutPtr layout, CoordinatorOptions options) {
  if (!pty.isOpen()) return pty.error();
  link = std::make_unique<Link>(*LinkSettings::fromUri(QStringLiteral("serial:") + pty.slavePath()));
  coordinator = std::make_unique<Coordinator>(std::move(layout), options);
  coordinator->addLink(link.get());
  link->start();
  if (!QTest::qWaitFor([this] { return link->state() == LinkState::Up; }, 5000))
    return QStringLiteral("the link to %1 is %2, not up").arg(pty.slavePath(), toString(link->state()));
  return {};
}

ScriptedTeam::~ScriptedTeam() {
  coordinator.reset();
  link.reset();
}

RobotProcess::RobotProcess(uint8_t id, QStringList moreArguments, const QString &folder)
    : id_(id), moreArguments_(std::move(moreArguments)), folder_(folder) {
  if (folder_.isEmpty()) {
    ownDir_ = std::make_unique<QTemporaryDir>();
    folder_ = ownDir_->isValid() ? ownDir_->path() : QString();
  }
  ptyPath_ = filePath(QStringLiteral("robot-%1.pty").arg(id_));
  eepromPath_ = filePath(QStringLiteral("robot-%1.eeprom").arg(id_));
  process_.setProgram(robotProgram());
  process_.setProcessChannelMode(QProcess::ForwardedErrorChannel);
}

RobotProcess::~RobotProcess() { stop(3000); }

QString RobotProcess::filePath(const QString &name) const { return folder_ + QLatin1Char('/') + name; }

QString RobotProcess::serialUri(int baud) const { return QStringLiteral("serial:%1@%2").arg(ptyPath_).arg(baud); }

QString RobotProcess::start(int ptyTimeoutMs) {
  if (const QString problem = robotProgramProblem(); !problem.isEmpty()) return problem;
  if (folder_.isEmpty()) return QStringLiteral("no temporary folder for robot %1").arg(id_);
  if (isRunning()) return QStringLiteral("robot %1 is running already").arg(id_);
  process_.setArguments(QStringList{QStringLiteral("--id"), QString::number(id_), QStringLiteral("--pty"),
                                    QStringLiteral("--pty-link"), ptyPath_, QStringLiteral("--eeprom"), eepromPath_} +
                        moreArguments_);
  process_.start();
  if (!process_.waitForStarted(5000))
    return QStringLiteral("cairn-robot %1 failed to start: %2").arg(id_).arg(process_.errorString());
  if (ptyTimeoutMs <= 0) return {};
  const QDeadlineTimer deadline(ptyTimeoutMs);
  while (!QFileInfo::exists(ptyPath_)) {
    if (process_.state() == QProcess::NotRunning)
      return QStringLiteral("cairn-robot %1 exited at start (code %2)").arg(id_).arg(process_.exitCode());
    if (deadline.hasExpired())
      return QStringLiteral("cairn-robot %1 made no terminal %2 in %3 ms").arg(id_).arg(ptyPath_).arg(ptyTimeoutMs);
    QTest::qWait(20);
  }
  return {};
}

bool RobotProcess::stop(int timeoutMs) {
  if (process_.state() == QProcess::NotRunning) return true;
  process_.terminate();  // SIGTERM: the firmware host build exits cleanly
  if (process_.waitForFinished(timeoutMs)) return true;
  process_.kill();
  process_.waitForFinished(1000);
  return false;
}

TeamHarness::TeamHarness(uint8_t robot, QStringList robotArguments, QString databaseFile, QString sessionName)
    : databaseFile_(std::move(databaseFile)), sessionName_(std::move(sessionName)), robot_(robot, std::move(robotArguments)) {}

TeamHarness::~TeamHarness() { stop(3000); }

QString TeamHarness::start() {
  if (const QString problem = robot_.start(0); !problem.isEmpty()) return problem;
  QString error;
  auto settings = LinkSettings::fromUri(robot_.serialUri(115200), &error);
  if (!settings) return QStringLiteral("no serial link to %1: %2").arg(robot_.ptyPath(), error);
  settings->reconnectMinMs = 50;
  settings->reconnectMaxMs = 200;
  link_ = std::make_unique<Link>(*settings);
  coordinator_ = std::make_unique<Coordinator>(builtinRobotLayout());
  coordinator_->addLink(link_.get());
  if (databaseFile_.isEmpty()) return {};
  store_ = StoreSettings::sqliteFile(filePath(databaseFile_));
  writer_ = std::make_unique<ReportWriter>(store_);
  if (const QString e = writer_->start(); !e.isEmpty()) return QStringLiteral("the report writer did not start: %1").arg(e);
  recorder_ = std::make_unique<SessionRecorder>(store_, writer_.get());
  if (const QString e = recorder_->begin(sessionName_); !e.isEmpty()) return QStringLiteral("no session: %1").arg(e);
  recording_ = true;
  recorder_->attachCoordinator(coordinator_.get());
  return {};
}

void TeamHarness::startLink() {
  if (link_) link_->start();
}

bool TeamHarness::stop(int timeoutMs) {
  if (recording_) {
    recorder_->end();
    recording_ = false;
  }
  return robot_.stop(timeoutMs);
}

}  // namespace cairn::testing
