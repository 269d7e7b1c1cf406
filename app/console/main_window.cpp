#include "main_window.h"

#include "simulated_team.h"

#include "protocol/layout_loader.h"
#include "widgets/link_status_widget.h"
#include "widgets/module_settings_widget.h"
#include "widgets/packet_log_widget.h"
#include "widgets/robot_list_widget.h"

#include <QAction>
#include <QCloseEvent>
#include <QDateTime>
#include <QLabel>
#include <QLoggingCategory>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>

namespace cairn::console {

Q_LOGGING_CATEGORY(lcConsole, "cairn.console")

namespace {
constexpr int kFrameIntervalMs = 40;  // ~25 Hz: packets are buffered, the views catch up per frame
constexpr int kStatusMessageMs = 5000;
qint64 nowMs() { return QDateTime::currentMSecsSinceEpoch(); }
}  // namespace

MainWindow::MainWindow(ConsoleOptions options, QWidget *parent) : QMainWindow(parent), options_(std::move(options)) {
  setWindowTitle(tr("Cairn — operator console"));
  coordinator_ = new Coordinator(builtinRobotLayout(), CoordinatorOptions{}, this);

  robotList_ = new widgets::RobotListWidget(this);
  packetLog_ = new widgets::PacketLogWidget(20000, this);
  moduleSettings_ = new widgets::ModuleSettingsWidget(this);
  linkStatus_ = new widgets::LinkStatusWidget(this);
  tabs_ = new QTabWidget(this);
  tabs_->addTab(packetLog_, tr("Packets"));
  tabs_->addTab(moduleSettings_, tr("Module Settings"));
  tabs_->addTab(linkStatus_, tr("Links"));

  auto *splitter = new QSplitter(Qt::Vertical, this);
  splitter->addWidget(robotList_);
  splitter->addWidget(tabs_);
  splitter->setStretchFactor(0, 1);
  splitter->setStretchFactor(1, 4);
  splitter->setSizes({150, 650});
  if (options_.initialTab == QLatin1String("settings")) tabs_->setCurrentWidget(moduleSettings_);
  if (options_.initialTab == QLatin1String("links")) tabs_->setCurrentWidget(linkStatus_);
  setCentralWidget(splitter);

  problem_ = new QLabel(this);
  problem_->setObjectName(QStringLiteral("problemLabel"));
  problem_->setStyleSheet(QStringLiteral("color: #c01010;"));
  summary_ = new QLabel(this);
  summary_->setObjectName(QStringLiteral("teamSummary"));
  statusBar()->addWidget(problem_, 1);
  statusBar()->addPermanentWidget(summary_);
  buildMenus();

  connect(coordinator_, &Coordinator::reportReceived, this, [this](const DecodedReport &report) {
    packetLog_->addReport(report);
    onReport(report);
  });
  connect(coordinator_, &Coordinator::decodeFailed, this,
          [this](uint8_t robot, const ReceivedPacket &packet, const QString &error) { packetLog_->addDecodeFailure(robot, packet, error); });
  connect(coordinator_, &Coordinator::robotDiscovered, this, [this](uint8_t robot) {
    const auto info = coordinator_->robot(robot);
    statusBar()->showMessage(tr("robot %1 found on %2").arg(robot).arg(info ? info->linkName : QString()), kStatusMessageMs);
  });
  connect(coordinator_, &Coordinator::robotRebooted, this, [this](uint8_t robot, int bootCount) {
    statusBar()->showMessage(tr("robot %1 restarted (boot %2)").arg(robot).arg(bootCount), kStatusMessageMs);
    if (robot == moduleSettings_->robot()) requestSelectedModuleState();  // what it holds now may differ
  });
  connect(coordinator_, &Coordinator::linkStateChanged, this, [this](const QString &link, LinkState state, const QString &reason) {
    if (state == LinkState::Lost) statusBar()->showMessage(tr("link %1 lost: %2").arg(link, reason), kStatusMessageMs);
  });
  connect(coordinator_, &Coordinator::requestFinished, this, &MainWindow::onRequestFinished);

  connect(robotList_, &widgets::RobotListWidget::selectedRobotChanged, this, &MainWindow::onRobotSelected);
  connect(moduleSettings_, &widgets::ModuleSettingsWidget::moduleChanged, this, [this] {
    latestModuleData_.reset();
    requestSelectedModuleState();
  });
  connect(moduleSettings_, &widgets::ModuleSettingsWidget::getRequested, this, [this](int module) {
    track(coordinator_->requestModuleSettings(uint8_t(moduleSettings_->robot()), uint8_t(module)), RequestKind::Get, tr("Get"));
  });
  connect(moduleSettings_, &widgets::ModuleSettingsWidget::updateRequested, this, [this](int module, const FieldInputs &settings) {
    track(coordinator_->updateModuleSettings(uint8_t(moduleSettings_->robot()), uint8_t(module), settings), RequestKind::Update, tr("Update"));
  });
  connect(moduleSettings_, &widgets::ModuleSettingsWidget::defaultsRequested, this, [this](int module) {
    track(coordinator_->restoreModuleDefaults(uint8_t(moduleSettings_->robot()), uint8_t(module)), RequestKind::Default, tr("Default"));
  });
  connect(moduleSettings_, &widgets::ModuleSettingsWidget::dataRequested, this, [this](int module) {
    track(coordinator_->requestModuleData(uint8_t(moduleSettings_->robot()), uint8_t(module)), RequestKind::Data, tr("GetData"));
  });

  frameTimer_.setInterval(kFrameIntervalMs);
  connect(&frameTimer_, &QTimer::timeout, this, &MainWindow::redraw);
}

MainWindow::~MainWindow() { shutDown(); }

void MainWindow::buildMenus() {
  QMenu *file = menuBar()->addMenu(tr("&File"));
  QAction *quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);
  QMenu *help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About Cairn"), this, [this] {
    QMessageBox::about(this, tr("About Cairn"),
                       tr("<b>Cairn</b> — operator console for teams of mapping robots.<p>"
                          "Robots report over serial radios, UDP or TCP; the console decodes every packet by "
                          "the robot's protocol layout, configures the firmware modules and logs the traffic."));
  });
}

void MainWindow::start() {
  for (const QString &uri : options_.linkUris) {
    QString why;
    if (const auto settings = LinkSettings::fromUri(uri, &why))
      addLink(*settings);
    else
      showProblem(why);
  }
  if (options_.simulate) startSimulatedTeam();
  if (links_.isEmpty() && problem_->text().isEmpty())
    showProblem(tr("no links: start with --link URI, or without --no-sim for the simulated team"));
  redraw();
  frameTimer_.start();
}

Link *MainWindow::addLink(const LinkSettings &settings) {
  auto *link = new Link(settings, this);
  coordinator_->addLink(link);
  const QString name = link->settings().name;
  connect(link, &Link::frameRejected, this, [this, name](const Rejection &r) { packetLog_->addRejection(name, r, nowMs()); });
  links_.append(link);
  link->start();
  return link;
}

void MainWindow::startSimulatedTeam() {
  team_ = new SimulatedTeam(this);
  connect(team_, &SimulatedTeam::robotFailed, this, [this](int, const QString &message) { showProblem(message); });
  connect(team_, &SimulatedTeam::robotStarted, this, [this](int id, const QString &pty) {
    statusBar()->showMessage(tr("simulated robot %1 is on %2").arg(id).arg(pty), kStatusMessageMs);
  });
  QString why;
  if (!team_->start(options_.simulatedRobots, &why)) {
    simulationProblem_ = why;
    showProblem(why);
    return;
  }
  for (int id : team_->robotIds()) {
    LinkSettings s;
    s.kind = LinkKind::Serial;
    s.name = tr("sim robot %1").arg(id);
    s.serialPort = team_->ptyLinkPath(id);
    // The symlink appears once the robot is up: retry often so the team shows up quickly.
    s.reconnectMinMs = 100;
    s.reconnectMaxMs = 1000;
    addLink(s);
  }
}

void MainWindow::showProblem(const QString &message) {
  qCWarning(lcConsole).noquote() << message;
  problem_->setText(message);
  problem_->setToolTip(message);
}

void MainWindow::closeEvent(QCloseEvent *event) {
  shutDown();
  event->accept();
}

void MainWindow::shutDown() {
  if (shutDown_) return;
  shutDown_ = true;
  frameTimer_.stop();
  // Links first, so no link is left reading a terminal whose robot is being stopped.
  qDeleteAll(links_);
  links_.clear();
  if (team_) team_->stop();
}

void MainWindow::redraw() {
  const qint64 now = nowMs();
  QHash<QString, widgets::RobotListWidget::LinkSummary> linkSummaries;
  for (const Link *link : links_) {
    linkSummaries.insert(link->settings().name, {link->state(), link->settings().uri()});
    linkStatus_->showLink(link->settings(), link->state(), link->stateReason(), link->statistics());
  }
  robotList_->showRobots(coordinator_->robots(), linkSummaries, now);
  if (robotList_->selectedRobot() < 0 && robotList_->rowCount() > 0)
    robotList_->selectRobot(robotList_->cellText(0, widgets::RobotListWidget::IdColumn).toInt());
  packetLog_->refresh(now);
  if (moduleDataDirty_ && latestModuleData_) {
    moduleSettings_->showData(latestModuleData_->packetLayout->module, latestModuleData_->values, latestModuleData_->receivedAtMs);
    moduleDataDirty_ = false;
  }
  summary_->setText(summaryText());
}

QString MainWindow::summaryText() const {
  const QList<RobotInfo> robots = coordinator_->robots();
  quint64 packets = 0, decodeErrors = 0, rejected = 0;
  for (const RobotInfo &r : robots) {
    packets += r.packets;
    decodeErrors += r.decodeErrors;
  }
  int up = 0;
  for (const Link *link : links_) {
    up += link->state() == LinkState::Up;
    rejected += link->statistics().framer.rejectedFrames();
  }
  return (robots.size() == 1 ? tr("1 robot") : tr("%1 robots").arg(robots.size())) +
         tr(" · %1/%2 links up · %3 packets · %4 decode errors · %5 frames rejected")
             .arg(up).arg(links_.size()).arg(packets).arg(decodeErrors).arg(rejected);
}

void MainWindow::onRobotSelected(int robot) {
  moduleSettings_->setRobot(robot, robot >= 0 ? coordinator_->layoutOf(uint8_t(robot)) : nullptr);
  latestModuleData_.reset();
  requestSelectedModuleState();
}

void MainWindow::requestSelectedModuleState() {
  const int robot = moduleSettings_->robot();
  const int module = moduleSettings_->currentModule();
  if (robot < 0 || module < 0) return;
  const ProtocolLayoutPtr layout = coordinator_->layoutOf(uint8_t(robot));
  if (layout->find(PacketKind::Report, uint8_t(packet_type::kModuleSettingsBase + module)))
    track(coordinator_->requestModuleSettings(uint8_t(robot), uint8_t(module)), RequestKind::Get, tr("Get"));
  // Modules with periodic reports off would otherwise show no data until asked.
  if (layout->find(PacketKind::Report, uint8_t(packet_type::kModuleDataBase + module)))
    track(coordinator_->requestModuleData(uint8_t(robot), uint8_t(module)), RequestKind::Data, tr("GetData"), false);
}

void MainWindow::track(quint64 requestId, RequestKind kind, const QString &action, bool announce) {
  pending_.insert(requestId, PendingRequest{kind, action, announce});
  if (announce) moduleSettings_->showBusy(tr("%1 sent to robot %2").arg(action).arg(moduleSettings_->robot()));
}

void MainWindow::onReport(const DecodedReport &report) {
  if (report.robot != moduleSettings_->robot() || !report.packetLayout) return;
  if (report.packetLayout->role != ModuleRole::Data || report.packetLayout->module != moduleSettings_->currentModule()) return;
  latestModuleData_ = report;
  moduleDataDirty_ = true;
}

void MainWindow::onRequestFinished(const RequestResult &result) {
  const auto it = pending_.constFind(result.id);
  if (it == pending_.constEnd()) return;
  const PendingRequest request = *it;
  pending_.erase(it);
  if (result.robot != moduleSettings_->robot()) return;  // the user moved on to another robot
  switch (request.kind) {
    case RequestKind::Data:
      if (result.ok) moduleSettings_->showData(result.module, result.settings, nowMs());
      break;
    case RequestKind::Get:
    case RequestKind::Default:
      if (result.ok) moduleSettings_->showSettings(result.module, result.settings);  // the robot's values replace the form
      break;
    case RequestKind::Update: break;  // showRequestResult keeps the edits the robot did not take
  }
  if (request.announce || !result.ok) moduleSettings_->showRequestResult(request.action, result);
}

}  // namespace cairn::console
