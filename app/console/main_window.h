#pragma once
// The console window: wires the Coordinator and the links to the widgets. Packets only
// reach the widgets' buffers; one frame timer (~25 Hz) redraws everything.
// Thread affinity: the GUI thread; links deliver to it by queued signals.

#include "console/console_options.h"

#include "runtime/team_alerts.h"
#include "widgets/coordinator_settings.h"

#include "fleet/robot_definition.h"
#include "links/link.h"
#include "team/coordinator.h"

#include "slam/slam_snapshot.h"

#include <QHash>
#include <QList>
#include <QMainWindow>
#include <QTimer>

#include <optional>

class QLabel;
class QTabWidget;

namespace cairn::widgets {
class LinkStatusWidget;
class ModuleSettingsWidget;
class PacketLogWidget;
class RobotListWidget;
class CommandComposerWidget;
class FleetSettingsWidget;
class PoseFusionWidget;
class SensorDataWidget;
class TeleopWidget;
class WaypointListWidget;
struct Waypoint;
}  // namespace cairn::widgets

namespace cairn::runtime {
class SimulatedTeam;
class TeamRuntime;
}  // namespace cairn::runtime

namespace cairn::console {

class MapTabs;
class RobotWizardWiring;
class ConnectionManagerWiring;
class TeleopController;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(ConsoleOptions options, QWidget *parent = nullptr);
  ~MainWindow() override;

  /// Opens the links of the options and starts the simulated team. Call once.
  void start();
  /// Opens one more link and hands it to the coordinator.
  Link *addLink(const LinkSettings &settings);
  /// Closes the link of that name and forgets it; false when there is none.
  bool removeLink(const QString &name);

  Coordinator *coordinator() const { return coordinator_; }
  const QList<Link *> &links() const { return links_; }
  widgets::RobotListWidget *robotList() const { return robotList_; }
  widgets::PacketLogWidget *packetLog() const { return packetLog_; }
  widgets::ModuleSettingsWidget *moduleSettings() const { return moduleSettings_; }
  widgets::LinkStatusWidget *linkStatus() const { return linkStatus_; }
  /// The Links tab: add and remove links, replay controls (connection_manager_wiring.h).
  ConnectionManagerWiring *connectionManager() const { return connections_; }
  widgets::SensorDataWidget *sensorData() const { return sensorData_; }
  /// The Pose Fusion tab: the selected robot's headings by source and its filter's estimates.
  widgets::PoseFusionWidget *poseFusion() const { return poseFusion_; }
  widgets::WaypointListWidget *waypoints() const { return waypoints_; }
  widgets::TeleopWidget *teleopPanel() const { return teleopWidget_; }
  TeleopController *teleop() const { return teleop_; }
  QTabWidget *tabs() const { return tabs_; }
  widgets::CommandComposerWidget *commandComposer() const { return composer_; }
  /// The Fleet Settings tab: one module's settings across the team, pushed to many robots.
  widgets::FleetSettingsWidget *fleetSettings() const { return fleet_; }
  /// Robot → Add robot… / Edit robot… (the robot wizard) and the stored team robots.
  RobotWizardWiring *robotWizard() const { return robotWizard_; }
  /// Shows a tab by its --tab name: sensors, waypoints, settings, fleet, packets, links, map, 3d, editor.
  bool showTab(const QString &name);
  /// The Map, 3D Map and Map Editor tabs.
  MapTabs *mapTabs() const { return mapTabs_; }
  /// The team runtime (SLAM, the grid, tours, recording); null before start().
  runtime::TeamRuntime *runtime() const { return runtime_; }
  /// A robot's sensors as its definition places them (the wizard, the team database): to
  /// SLAM and the online grid now, or when the team runtime starts.
  void useSensorMounts(int robot, const QList<cairn::SensorDefinition> &sensors);
  /// A SLAM snapshot for the Map and 3D Map tabs (robot poses with covariance, line and point
  /// features). The SLAM worker's snapshotReady is connected here (queued, GUI thread).
  void showSlamSnapshot(const cairn::slam::SlamSnapshot &snapshot);
  /// The Pose Fusion tab brought up to date for the selected robot (while it is shown).
  void showPoseFusion();

  const widgets::CoordinatorSettings &coordinatorSettings() const { return settings_; }
  /// Applies new coordinator settings to teleop, the views and the timer; `save` stores them.
  void applyCoordinatorSettings(const widgets::CoordinatorSettings &settings, bool save = true);
  void showCoordinatorSettingsDialog();
  /// Why the robot cannot be driven now (link down, silent), or empty.
  QString linkProblem(int robot) const;
  /// The team summary shown in the status bar.
  QString summaryText() const;
  /// Why the simulated team is not running, or empty.
  QString simulationProblem() const { return simulationProblem_; }
  /// The SLAM thread and the session recorder (team_runtime.h); made by start().
  runtime::TeamRuntime *teamRuntime() const { return runtime_; }
  /// The recorder and SLAM line of the status bar.
  QString runtimeStatusText() const;
  /// The alert banner's text under the robot list (empty: no alert holds).
  QString alertText() const;

 protected:
  void closeEvent(QCloseEvent *event) override;

 private:
  enum class RequestKind { Get, Update, Default, Data, ComposerFill, FleetRead, FleetPush };
  struct PendingRequest {
    RequestKind kind = RequestKind::Get;
    QString action;        ///< "Get", "Update", … for the result line
    bool announce = true;  ///< false: a background read, only a failure is worth a line
  };

  void buildMenus();
  void startSimulatedTeam();
  void shutDown();
  void redraw();
  /// The alert banner from the team's poses, tours and links (1 Hz).
  void updateAlerts(qint64 nowMs, const QList<RobotInfo> &robots);
  void onRobotSelected(int robot);
  void onReport(const DecodedReport &report);
  void onRequestFinished(const RequestResult &result);
  void track(quint64 requestId, RequestKind kind, const QString &action, bool announce = true);
  /// Reads the shown module's settings and data from the selected robot.
  void requestSelectedModuleState();
  void showProblem(const QString &message);
  void buildTeleop();
  void sendTour(const QList<widgets::Waypoint> &tour);
  /// Why `tour` cannot be driven by `robot` on the world map (maps::WorldPathPlanner::checkTour),
  /// or empty (also when no world map is loaded).
  QString tourProblem(int robot, const QList<widgets::Waypoint> &tour) const;
  /// A checked edit of the shown robot's draft from the Map tab; a refused one says why.
  void editDraft(int robot, const QList<widgets::Waypoint> &draft, const QString &what);
  std::optional<QPointF> robotPosition(int robot) const;
  /// A confirmed hazardous command (protocol/command_hazard.h): logged, and recorded in the
  /// session's operator_actions with the operator ($USER) and the outcome.
  void recordConfirmedCommand(int robot, const QString &command, const QString &hazard, const QString &error);
  void sendMode(int mode, const QString &hazard);
  /// The name of the robot's Update…Settings packet of `module` ("UpdateCompassSettings").
  QString updateCommandName(int robot, int module) const;
  /// The Waypoints tab's status line from the tour controller's answers.
  void connectTourStatus();
  /// The robot after the controlled one in ID order (wrapping), or −1.
  int nextRobot(int after) const;

  ConsoleOptions options_;
  Coordinator *coordinator_ = nullptr;
  runtime::SimulatedTeam *team_ = nullptr;
  runtime::TeamRuntime *runtime_ = nullptr;
  QHash<int, QList<cairn::SensorDefinition>> sensorMounts_;  ///< by robot, for a runtime made later
  QList<Link *> links_;
  QHash<quint64, PendingRequest> pending_;
  QHash<int, qint64> lastRebootQueryMs_;  ///< per robot: when a restart last made us read it
  qint64 onlineGridAtMs_ = 0;             ///< when the Map tab last got the online grid
  runtime::TeamAlerts alerts_;            ///< stuck and blocked robots, corrections that stay large, silent links
  qint64 alertsAtMs_ = 0;
  QLabel *alertBanner_ = nullptr;                  ///< the alerts that hold now, in plain words
  std::optional<DecodedReport> latestModuleData_;  ///< newest data report of the shown module, drawn by the timer
  bool moduleDataDirty_ = false;
  std::optional<DecodedReport> latestNavigation_;  ///< newest WaypointNavigationData of the Waypoints tab's robot
  bool navigationDirty_ = false;
  widgets::CoordinatorSettings settings_;
  QString simulationProblem_;
  bool shutDown_ = false;

  widgets::RobotListWidget *robotList_ = nullptr;
  widgets::PacketLogWidget *packetLog_ = nullptr;
  widgets::ModuleSettingsWidget *moduleSettings_ = nullptr;
  widgets::LinkStatusWidget *linkStatus_ = nullptr;
  ConnectionManagerWiring *connections_ = nullptr;
  widgets::SensorDataWidget *sensorData_ = nullptr;
  widgets::PoseFusionWidget *poseFusion_ = nullptr;
  widgets::WaypointListWidget *waypoints_ = nullptr;
  widgets::TeleopWidget *teleopWidget_ = nullptr;
  TeleopController *teleop_ = nullptr;
  widgets::CommandComposerWidget *composer_ = nullptr;
  widgets::FleetSettingsWidget *fleet_ = nullptr;
  QWidget *packetsPage_ = nullptr;  ///< the packet debugger and the command composer
  RobotWizardWiring *robotWizard_ = nullptr;
  MapTabs *mapTabs_ = nullptr;
  QTabWidget *tabs_ = nullptr;
  QLabel *summary_ = nullptr;
  QLabel *problem_ = nullptr;
  QLabel *runtimeStatus_ = nullptr;  ///< session, rows written, SLAM features, problems
  QTimer frameTimer_;
};

}  // namespace cairn::console
