#include "console/robot_wizard_wiring.h"

#include "console/main_window.h"
#include "console/map_tabs.h"

#include "protocol/layout_loader.h"
#include "fleet/robot_catalog.h"
#include "store/schema.h"
#include "store/store_connection.h"
#include "widgets/robot_list_widget.h"
#include "widgets/robot_wizard/robot_wizard.h"

#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QStatusBar>

namespace cairn::console {

namespace {
// Opens the team database, runs `work` on it and closes it again.
// The folder of a new SQLite file is made first (the data folder may not exist yet).
template <typename Work>
QString withStore(const StoreSettings &settings, Work work) {
  if (settings.engine == StoreEngine::Sqlite && !settings.sqlitePath.isEmpty())
    QDir().mkpath(QFileInfo(settings.sqlitePath).absolutePath());
  StoreConnection connection(settings);
  if (QString error = Schema::openAndMigrate(connection); !error.isEmpty()) return error;
  return work(connection);
}

QString normalisedUri(const QString &uri) {
  const auto settings = LinkSettings::fromUri(uri.trimmed());
  return settings ? settings->uri() : uri.trimmed();
}
}  // namespace

RobotWizardWiring::RobotWizardWiring(MainWindow *window)
    : QObject(window), window_(window), store_(StoreSettings::sqliteFile(StoreSettings::defaultSqlitePath())) {}

void RobotWizardWiring::addMenu(QMenuBar *bar) {
  QMenu *menu = bar->addMenu(tr("&Robot"));
  menu->addAction(tr("&Add robot…"), this, [this] { openAddWizard(); })->setObjectName(QStringLiteral("actionAddRobot"));
  menu->addAction(tr("&Edit robot…"), this,
                  [this] {
                    const int robot = window_->robotList()->selectedRobot();
                    if (robot < 0) {
                      QMessageBox::information(window_, tr("Edit robot"), tr("Select a robot in the robot list first."));
                      return;
                    }
                    openEditWizard(robot);
                  })
      ->setObjectName(QStringLiteral("actionEditRobot"));
}

TeamRoster RobotWizardWiring::roster(int editing, QString *error) const {
  TeamRoster team;
  team.editing = editing;
  for (const RobotInfo &r : window_->coordinator()->robots()) team.heard.insert(r.id, r.linkName);
  const QString why = withStore(store_, [&team](StoreConnection &c) { return RobotCatalog(c).fillRoster(&team); });
  if (editing) team.editingName = team.stored.value(editing);
  if (error) *error = why;
  return team;
}

widgets::RobotWizard *RobotWizardWiring::openAddWizard() {
  QString error;
  TeamRoster team = roster(0, &error);
  RobotDefinition initial;
  // The lowest ID nobody uses, as a start.
  for (int id = 1; id < 255; ++id)
    if (!team.heard.contains(id) && !team.stored.contains(id)) {
      initial.networkId = id;
      break;
    }
  initial.sensors = {{QStringLiteral("odometry"), QStringLiteral("odometry"), {}},
                     {QStringLiteral("laser"), QStringLiteral("laser"), {0.12, 0, 0.2, 0, 0, 0}}};
  widgets::RobotWizard *wizard = openWizard(initial, team);
  if (!error.isEmpty()) window_->statusBar()->showMessage(tr("team database not read: %1").arg(error), 8000);
  return wizard;
}

widgets::RobotWizard *RobotWizardWiring::openEditWizard(int robot) {
  QString error;
  TeamRoster team = roster(robot, &error);
  std::optional<RobotDefinition> stored;
  if (error.isEmpty())
    error = withStore(store_, [&](StoreConnection &c) {
      QString why;
      stored = RobotCatalog(c).teamRobot(robot, &why);
      return why;
    });
  RobotDefinition initial;
  if (stored) {
    initial = *stored;
  } else {  // heard but never described: start from what the console knows of it
    initial.networkId = robot;
    initial.name = tr("robot %1").arg(robot);
    if (const ProtocolLayoutPtr layout = window_->coordinator()->layoutOf(uint8_t(robot)))
      initial.layoutJson = layoutToJson(*layout);
    if (const auto info = window_->coordinator()->robot(uint8_t(robot)))
      for (const Link *link : window_->links())
        if (link->settings().name == info->linkName) initial.linkUri = link->settings().uri();
  }
  widgets::RobotWizard *wizard = openWizard(initial, team);
  if (!error.isEmpty()) window_->statusBar()->showMessage(tr("team database not read: %1").arg(error), 8000);
  return wizard;
}

widgets::RobotWizard *RobotWizardWiring::openWizard(const RobotDefinition &initial, const TeamRoster &team) {
  if (wizard_) wizard_->close();  // one at a time: the roster of an older one may be stale
  QStringList links;
  for (const Link *link : window_->links()) links << link->settings().uri();
  auto *wizard = new widgets::RobotWizard(initial, team, links, window_);
  wizard->setAttribute(Qt::WA_DeleteOnClose);
  wizard->setCommit([this](const RobotDefinition &robot, int replacing) { return commit(robot, replacing); });
  wizard_ = wizard;
  wizard->show();
  return wizard;
}

QString RobotWizardWiring::commit(const RobotDefinition &robot, int replacing) {
  const double now = QDateTime::currentMSecsSinceEpoch() / 1000.0;
  const QString error =
      withStore(store_, [&](StoreConnection &c) { return RobotCatalog(c).saveTeamRobot(robot, replacing, now).error; });
  if (!error.isEmpty()) return error;
  makeLive(robot);
  window_->statusBar()->showMessage(tr("robot %1 '%2' stored in %3").arg(robot.networkId).arg(robot.name, store_.describe()),
                                    5000);
  emit robotCommitted(robot.networkId);
  return {};
}

void RobotWizardWiring::makeLive(const RobotDefinition &robot) {
  const LayoutLoadResult layout =
      robot.layoutJson.isEmpty() ? LayoutLoadResult{builtinRobotLayout(), {}} : parseLayout(robot.layoutJson, robot.name);
  Coordinator *coordinator = window_->coordinator();
  coordinator->setRobotName(uint8_t(robot.networkId), robot.name);
  if (layout.ok()) coordinator->setRobotLayout(uint8_t(robot.networkId), layout.layout);
  window_->mapTabs()->setRobotDefinition(robot);             // sensor frames and model in the 3D view
  window_->useSensorMounts(robot.networkId, robot.sensors);  // … and in SLAM and the online grid
  window_->robotList()->setConfiguredRobot(robot.networkId, robot.name, robot.linkUri.trimmed());  // greyed until heard
  const QString uri = normalisedUri(robot.linkUri);
  if (uri.isEmpty()) return;
  for (const Link *link : window_->links())
    if (link->settings().uri() == uri) return;  // the robot shares a radio already open
  if (const auto settings = LinkSettings::fromUri(robot.linkUri.trimmed())) window_->addLink(*settings);
}

QString RobotWizardWiring::loadTeam() {
  // No database file yet: no robot was ever stored, and starting the window makes none.
  if (store_.engine == StoreEngine::Sqlite && !QFileInfo::exists(store_.sqlitePath)) return {};
  QList<RobotDefinition> robots;
  const QString error = withStore(store_, [&robots](StoreConnection &c) {
    QString why;
    robots = RobotCatalog(c).teamRobots(&why);
    return why;
  });
  if (!error.isEmpty()) return tr("team robots not loaded: %1").arg(error);
  for (const RobotDefinition &robot : robots) makeLive(robot);
  return {};
}

}  // namespace cairn::console
