#include "console/main_window.h"

#include "console/connection_manager_wiring.h"
#include "console/gamepad_source.h"
#include "console/robot_wizard_wiring.h"
#include "console/map_tabs.h"
#include "console/session_3d_panel.h"
#include "runtime/scenario.h"
#include "runtime/simulated_team.h"
#include "runtime/team_runtime.h"
#include "console/teleop_controller.h"
#include "runtime/waypoint_commands.h"
#include "maps/world_path_planner.h"

#include "runtime/prior_map_file.h"
#include "protocol/layout_loader.h"
#include "recording/session_recorder.h"
#include "store/replay_reader.h"
#include "widgets/connection_manager_widget.h"
#include "widgets/link_status_widget.h"
#include "widgets/module_settings_widget.h"
#include "widgets/packet_log_widget.h"
#include "widgets/robot_list_widget.h"
#include "widgets/command_composer_widget.h"
#include "widgets/fleet_settings_widget.h"
#include "widgets/coordinator_settings_dialog.h"
#include "widgets/pose_fusion_widget.h"
#include "widgets/sensor_data_widget.h"
#include "widgets/teleop_widget.h"
#include "widgets/waypoint_list_widget.h"
#include "widgets/maps/grid_editor_widget.h"

#include <QAction>
#include <QCloseEvent>
#include <QDateTime>
#include <QLabel>
#include <QLoggingCategory>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QVBoxLayout>

#include <algorithm>

namespace cairn::console {

Q_LOGGING_CATEGORY(lcConsole, "cairn.console")

namespace {
constexpr int kStatusMessageMs = 5000;
// A restart makes the console read the shown module again, at most this often per robot:
// boot-ups are cheap to spoof, and each read is up to three queries to the sender.
constexpr qint64 kRebootQueryIntervalMs = 5000;
constexpr qint64 kSilentRobotMs = 2500;  // odometry comes at 10 Hz: this long without a report means trouble
constexpr uint8_t kWaypointNavigationModule = 11;
// Clearance a tour keeps from walls: half a Pioneer's width; robot definitions carry no
// footprint yet.
constexpr double kTourClearanceM = 0.2;
qint64 nowMs() { return QDateTime::currentMSecsSinceEpoch(); }

QSettings settingsStore() {
  return QSettings(QSettings::IniFormat, QSettings::UserScope, QStringLiteral("cairn"), QStringLiteral("console"));
}
}  // namespace

MainWindow::MainWindow(ConsoleOptions options, QWidget *parent) : QMainWindow(parent), options_(std::move(options)) {
  setWindowTitle(tr("Cairn — operator console"));
  coordinator_ = new Coordinator(builtinRobotLayout(), CoordinatorOptions{}, this);
  {
    QSettings store = settingsStore();
    settings_ = widgets::CoordinatorSettings::load(store);
  }

  robotList_ = new widgets::RobotListWidget(this);
  packetLog_ = new widgets::PacketLogWidget(20000, this);
  moduleSettings_ = new widgets::ModuleSettingsWidget(this);
  linkStatus_ = new widgets::LinkStatusWidget(this);
  sensorData_ = new widgets::SensorDataWidget(this);
  waypoints_ = new widgets::WaypointListWidget(this);
  teleopWidget_ = new widgets::TeleopWidget(this);
  tabs_ = new QTabWidget(this);
  tabs_->addTab(sensorData_, tr("Robot Sensor Data"));
  tabs_->addTab(waypoints_, tr("Waypoints"));
  tabs_->addTab(moduleSettings_, tr("Module Settings"));
  fleet_ = new widgets::FleetSettingsWidget(this);
  tabs_->addTab(fleet_, tr("Fleet Settings"));
  composer_ = new widgets::CommandComposerWidget(this);
  auto *packets = new QSplitter(Qt::Horizontal, this);
  packets->addWidget(packetLog_);
  packets->addWidget(composer_);
  packets->setStretchFactor(0, 4);
  packets->setStretchFactor(1, 1);
  packets->setSizes({1100, 300});
  packetsPage_ = packets;
  tabs_->addTab(packetsPage_, tr("Packet Debugger"));
  connections_ = new ConnectionManagerWiring(this, linkStatus_);  // the statistics table inside the manager
  tabs_->addTab(connections_->widget(), tr("Links"));
  poseFusion_ = new widgets::PoseFusionWidget(this);
  tabs_->addTab(poseFusion_, tr("Pose Fusion"));
  mapTabs_ = new MapTabs(this);
  tabs_->addTab(mapTabs_->mapPage(), tr("Map"));
  tabs_->addTab(mapTabs_->view3dPage(), tr("3D Map"));
  tabs_->addTab(mapTabs_->editorPage(), tr("Map Editor"));

  // The team and the teleop panel stay visible above every tab.
  auto *top = new QSplitter(Qt::Horizontal, this);
  top->addWidget(robotList_);
  top->addWidget(teleopWidget_);
  top->setStretchFactor(0, 3);
  top->setStretchFactor(1, 1);
  top->setSizes({1000, 400});
  // Alerts the operator must see without looking for them, under the robot list.
  alertBanner_ = new QLabel(this);
  alertBanner_->setObjectName(QStringLiteral("alertBanner"));
  alertBanner_->setWordWrap(true);
  alertBanner_->setStyleSheet(QStringLiteral("background: #fde2c8; color: #7a2600; padding: 4px; font-weight: bold;"));
  alertBanner_->hide();
  auto *topWithAlerts = new QWidget(this);
  auto *topColumn = new QVBoxLayout(topWithAlerts);
  topColumn->setContentsMargins(0, 0, 0, 0);
  topColumn->setSpacing(2);
  topColumn->addWidget(top, 1);
  topColumn->addWidget(alertBanner_);
  auto *splitter = new QSplitter(Qt::Vertical, this);
  splitter->addWidget(topWithAlerts);
  splitter->addWidget(tabs_);
  splitter->setStretchFactor(0, 1);
  splitter->setStretchFactor(1, 4);
  splitter->setSizes({160, 640});
  if (!options_.initialTab.isEmpty()) showTab(options_.initialTab);
  setCentralWidget(splitter);

  problem_ = new QLabel(this);
  problem_->setObjectName(QStringLiteral("problemLabel"));
  problem_->setStyleSheet(QStringLiteral("color: #c01010;"));
  summary_ = new QLabel(this);
  summary_->setObjectName(QStringLiteral("teamSummary"));
  statusBar()->addWidget(problem_, 1);
  runtimeStatus_ = new QLabel(this);
  runtimeStatus_->setObjectName(QStringLiteral("runtimeStatus"));
  statusBar()->addPermanentWidget(runtimeStatus_);
  statusBar()->addPermanentWidget(summary_);
  robotWizard_ = new RobotWizardWiring(this);
  buildMenus();

  connect(coordinator_, &Coordinator::reportReceived, this, [this](const DecodedReport &report) {
    packetLog_->addReport(report);
    robotList_->noteReport(report);  // mode and battery columns
    sensorData_->addReport(report);
    mapTabs_->onReport(report);
    onReport(report);
  });
  connect(coordinator_, &Coordinator::laserScanReceived, mapTabs_, &MapTabs::onLaserScan);
  connect(coordinator_, &Coordinator::depthCloudReceived, mapTabs_, &MapTabs::onDepthCloud);
  connect(mapTabs_, &MapTabs::robotPicked, this, [this](int robot) { robotList_->selectRobot(robot); });
  connect(mapTabs_, &MapTabs::problem, this, &MainWindow::showProblem);
  connect(mapTabs_, &MapTabs::editorRequested, this, [this] { showTab(QStringLiteral("editor")); });
  // The editor's "Send to robot": the path becomes that robot's waypoint list and is sent.
  connect(mapTabs_, &MapTabs::pathSendRequested, this, [this](int robot, const QList<widgets::Waypoint> &tour) {
    robotList_->selectRobot(robot);
    if (waypoints_->robot() != robot) return showProblem(tr("robot %1 is not in the robot list").arg(robot));
    waypoints_->setWaypoints(tour);
    sendTour(tour);
  });
  // The Map tab's tour tool edits the selected robot's draft; each change is checked first.
  connect(mapTabs_, &MapTabs::draftWaypointPlaced, this, [this](int robot, QPointF at) {
    if (robot != waypoints_->robot()) return;
    QList<widgets::Waypoint> draft = waypoints_->waypoints();
    const QPointF from = draft.isEmpty() ? robotPosition(robot).value_or(at) : QPointF(draft.last().x, draft.last().y);
    // Facing along the leg it ends, so the robot does not turn on the spot on arrival.
    const double heading = at == from ? 0.0 : std::atan2(at.y() - from.y(), at.x() - from.x());
    draft.append({at.x(), at.y(), heading});
    editDraft(robot, draft,
              tr("waypoint %1 placed at (%2, %3) m").arg(draft.size()).arg(at.x(), 0, 'f', 2).arg(at.y(), 0, 'f', 2));
  });
  connect(mapTabs_, &MapTabs::draftWaypointMoved, this, [this](int robot, int index, QPointF at) {
    QList<widgets::Waypoint> draft = waypoints_->waypoints();
    if (robot != waypoints_->robot() || index < 0 || index >= draft.size()) return;
    draft[index].x = at.x();
    draft[index].y = at.y();
    editDraft(robot, draft, tr("waypoint %1 moved to (%2, %3) m").arg(index + 1).arg(at.x(), 0, 'f', 2).arg(at.y(), 0, 'f', 2));
  });
  connect(mapTabs_, &MapTabs::draftWaypointDeleted, this, [this](int robot, int index) {
    QList<widgets::Waypoint> draft = waypoints_->waypoints();
    if (robot != waypoints_->robot() || index < 0 || index >= draft.size()) return;
    draft.removeAt(index);
    editDraft(robot, draft, tr("waypoint %1 deleted").arg(index + 1));
  });
  connect(waypoints_, &widgets::WaypointListWidget::draftChanged, mapTabs_, &MapTabs::setDraft);
  // A robot described in the wizard: the tabs showing it switch to its new layout.
  connect(coordinator_, &Coordinator::robotLayoutChanged, this, [this](uint8_t robot) {
    if (robot == robotList_->selectedRobot()) onRobotSelected(robot);
  });
  connect(coordinator_, &Coordinator::commandSent, this, [this](uint8_t robot, const Packet &packet) {
    packetLog_->addCommand(robot, packet, coordinator_->layoutOf(robot), nowMs());
  });
  connect(coordinator_, &Coordinator::decodeFailed, this,
          [this](uint8_t robot, const ReceivedPacket &packet, const QString &error) {
            packetLog_->addDecodeFailure(robot, packet, error);
          });
  connect(coordinator_, &Coordinator::robotDiscovered, this, [this](uint8_t robot) {
    if (teleop_ && teleop_->controlledRobot() < 0) teleop_->setControlledRobot(robot);
    const auto info = coordinator_->robot(robot);
    statusBar()->showMessage(tr("robot %1 found on %2").arg(robot).arg(info ? info->linkName : QString()), kStatusMessageMs);
  });
  connect(coordinator_, &Coordinator::robotRebooted, this, [this](uint8_t robot, int bootCount) {
    statusBar()->showMessage(tr("robot %1 restarted (boot %2)").arg(robot).arg(bootCount), kStatusMessageMs);
    if (robot != moduleSettings_->robot()) return;
    const qint64 now = nowMs();
    if (now - lastRebootQueryMs_.value(robot, 0) < kRebootQueryIntervalMs) return;
    lastRebootQueryMs_.insert(robot, now);
    requestSelectedModuleState();  // what it holds now may differ
  });
  connect(coordinator_, &Coordinator::linkStateChanged, this,
          [this](const QString &link, LinkState state, const QString &reason) {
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
  connect(moduleSettings_, &widgets::ModuleSettingsWidget::updateRequested, this,
          [this](int module, const FieldInputs &settings, const QString &hazard) {
            const int robot = moduleSettings_->robot();
            track(coordinator_->updateModuleSettings(uint8_t(robot), uint8_t(module), settings), RequestKind::Update,
                  tr("Update"));
            if (!hazard.isEmpty()) recordConfirmedCommand(robot, updateCommandName(robot, module), hazard, QString());
          });
  connect(moduleSettings_, &widgets::ModuleSettingsWidget::defaultsRequested, this, [this](int module, const QString &hazard) {
    const int robot = moduleSettings_->robot();
    track(coordinator_->restoreModuleDefaults(uint8_t(robot), uint8_t(module)), RequestKind::Default, tr("Default"));
    if (!hazard.isEmpty()) recordConfirmedCommand(robot, QStringLiteral("DefaultModuleSettings"), hazard, QString());
  });
  connect(moduleSettings_, &widgets::ModuleSettingsWidget::dataRequested, this, [this](int module) {
    track(coordinator_->requestModuleData(uint8_t(moduleSettings_->robot()), uint8_t(module)), RequestKind::Data, tr("GetData"));
  });

  // Fleet Settings: every robot asked on its own; the answers come back by request ID.
  connect(fleet_, &widgets::FleetSettingsWidget::readRequested, this, [this](int module, const QList<int> &robots) {
    for (int robot : robots)
      track(coordinator_->requestModuleSettings(uint8_t(robot), uint8_t(module)), RequestKind::FleetRead, tr("Get"), false);
  });
  connect(fleet_, &widgets::FleetSettingsWidget::pushRequested, this,
          [this](int module, const QList<int> &robots, const FieldInputs &values, const QString &hazard) {
            for (int robot : robots) {
              track(coordinator_->updateModuleSettings(uint8_t(robot), uint8_t(module), values), RequestKind::FleetPush,
                    tr("Update"), false);
              if (!hazard.isEmpty()) recordConfirmedCommand(robot, updateCommandName(robot, module), hazard, QString());
            }
          });
  connect(waypoints_, &widgets::WaypointListWidget::sendRequested, this, &MainWindow::sendTour);
  connect(waypoints_, &widgets::WaypointListWidget::modeRequested, this, &MainWindow::sendMode);

  connect(composer_, &widgets::CommandComposerWidget::commandChosen, this, [this](int robot, const QString &command) {
    // An Update…Settings form starts from what the robot holds, not from zeros.
    const ProtocolLayoutPtr layout = coordinator_->layoutOf(uint8_t(robot));
    const PacketLayout *packet = layout ? layout->findByName(command.toStdString()) : nullptr;
    if (packet && packet->role == ModuleRole::UpdateSettings)
      track(coordinator_->requestModuleSettings(uint8_t(robot), packet->module), RequestKind::ComposerFill, tr("Get"), false);
  });
  connect(composer_, &widgets::CommandComposerWidget::sendRequested, this,
          [this](int robot, const QString &command, const FieldInputs &inputs, const QString &hazard) {
            const QString error = coordinator_->sendCommand(uint8_t(robot), command, inputs);
            if (!hazard.isEmpty()) recordConfirmedCommand(robot, command, hazard, error);
            composer_->showResult(error.isEmpty() ? tr("%1 sent to robot %2 at %3")
                                                        .arg(command)
                                                        .arg(robot)
                                                        .arg(QDateTime::currentDateTime().toString(QStringLiteral("HH:mm:ss")))
                                                  : error,
                                  error.isEmpty());
          });

  buildTeleop();
  connect(&frameTimer_, &QTimer::timeout, this, &MainWindow::redraw);
  applyCoordinatorSettings(settings_, false);
}

bool MainWindow::showTab(const QString &name) {
  QWidget *page = name == QLatin1String("sensors")     ? static_cast<QWidget *>(sensorData_)
                  : name == QLatin1String("waypoints") ? static_cast<QWidget *>(waypoints_)
                  : name == QLatin1String("settings")  ? static_cast<QWidget *>(moduleSettings_)
                  : name == QLatin1String("fleet")     ? static_cast<QWidget *>(fleet_)
                  : name == QLatin1String("packets")   ? packetsPage_
                  : name == QLatin1String("links")     ? static_cast<QWidget *>(connections_->widget())
                  : name == QLatin1String("fusion")    ? static_cast<QWidget *>(poseFusion_)
                  : name == QLatin1String("map")       ? mapTabs_->mapPage()
                  : name == QLatin1String("3d")        ? mapTabs_->view3dPage()
                  : name == QLatin1String("editor")    ? mapTabs_->editorPage()
                                                       : nullptr;
  if (!page) return false;
  tabs_->setCurrentWidget(page);
  return true;
}

void MainWindow::buildTeleop() {
  auto gamepad = std::make_unique<GamepadSource>();
  if (!gamepad->available()) statusBar()->showMessage(gamepad->error(), kStatusMessageMs);
  teleop_ = new TeleopController(coordinator_, std::move(gamepad), this);
  teleop_->setLinkCheck([this](int robot) { return linkProblem(robot); });
  // A tour this console gave the robot, not finished: driving it by hand interrupts it.
  teleop_->setTakeoverCheck([this](int robot) {
    if (!runtime_) return QString();
    const runtime::TourProgress tour = runtime_->tours()->tourProgress(robot);
    if (!tour.running()) return QString();
    return tr("robot %1 is driving its tour (waypoint %2 of %3); the stick overrides it")
        .arg(robot)
        .arg(tour.reached + 1)
        .arg(tour.waypoints);
  });
  // Driving starts in the same step; a failed send shows on the teleop panel.
  connect(teleop_, &TeleopController::takeoverConfirmed, this, [this](int robot, const QString &interrupts) {
    recordConfirmedCommand(robot, QStringLiteral("Velocity"), interrupts, QString());
  });
  connect(teleopWidget_, &widgets::TeleopWidget::keyboardInputChanged, teleop_, &TeleopController::setKeyboardInput);
  connect(teleopWidget_, &widgets::TeleopWidget::stopRequested, teleop_,
          [this] { teleop_->stop(tr("stopped by the operator")); });
  connect(teleopWidget_, &widgets::TeleopWidget::nextRobotRequested, teleop_,
          [this] { teleop_->setControlledRobot(nextRobot(teleop_->controlledRobot())); });
  connect(teleop_, &TeleopController::nextRobotRequested, teleop_,
          [this] { teleop_->setControlledRobot(nextRobot(teleop_->controlledRobot())); });
  connect(teleopWidget_, &widgets::TeleopWidget::takeSelectedRequested, teleop_, [this] {
    if (robotList_->selectedRobot() >= 0) teleop_->setControlledRobot(robotList_->selectedRobot());
  });
  // The panel follows the controller at once: a stop must show without waiting for a frame.
  connect(teleop_, &TeleopController::statusChanged, teleopWidget_, [this] { teleopWidget_->showStatus(teleop_->status()); });
}

int MainWindow::nextRobot(int after) const {
  const QList<RobotInfo> robots = coordinator_->robots();
  if (robots.isEmpty()) return -1;
  for (const RobotInfo &r : robots)
    if (r.id > after) return r.id;
  return robots.first().id;
}

QString MainWindow::linkProblem(int robot) const {
  const auto info = coordinator_->robot(uint8_t(robot));
  if (!info) return tr("robot %1 has not been heard from").arg(robot);
  for (const Link *link : links_) {
    if (link->settings().name != info->linkName) continue;
    if (link->state() != LinkState::Up)
      return tr("robot %1's link %2 is %3").arg(robot).arg(info->linkName, toString(link->state()));
    break;
  }
  const qint64 silent = nowMs() - info->lastHeardMs;
  if (silent > kSilentRobotMs) return tr("robot %1 silent for %2 s").arg(robot).arg(silent / 1000.0, 0, 'f', 1);
  return {};
}

void MainWindow::applyCoordinatorSettings(const widgets::CoordinatorSettings &in, bool save) {
  settings_ = in.sanitized();
  teleop_->setLimits({settings_.maxLinearVelocity, settings_.maxAngularVelocity, settings_.deadZone});
  teleop_->setMapping({settings_.linearAxis, settings_.angularAxis, settings_.deadmanButton, settings_.switchRobotButton});
  sensorData_->setSpeedOfSound(settings_.speedOfSound);
  moduleSettings_->setSystemTickMs(settings_.systemTickMs);
  sensorData_->setTimeSpan(settings_.plotSeconds);
  frameTimer_.setInterval(1000 / settings_.viewUpdateHz);
  if (save) {
    QSettings store = settingsStore();
    settings_.save(store);
    store.sync();
    if (store.status() != QSettings::NoError) showProblem(tr("coordinator settings not saved to %1").arg(store.fileName()));
  }
}

void MainWindow::showCoordinatorSettingsDialog() {
  widgets::CoordinatorSettingsDialog dialog(settings_, this);
  if (dialog.exec() == QDialog::Accepted) applyCoordinatorSettings(dialog.settings());
}

QString MainWindow::updateCommandName(int robot, int module) const {
  if (const ProtocolLayoutPtr layout = coordinator_->layoutOf(uint8_t(robot)))
    for (const PacketLayout &p : layout->packets())
      if (p.role == ModuleRole::UpdateSettings && p.module == module) return QString::fromStdString(p.name);
  return QStringLiteral("UpdateModuleSettings %1").arg(module);
}

void MainWindow::recordConfirmedCommand(int robot, const QString &command, const QString &hazard, const QString &error) {
  // The packet itself is in the session's raw packets ('out'); this row says who confirmed what.
  const QString who = qEnvironmentVariable("USER", QStringLiteral("operator"));
  const QString outcome = error.isEmpty() ? QStringLiteral("sent") : error;
  qCInfo(lcConsole).noquote() << QStringLiteral("%1 confirmed %2 to robot %3 (%4)%5")
                                     .arg(who, command)
                                     .arg(robot)
                                     .arg(hazard, error.isEmpty() ? QString() : QStringLiteral(": not sent, ") + error);
  // Not recorded without a session, or for a robot of a replay link (its session is recorded already).
  if (runtime_) runtime_->recordOperatorAction({robot, nowMs() / 1000.0, who, command, hazard, outcome});
  statusBar()->showMessage(tr("%1 confirmed %2 to robot %3").arg(who, command).arg(robot), kStatusMessageMs);
}

std::optional<QPointF> MainWindow::robotPosition(int robot) const {
  const auto pose = mapTabs_->latestPose(robot);
  if (!pose) return std::nullopt;
  return QPointF(pose->x(), pose->y());
}

QString MainWindow::tourProblem(int robot, const QList<widgets::Waypoint> &tour) const {
  // No map of the team's world: nothing to check against (a backdrop is not the robots' world).
  if (!mapTabs_->worldIsTeams() || mapTabs_->world().empty() || tour.isEmpty()) return {};
  maps::PlanningGridOptions clearance;
  clearance.robotRadiusMetres = kTourClearanceM;
  maps::WorldPathPlanner planner(mapTabs_->world(), clearance);
  std::vector<maps::WorldPoint> points;
  for (const widgets::Waypoint &w : tour) points.push_back({w.x, w.y});
  std::optional<maps::WorldPoint> start;
  if (const auto at = robotPosition(robot)) start = maps::WorldPoint{at->x(), at->y()};
  const auto problem = planner.checkTour(start, points);
  return problem ? QString::fromStdString(problem->reason) : QString();
}

void MainWindow::editDraft(int robot, const QList<widgets::Waypoint> &draft, const QString &what) {
  if (const QString problem = tourProblem(robot, draft); !problem.isEmpty()) {
    mapTabs_->showTourMessage(tr("Not placed: %1.").arg(problem), false);
    waypoints_->showStatus(tr("not placed: %1").arg(problem), false);
    return;
  }
  waypoints_->setWaypoints(draft);
  mapTabs_->showTourMessage(tr("Robot %1's draft: %2; %3 waypoint(s), not sent yet (Waypoints tab → Send).%4")
                                .arg(robot)
                                .arg(what)
                                .arg(draft.size())
                                .arg(mapTabs_->worldIsTeams() ? QString()
                                                              : tr(" Not checked: the map shown is the built-in office, "
                                                                   "not the team's world (Open world map… to check tours).")),
                            true);
}

// Tours and modes go through the runtime's tour controller, the one sender of both: the
// waypoints are in the world frame (the Map tab's) and follow the robot's corrected pose.
void MainWindow::sendTour(const QList<widgets::Waypoint> &tour) {
  const int robot = waypoints_->robot();
  if (robot < 0 || !runtime_) return;
  // Typed numbers are checked as clicked ones are: no tour that leaves the map or hits a wall.
  if (const QString problem = tourProblem(robot, tour); !problem.isEmpty()) {
    waypoints_->showStatus(tr("tour not sent: %1").arg(problem), false);
    return;
  }
  QList<runtime::ScenarioWaypoint> world;
  for (const widgets::Waypoint &w : tour) world.append({w.x, w.y, w.theta});
  if (const QString error = runtime_->tours()->sendTour(robot, world); !error.isEmpty()) {
    waypoints_->showStatus(tr("tour not sent: %1").arg(error), false);
    return;
  }
  mapTabs_->setWaypoints(robot, tour);
  const int packets = int(runtime::waypointPackets(world).size());
  waypoints_->showStatus(
      tour.isEmpty()
          ? tr("clearing robot %1's tour…").arg(robot)
          : tr("%1 waypoints sent to robot %2 in %3 packet(s); waiting for its Ack…").arg(tour.size()).arg(robot).arg(packets),
      true);
}

void MainWindow::sendMode(int mode, const QString &hazard) {
  const int robot = waypoints_->robot();
  if (robot < 0 || !runtime_) return;
  const QString error = runtime_->tours()->sendMode(robot, static_cast<runtime::ControlMode>(mode));
  if (!hazard.isEmpty()) recordConfirmedCommand(robot, QStringLiteral("Mode"), hazard, error);
  static const QStringList names{tr("manual"), tr("semi-autonomous"), tr("autonomous")};
  const QString name = names.value(mode, QString::number(mode));
  waypoints_->showStatus(
      error.isEmpty() ? tr("mode %1 sent to robot %2…").arg(name).arg(robot) : tr("mode not sent: %1").arg(error),
      error.isEmpty());
}

void MainWindow::connectTourStatus() {
  runtime::TourController *tours = runtime_->tours();
  connect(tours, &runtime::TourController::tourHeld, this, [this](int robot, int waypoints) {
    waypoints_->showRobotStatus(robot,
                                waypoints ? tr("robot %1 holds the tour of %2 waypoints").arg(robot).arg(waypoints)
                                          : tr("robot %1's tour is cleared").arg(robot),
                                true);
  });
  connect(tours, &runtime::TourController::modeTaken, this,
          [this](int robot) { waypoints_->showRobotStatus(robot, tr("robot %1 took the mode").arg(robot), true); });
  connect(
      tours, &runtime::TourController::commandRefused, this, [this](int robot, const QString &command, const QString &status) {
        waypoints_->showRobotStatus(robot,
                                    command == QLatin1String("Mode") ? tr("robot %1 refused the mode: %2").arg(robot).arg(status)
                                                                     : tr("robot %1 refused the tour: %2").arg(robot).arg(status),
                                    false);
      });
}

MainWindow::~MainWindow() { shutDown(); }

void MainWindow::buildMenus() {
  QMenu *file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Map editor…"), this, [this] { showTab(QStringLiteral("editor")); });
  QAction *quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);
  robotWizard_->addMenu(menuBar());
  QMenu *settings = menuBar()->addMenu(tr("&Settings"));
  settings->addAction(tr("&Coordinator settings…"), this, &MainWindow::showCoordinatorSettingsDialog);
  QMenu *help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About Cairn"), this, [this] {
    QMessageBox::about(this, tr("About Cairn"),
                       tr("<b>Cairn</b> — operator console for teams of mapping robots.<p>"
                          "Robots report over serial radios, UDP or TCP; the console decodes every packet by "
                          "the robot's protocol layout, configures the firmware modules and logs the traffic."));
  });
}

void MainWindow::start() {
  // The wizard's robots live in the database the session is recorded to (--db), if any.
  if (!options_.databaseUri.isEmpty()) {
    QString storeWhy;
    if (const auto store = StoreSettings::fromUri(options_.databaseUri, &storeWhy)) {
      robotWizard_->setStore(*store);
      // … and the 3D tab offers its recorded sessions.
      if (Session3dPanel *sessions = mapTabs_->session3d()) {
        if (const QString why = sessions->setDatabase(*store); !why.isEmpty()) showProblem(why);
        if (options_.viewSession > 0) {
          if (const QString why = sessions->showSession(options_.viewSession); !why.isEmpty())
            showProblem(why);
          else
            sessions->setPosition(options_.viewSessionAt);
        }
      } else if (options_.viewSession > 0) {
        showProblem(tr("--view-session: the 3D tab needs OpenGL, which this display does not offer"));
      }
    } else {
      showProblem(storeWhy);
    }
  }
  if (const QString why = robotWizard_->loadTeam(); !why.isEmpty()) showProblem(why);
  // The SLAM thread and the recorder first, so they see every link and report from the start.
  runtime::TeamRuntimeOptions runtimeOptions;
  runtimeOptions.record = options_.record;
  runtimeOptions.databaseUri = options_.databaseUri;
  runtimeOptions.motion = options_.motion;
  // A replayed MRCLAM session is mapped with the dataset's noise models, not the simulator's.
  for (const QString &uri : options_.linkUris)
    if (const auto settings = LinkSettings::fromUri(uri); settings && settings->kind == LinkKind::Replay)
      if (const auto store = StoreSettings::fromUri(settings->replayDatabase)) {
        QHash<int, ProtocolLayoutPtr> layouts;
        ReplayReader::robotLayouts(*store, settings->replaySession, &layouts);  // its errors are shown by addLink()
        if (std::any_of(layouts.cbegin(), layouts.cend(),
                        [](const ProtocolLayoutPtr &l) { return l && l->name == "mrclam-robot"; }))
          runtimeOptions.slam = runtime::mrclamWorkerOptions();
      }
  runtime_ = new runtime::TeamRuntime(coordinator_, runtimeOptions, this);
  for (auto it = sensorMounts_.cbegin(); it != sensorMounts_.cend(); ++it) runtime_->setSensorMounts(it.key(), it.value());
  connect(runtime_, &runtime::TeamRuntime::snapshotReady, this, &MainWindow::showSlamSnapshot);
  connect(runtime_, &runtime::TeamRuntime::problem, this, &MainWindow::showProblem);
  connect(runtime_, &runtime::TeamRuntime::tourSent, this, [this](int robot, int waypoints) {
    statusBar()->showMessage(tr("robot %1 drives its tour of %2 waypoints").arg(robot).arg(waypoints), kStatusMessageMs);
  });
  connectTourStatus();
  runtime_->start();  // a failure arrives through problem()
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
  // A replayed dataset session (MRCLAM, CARMEN) is decoded by the layouts its robots were
  // imported with; robots without a stored layout keep the default one.
  if (settings.kind == LinkKind::Replay)
    if (const auto store = StoreSettings::fromUri(settings.replayDatabase)) {
      QHash<int, ProtocolLayoutPtr> layouts;
      if (const QString error = ReplayReader::robotLayouts(*store, settings.replaySession, &layouts); !error.isEmpty())
        showProblem(error);
      for (auto it = layouts.cbegin(); it != layouts.cend(); ++it)
        coordinator_->setRobotLayout(static_cast<uint8_t>(it.key()), it.value());
      // Its robots' markers (MRCLAM's barcodes on robots) are robot sightings, not landmarks.
      QHash<int, int> subjects;
      if (const QString error = ReplayReader::robotSubjects(*store, settings.replaySession, &subjects); !error.isEmpty())
        showProblem(error);
      if (runtime_ && !subjects.isEmpty()) runtime_->setRobotSubjects(subjects);
      // … and its robots start in SLAM where its ground truth has them.
      QHash<int, std::array<double, 3>> starts;
      if (const QString error = ReplayReader::startPoses(*store, settings.replaySession, &starts); !error.isEmpty())
        showProblem(error);
      if (runtime_)
        for (auto it = starts.cbegin(); it != starts.cend(); ++it)
          runtime_->setStartPose(it.key(), it.value()[0], it.value()[1], it.value()[2]);
    }
  const QString name = link->settings().name;
  connect(link, &Link::frameRejected, this, [this, name](const Rejection &r) { packetLog_->addRejection(name, r, nowMs()); });
  links_.append(link);
  if (runtime_) runtime_->attachLink(link);
  link->start();
  return link;
}

bool MainWindow::removeLink(const QString &name) {
  for (Link *link : links_) {
    if (link->settings().name != name) continue;
    links_.removeOne(link);
    linkStatus_->removeLink(name);
    delete link;  // stops its worker; the coordinator holds it by QPointer
    return true;
  }
  return false;
}

void MainWindow::startSimulatedTeam() {
  team_ = new runtime::SimulatedTeam(this);
  connect(team_, &runtime::SimulatedTeam::robotFailed, this, [this](int, const QString &message) { showProblem(message); });
  connect(team_, &runtime::SimulatedTeam::robotStarted, this, [this](int id, const QString &pty) {
    statusBar()->showMessage(tr("simulated robot %1 is on %2").arg(id).arg(pty), kStatusMessageMs);
  });
  QString why;
  std::optional<runtime::Scenario> scenario;
  if (!options_.scenario.isEmpty()) {
    scenario = runtime::loadScenario(runtime::resolveScenarioPath(options_.scenario), &why);
    if (!scenario) {
      simulationProblem_ = why;
      showProblem(why);
      return;
    }
    runtime_->useScenario(*scenario);  // start poses for SLAM, tours sent when each robot is heard
  }
  if (!options_.localizeAgainst.isEmpty()) {
    std::string priorWhy;
    if (auto prior = slam::loadPriorMap(options_.localizeAgainst.toStdString(), &priorWhy)) {
      statusBar()->showMessage(
          tr("localization mode: %1 walls of %2 fixed").arg(prior->lines().size()).arg(options_.localizeAgainst),
          kStatusMessageMs);
      runtime_->setPriorMap(std::move(*prior));
    } else {
      showProblem(tr("--localize-against: %1").arg(QString::fromStdString(priorWhy)));
    }
  }
  if (scenario) {
    if (QString mapWhy; !mapTabs_->loadWorld(scenario->worldPath, &mapWhy))
      showProblem(tr("the map tabs cannot show the scenario's world: %1").arg(mapWhy));
    for (const runtime::ScenarioRobot &r : scenario->robots) {
      mapTabs_->setOdometryOrigin(r.id, Eigen::Vector3d(r.x, r.y, r.theta));  // its odometry starts at its start pose
      QList<widgets::Waypoint> tour;
      for (const runtime::ScenarioWaypoint &w : r.tour) tour.append({w.x, w.y, w.theta});
      mapTabs_->setWaypoints(r.id, tour);
    }
  }
  if (scenario ? !team_->start(*scenario, &why) : !team_->start(options_.simulatedRobots, &why)) {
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
  if (teleop_ && teleop_->controlledRobot() >= 0 && teleop_->isDriving()) teleop_->stop(tr("console closing"));
  // Links first, so no link is left reading a terminal whose robot is being stopped.
  qDeleteAll(links_);
  links_.clear();
  if (team_) team_->stop();
  // Then the SLAM thread (its last snapshot) and the recorder (session ended, writer flushed).
  if (runtime_) runtime_->shutDown();
}

void MainWindow::updateAlerts(qint64 nowMs, const QList<RobotInfo> &robots) {
  const double t = nowMs / 1000.0;
  for (const RobotInfo &r : robots) {
    // SLAM's correction, as the status bar words it ("the map moves robot 1 by 13 cm …").
    if (const auto correction = runtime_ ? runtime_->mapCorrection(r.id) : std::nullopt)
      alerts_.robotCorrection(r.id, t, *correction);
    const auto pose = mapTabs_->latestPose(r.id);
    if (!pose) continue;
    const runtime::TourProgress tour = runtime_ ? runtime_->tours()->tourProgress(r.id) : runtime::TourProgress{};
    alerts_.robotPose(r.id, t, *pose, tour.running());
  }
  for (const Link *link : links_)
    alerts_.linkFrames(link->settings().name.toStdString(), t, link->statistics().framer.packets, link->state() == LinkState::Up);
  QStringList lines;
  for (const runtime::TeamAlert &a : alerts_.evaluate(t)) lines << QString::fromStdString(a.text);
  alertBanner_->setText(lines.join(QLatin1Char('\n')));
  alertBanner_->setVisible(!lines.isEmpty());
}

QString MainWindow::alertText() const { return alertBanner_->text(); }

void MainWindow::useSensorMounts(int robot, const QList<SensorDefinition> &sensors) {
  sensorMounts_.insert(robot, sensors);
  if (runtime_) runtime_->setSensorMounts(robot, sensors);
}

QString MainWindow::runtimeStatusText() const { return runtime_ ? runtime_->status().summary() : QString(); }

void MainWindow::redraw() {
  const qint64 now = nowMs();
  QHash<QString, widgets::RobotListWidget::LinkSummary> linkSummaries;
  for (const Link *link : links_) {
    const LinkStatistics &stats = link->statistics();
    linkSummaries.insert(link->settings().name, {link->state(), link->settings().uri(), stats.framer.packets,
                                                 stats.framer.rejectedFrames(), stats.packetsInPerSecond, stats.quality});
    linkStatus_->showLink(link->settings(), link->state(), link->stateReason(), stats);
  }
  const QList<RobotInfo> robots = coordinator_->robots();
  if (runtime_)
    for (const RobotInfo &r : robots)
      if (const DeviceClock *clock = runtime_->slamFeed()->deviceClock(r.id); clock && clock->valid())
        robotList_->noteClock(r.id,
                              {clock->clockFast() * 1e6, clock->driftSigma() * 1e6, clock->lastDelay() * 1e3, clock->resets()});
  robotList_->showRobots(robots, linkSummaries, now);
  QList<QPair<int, ProtocolLayoutPtr>> composerRobots;
  for (const RobotInfo &r : robots) composerRobots.append({r.id, r.layout});
  composer_->setRobots(composerRobots);
  fleet_->setRobots(composerRobots);
  {
    QList<int> ids;
    for (const RobotInfo &r : robots) ids << r.id;
    mapTabs_->editor()->setRobots(ids);
  }
  // The online grid at 1 Hz: reading it out is a pass over every cell.
  if (runtime_ && now - onlineGridAtMs_ >= 1000 && runtime_->grid()->grid().stats().scansInserted > 0) {
    onlineGridAtMs_ = now;
    mapTabs_->setOnlineGrid(runtime_->grid()->occupancy(), runtime_->grid()->frontiers());
  }
  if (now - alertsAtMs_ >= 1000) {
    alertsAtMs_ = now;
    updateAlerts(now, robots);
  }
  mapTabs_->redraw();
  if (robotList_->selectedRobot() < 0 && robotList_->rowCount() > 0)
    robotList_->selectRobot(robotList_->cellText(0, widgets::RobotListWidget::IdColumn).toInt());
  packetLog_->refresh(now);
  sensorData_->refresh(now);
  if (tabs_->currentWidget() == poseFusion_) showPoseFusion();
  if (runtime_ && runtime_->tours()->coordinatorNavigation().serves(waypoints_->robot())) {
    // A robot without a waypoint module: the coordinator's stand-in says what the module would.
    const runtime::CoordinatorNavigationState s = runtime_->tours()->coordinatorNavigation().state(waypoints_->robot());
    DecodedReport stand;
    stand.robot = uint8_t(waypoints_->robot());
    stand.receivedAtMs = now;
    for (const auto &[name, value] : {std::pair{"mode", double(int(s.mode))},
                                      {"phase", double(s.phase)},
                                      {"index", double(s.index)},
                                      {"count", double(s.count)},
                                      {"distance", s.distance}})
      stand.values.fields.push_back({name, nullptr, {value}, false});
    latestNavigation_ = stand;
    navigationDirty_ = true;
  }
  if (navigationDirty_ && latestNavigation_) {
    // Numbered along the whole tour: after a correction the robot holds only its rest.
    const runtime::TourProgress progress = runtime_->tours()->tourProgress(waypoints_->robot());
    mapTabs_->setWaypointsReached(waypoints_->robot(), progress.reached);
    waypoints_->showNavigation(latestNavigation_->values, latestNavigation_->receivedAtMs, progress.listStart,
                               progress.waypoints > 0 ? progress.waypoints : -1);
    navigationDirty_ = false;
  }
  waypoints_->showAge(now);
  teleopWidget_->showStatus(teleop_->status());
  if (moduleDataDirty_ && latestModuleData_) {
    moduleSettings_->showData(latestModuleData_->packetLayout->module, latestModuleData_->values,
                              latestModuleData_->receivedAtMs);
    moduleDataDirty_ = false;
  }
  summary_->setText(summaryText());
  runtimeStatus_->setText(runtimeStatusText());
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
             .arg(up)
             .arg(links_.size())
             .arg(packets)
             .arg(decodeErrors)
             .arg(rejected);
}

void MainWindow::showPoseFusion() {
  const int robot = robotList_->selectedRobot();
  const runtime::PoseFusionFeed *feed = runtime_ ? runtime_->poseFusion() : nullptr;
  if (!feed || robot < 0) {
    poseFusion_->showRobot(robot, nullptr, nullptr, QString(), 0);
    return;
  }
  const fusion::PoseFusionFilter *filter = feed->filter(robot);
  const QString note = !runtime_->fusedRobot(robot)
                           ? tr("SLAM's motion input is the wheel odometry (--motion wheels); start with --motion fused "
                                "or calibrated to map with the filter's pose.")
                       : runtime_->motionSource() == runtime::MotionSource::Fused
                           ? tr("SLAM's motion input is this fused pose (--motion fused).")
                           : tr("SLAM's motion input is the filter's calibrated odometry: its sensor errors taken out, "
                                "without the compass and vision heading jumps (--motion calibrated).");
  poseFusion_->showRobot(robot, feed->trace(robot), filter, note, feed->counters(robot).compassFirmwareRefused);
}

void MainWindow::showSlamSnapshot(const cairn::slam::SlamSnapshot &snapshot) { mapTabs_->showSlamSnapshot(snapshot); }

void MainWindow::onRobotSelected(int robot) {
  mapTabs_->setSelectedRobot(robot);
  sensorData_->setRobot(robot, robot >= 0 ? coordinator_->layoutOf(uint8_t(robot)) : nullptr);
  showPoseFusion();
  if (robot != waypoints_->robot()) {
    latestNavigation_.reset();
    waypoints_->setRobot(robot);
    if (robot >= 0) coordinator_->requestModuleData(uint8_t(robot), kWaypointNavigationModule);  // shows the mode at once
  }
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
  if (!report.packetLayout) return;
  if (report.robot == waypoints_->robot() && report.packetLayout->role == ModuleRole::Data &&
      report.packetLayout->module == kWaypointNavigationModule) {
    latestNavigation_ = report;
    navigationDirty_ = true;
  }
  if (report.robot != moduleSettings_->robot()) return;
  if (report.packetLayout->role != ModuleRole::Data || report.packetLayout->module != moduleSettings_->currentModule()) return;
  latestModuleData_ = report;
  moduleDataDirty_ = true;
}

void MainWindow::onRequestFinished(const RequestResult &result) {
  const auto it = pending_.constFind(result.id);
  if (it == pending_.constEnd()) return;
  const PendingRequest request = *it;
  pending_.erase(it);
  if (request.kind == RequestKind::ComposerFill) {
    if (result.ok && result.robot == composer_->robot()) composer_->fillFrom(toInputs(result.settings));
    return;
  }
  if (request.kind == RequestKind::FleetRead || request.kind == RequestKind::FleetPush) {
    if (result.ok) fleet_->showSettings(result.robot, result.module, result.settings);  // the robot's own read-back
    const bool taken = result.ok && result.mismatches.isEmpty();
    const QString answer = !result.ok                               ? tr("no: %1").arg(result.message)
                           : request.kind == RequestKind::FleetRead ? tr("read")
                           : taken                                  ? tr("taken (read back as sent)")
                                   : tr("holds otherwise: %1").arg(result.mismatches.join(QStringLiteral("; ")));
    fleet_->showOutcome(result.robot, result.module, taken, answer);
    return;
  }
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
    case RequestKind::ComposerFill:
    case RequestKind::FleetRead:
    case RequestKind::FleetPush: break;  // handled above
  }
  if (request.announce || !result.ok) moduleSettings_->showRequestResult(request.action, result);
}

}  // namespace cairn::console
