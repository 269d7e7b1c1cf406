#include "console/map_tabs.h"
#include "console/session_3d_panel.h"

#include <cmath>
#include <functional>

#include "widgets/view3d/floor_grid.h"
#include "widgets/view3d/vtk_view_widget.h"
#include "widgets/view3d/vtk_view_host.h"
#include "widgets/view3d/scene_legend_widget.h"
#include "fleet/robot_definition.h"
#include "widgets/maps/grid_editor_widget.h"
#include "widgets/maps/team_map_view.h"
#include "widgets/waypoint_list_widget.h"

#include "slam/pose_composition.h"
#include "maps/map_server_format.h"
#include "maps/mapinfo_format.h"

#include <Eigen/Geometry>

#include <QAction>
#include <QCoreApplication>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenu>
#include <QTime>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

namespace cairn::console {

namespace {
/// A toolbar's "Layers" button and the menu it opens.
QMenu *addLayerMenu(QToolBar *bar, const QString &objectName, const QString &toolTip) {
  auto *button = new QToolButton(bar);
  button->setObjectName(objectName);
  button->setText(QObject::tr("Layers"));
  button->setToolTip(toolTip);
  button->setPopupMode(QToolButton::InstantPopup);
  auto *menu = new QMenu(button);
  button->setMenu(menu);
  bar->addWidget(button);
  return menu;
}

/// One layer's check item in that menu.
void addLayerAction(QMenu *menu, const QString &name, const QString &objectName, bool shown, std::function<void(bool)> toggled) {
  QAction *a = menu->addAction(name);
  a->setObjectName(objectName);
  a->setCheckable(true);
  a->setChecked(shown);
  QObject::connect(a, &QAction::toggled, menu, std::move(toggled));
}
QColor toQColor(const view3d::Rgb &c) { return QColor::fromRgbF(float(c.r), float(c.g), float(c.b)); }

QVBoxLayout *pageLayout(QWidget *page) {
  auto *layout = new QVBoxLayout(page);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  return layout;
}
}  // namespace

MapTabs::MapTabs(QWidget *pageParent) : QObject(pageParent) {
  build3dPage(pageParent);
  buildMapPage(pageParent);
  editor_ = new widgets::GridEditorWidget(pageParent);
  editorPage_ = editor_;
  connect(editor_, &widgets::GridEditorWidget::sendPathRequested, this, &MapTabs::pathSendRequested);
  const QString world = defaultWorldPath();
  QString why;
  if (!world.isEmpty() && !loadWorld(world, &why)) mapStatus_->setText(why);
  worldIsTeams_ = false;  // the built-in office until a scenario or the operator names the world
  // The editor starts on the world's floor plan (resources/maps/README.md: office.png at
  // 2 cm/px, 10 cm cells, free ≥ 90 %, unknown ≥ 40 %), so it shows what the grid came from.
  const QString plan = QFileInfo(world).dir().filePath(QStringLiteral("office.png"));
  if (!world.isEmpty() && QFileInfo::exists(plan)) {
    editor_->setLivePreview(false);
    editor_->setCmPerPixel(2.0);
    editor_->setAutomaticOptions(10.0, 90.0, 40.0);
    editor_->openPlan(plan);  // generates the grid
    editor_->setLivePreview(true);
    editor_->undoStack()->clear();  // the starting document is not an edit to undo
  }
}

QString MapTabs::defaultWorldPath() {
  const QStringList candidates{
#ifdef CAIRN_MAPS_SOURCE_DIR
      QStringLiteral(CAIRN_MAPS_SOURCE_DIR "/office.xml"),
#endif
#ifdef CAIRN_MAPS_INSTALL_DIR
      QStringLiteral(CAIRN_MAPS_INSTALL_DIR "/office.xml"),
#endif
      QCoreApplication::applicationDirPath() + QStringLiteral("/../share/cairn/maps/office.xml")};
  for (const QString &c : candidates)
    if (QFileInfo::exists(c)) return QDir::cleanPath(c);
  return {};
}

void MapTabs::build3dPage(QWidget *parent) {
  view3dPage_ = new QWidget(parent);
  view3dPage_->setObjectName(QStringLiteral("view3dPage"));
  QVBoxLayout *layout = pageLayout(view3dPage_);
  if (!view3d::VtkViewWidget::openGlUsable(&view3dProblem_)) {
    // Never a GL widget here: Qt's offscreen platform (and a display without GL 3.2) crash on one.
    auto *label = new QLabel(tr("The 3D view is off: %1").arg(view3dProblem_), view3dPage_);
    label->setObjectName(QStringLiteral("view3dProblem"));
    label->setAlignment(Qt::AlignCenter);
    label->setWordWrap(true);
    layout->addWidget(label);
    return;
  }
  view3dProblem_.clear();
  auto *bar = new QToolBar(view3dPage_);
  bar->setObjectName(QStringLiteral("view3dToolbar"));
  // In a native window of its own, so the rest of the console is not GL-composited (vtk_view_host.h).
  auto *host = new view3d::VtkViewHost({}, view3dPage_);
  view3d_ = host->view();
  bar->addAction(tr("Reset view"), view3d_, &view3d::VtkViewWidget::overview)
      ->setToolTip(tr("Back to the starting view: the whole map from above at an angle (R)"));
  bar->addAction(tr("Top view"), view3d_, &view3d::VtkViewWidget::topView)->setToolTip(tr("Look straight down (T)"));
  follow_ = bar->addAction(tr("Follow selected robot"));
  follow_->setCheckable(true);
  follow_->setToolTip(tr("Keep the robot selected in the robot list at the centre"));
  connect(follow_, &QAction::toggled, this, [this](bool on) { view3d_->followRobot(on ? selected_ : -1); });
  connect(view3d_, &view3d::VtkViewWidget::followChanged, this, [this](int robot) {
    const QSignalBlocker block(follow_);
    follow_->setChecked(robot >= 0);
  });
  // The layer panel, as on the 2D Map: every layer on its own; the legend names what is drawn.
  QMenu *layerMenu = addLayerMenu(bar, QStringLiteral("view3dLayers"),
                                  tr("Show or hide what the 3D view draws; the legend beside it names the layers shown"));
  for (view3d::SceneLayer layer : view3d::kSceneLayers)
    addLayerAction(layerMenu, QString::fromStdString(view3d::sceneLayerName(layer)),
                   QStringLiteral("view3dLayer%1").arg(int(layer)), view3d_->scene().layerVisible(layer), [this, layer](bool on) {
                     for (view3d::VtkViewWidget *view : {view3d_, session3d_ ? session3d_->sessionView() : nullptr})
                       if (view) {
                         view->scene().setLayerVisible(layer, on);
                         view->sceneChanged();
                       }
                     refreshLegend3d();
                   });
  bar->addSeparator();
  bar->addAction(tr("Screenshot…"), this, &MapTabs::exportScreenshot);
  bar->addAction(tr("Export mesh…"), this, &MapTabs::exportMesh);
  connect(view3d_, &view3d::VtkViewWidget::robotPicked, this, &MapTabs::robotPicked);
  layout->addWidget(bar);
  // A recorded session of the team database, in a view of its own in the live view's place.
  session3d_ = new Session3dPanel(
      host,
      [](QWidget *page) {
        auto *sessionHost = new view3d::VtkViewHost({}, page);
        return std::pair<QWidget *, view3d::VtkViewWidget *>(sessionHost, sessionHost->view());
      },
      view3dPage_);
  connect(session3d_, &Session3dPanel::problem, this, &MapTabs::problem);
  layout->addWidget(session3d_);
  legend3d_ = new view3d::SceneLegendWidget(view3dPage_);
  auto *viewAndLegend = new QHBoxLayout;
  viewAndLegend->setContentsMargins(0, 0, 0, 0);
  viewAndLegend->addWidget(host, 1);
  viewAndLegend->addWidget(legend3d_);
  layout->addLayout(viewAndLegend, 1);
  // The legend follows the scene: robots appear, features and the floor arrive.
  auto *legendTimer = new QTimer(legend3d_);
  connect(legendTimer, &QTimer::timeout, this, &MapTabs::refreshLegend3d);
  legendTimer->start(1000);
  refreshLegend3d();
}

void MapTabs::refreshLegend3d() {
  if (!view3d_ || !legend3d_) return;
  // The legend of the view shown: a recorded session's in the live view's place.
  const bool session =
      session3d_ && session3d_->sessionView() && session3d_->sessionWidget() && session3d_->sessionWidget()->isVisible();
  legend3d_->showEntries((session ? session3d_->sessionView() : view3d_)->scene().legend());
}

void MapTabs::setRobotDefinition(const RobotDefinition &robot) {
  depthMounts_.remove(robot.networkId);
  for (const SensorDefinition &s : robot.sensors)
    if (s.type == QLatin1String("depth_camera") && !depthMounts_.contains(robot.networkId)) {
      Eigen::Matrix<double, 6, 1> m;
      m << s.mount.x, s.mount.y, s.mount.z, s.mount.roll, s.mount.pitch, s.mount.yaw;
      depthMounts_.insert(robot.networkId, m);
    }
  if (!view3d_) return;
  std::vector<view3d::SensorMount> mounts;
  int next = 1;  // sensor 0 is the first laser: the mount laser scans are placed by
  bool laser = false;
  for (const SensorDefinition &s : robot.sensors) {
    view3d::SensorMount m;
    m.sensor = !laser && s.type == QLatin1String("laser") ? 0 : next++;
    laser = laser || m.sensor == 0;
    m.name = s.name.toStdString();
    m.position = Eigen::Vector3d(s.mount.x, s.mount.y, s.mount.z);
    m.rpy = Eigen::Vector3d(s.mount.roll, s.mount.pitch, s.mount.yaw);
    mounts.push_back(std::move(m));
  }
  view3d_->scene().setSensorMounts(robot.networkId, std::move(mounts));
  if (!robot.modelPath.isEmpty()) {
    std::string why;
    if (!view3d_->scene().setRobotModelFile(robot.networkId, robot.modelPath.toStdString(), &why))
      emit problem(tr("robot %1's 3D model is not shown: %2").arg(robot.networkId).arg(QString::fromStdString(why)));
  }
  view3d_->sceneChanged();
}

void MapTabs::buildMapPage(QWidget *parent) {
  mapPage_ = new QWidget(parent);
  mapPage_->setObjectName(QStringLiteral("mapPage"));
  QVBoxLayout *layout = pageLayout(mapPage_);
  auto *bar = new QToolBar(mapPage_);
  teamMap_ = new widgets::TeamMapView(mapPage_);
  teamMap_->setRobotColours([](int robot) { return toQColor(view3d::robotColour(robot)); });
  bar->addAction(tr("Fit map"), teamMap_, &widgets::TeamMapView::fitAll);
  bar->addAction(tr("Open world map…"), this, [this] {
    const QString path = QFileDialog::getOpenFileName(mapPage_, tr("World map"), QFileInfo(worldPath_).absolutePath(),
                                                      tr("Occupancy grids (*.xml *.yaml)"));
    QString why;
    if (!path.isEmpty() && !loadWorld(path, &why)) emit problem(why);
  });
  // The layer panel: every drawn layer on its own, the legend naming the ones shown.
  QMenu *layerMenu =
      addLayerMenu(bar, QStringLiteral("mapLayers"), tr("Show or hide what the map draws; the legend names the layers shown"));
  for (widgets::MapLayer layer : widgets::kMapLayers)
    addLayerAction(layerMenu, widgets::TeamMapView::layerName(layer), QStringLiteral("mapLayer%1").arg(int(layer)),
                   teamMap_->layerVisible(layer), [this, layer](bool on) { teamMap_->setLayerVisible(layer, on); });
  bar->addAction(tr("Save online grid…"), this, [this] {
    if (teamMap_->onlineGrid().empty()) {
      emit problem(tr("no online grid yet: the robots' range sensors have not reported"));
      return;
    }
    const QString path = QFileDialog::getSaveFileName(mapPage_, tr("Save the online grid"), QStringLiteral("online-grid.xml"),
                                                      tr("MAPINFO XML (*.xml);;map_server YAML + PGM (*.yaml)"));
    if (path.isEmpty()) return;
    const maps::MapStatus saved = path.endsWith(QLatin1String(".yaml"), Qt::CaseInsensitive)
                                      ? maps::writeMapServerYaml(teamMap_->onlineGrid(), path.toStdString())
                                      : maps::writeMapInfoFile(teamMap_->onlineGrid(), path.toStdString());
    if (!saved) emit problem(tr("the online grid was not saved: %1").arg(QString::fromStdString(saved.error)));
  });
  // Hand corrections and planning on what the team has seen: the grid as it is now becomes
  // the editor's document (one undo step); the live grid goes on growing beside it.
  bar->addAction(tr("Edit online grid"), this, [this] { editOnlineGrid(); });
  onlineGridStatus_ = new QLabel(mapPage_);
  onlineGridStatus_->setObjectName(QStringLiteral("onlineGridStatus"));
  onlineGridStatus_->setContentsMargins(8, 0, 8, 0);
  bar->addWidget(onlineGridStatus_);
  mapStatus_ = new QLabel(mapPage_);
  mapStatus_->setObjectName(QStringLiteral("mapStatus"));
  mapStatus_->setContentsMargins(8, 0, 8, 0);
  bar->addWidget(mapStatus_);
  connect(teamMap_, &widgets::TeamMapView::robotPicked, this, &MapTabs::robotPicked);
  // The tour tool: RViz's goal tool and QGroundControl's plan view, for the selected robot.
  tourTool_ = bar->addAction(tr("Place tour"));
  tourTool_->setObjectName(QStringLiteral("mapTourTool"));
  tourTool_->setCheckable(true);
  tourTool_->setToolTip(
      tr("Click on the map to add a waypoint to the selected robot's tour; drag one to move it, "
         "right-click to delete it. Send it from the Waypoints tab."));
  connect(tourTool_, &QAction::toggled, this, [this](bool on) {
    teamMap_->setTourEditing(on);
    showTourMessage(on ? tourHint(selected_) : QString(), true);
  });
  connect(teamMap_, &widgets::TeamMapView::draftWaypointPlaced, this, &MapTabs::draftWaypointPlaced);
  connect(teamMap_, &widgets::TeamMapView::draftWaypointMoved, this, &MapTabs::draftWaypointMoved);
  connect(teamMap_, &widgets::TeamMapView::draftWaypointDeleted, this, &MapTabs::draftWaypointDeleted);
  tourLine_ = new QLabel(mapPage_);
  tourLine_->setObjectName(QStringLiteral("mapTourMessage"));
  tourLine_->setWordWrap(true);
  tourLine_->setContentsMargins(8, 2, 8, 2);
  tourLine_->hide();
  cursorLine_ = new QLabel(mapPage_);
  cursorLine_->setObjectName(QStringLiteral("mapCursor"));
  cursorLine_->setContentsMargins(8, 0, 8, 0);
  cursorLine_->setMinimumWidth(cursorLine_->fontMetrics().horizontalAdvance(QStringLiteral("map x -000.00 m, y -000.00 m")));
  connect(teamMap_, &widgets::TeamMapView::cursorMoved, this,
          [this](QPointF p) { cursorLine_->setText(tr("map x %1 m, y %2 m").arg(p.x(), 0, 'f', 2).arg(p.y(), 0, 'f', 2)); });
  bar->addWidget(cursorLine_);
  layout->addWidget(bar);
  layout->addWidget(tourLine_);
  layout->addWidget(teamMap_, 1);
}

QString MapTabs::tourHint(int robot) {
  if (robot < 0) return tr("Tour tool: select a robot (in the list or on the map) to place its tour.");
  return tr("Tour tool: click adds a waypoint for robot %1 in the map frame (x right, y up, metres); "
            "drag moves one, right-click deletes one; Send on the Waypoints tab.")
      .arg(robot);
}

void MapTabs::showTourMessage(const QString &text, bool ok) {
  tourLine_->setText(text);
  tourLine_->setStyleSheet(ok ? QString() : QStringLiteral("color: #c01010;"));
  tourLine_->setVisible(!text.isEmpty());
}

QString MapTabs::tourMessage() const { return tourLine_->text(); }

void MapTabs::setDraft(int robot, const QList<widgets::Waypoint> &draft) {
  QList<QPointF> points;
  for (const widgets::Waypoint &w : draft) points << QPointF(w.x, w.y);
  teamMap_->setDraft(robot, points);
}

void MapTabs::setWaypointsReached(int robot, int reached) { teamMap_->setWaypointsReached(robot, reached); }

bool MapTabs::loadWorld(const QString &pathIn, QString *error) {
  // Scenarios name the simulator's world, often a line map (office_lines.xml); its grid
  // lies beside it as resources/maps/README.md describes (office.xml).
  QString path = pathIn;
  if (path.endsWith(QLatin1String("_lines.xml"))) {
    const QString grid = path.left(path.size() - int(qstrlen("_lines.xml"))) + QStringLiteral(".xml");
    if (QFileInfo::exists(grid)) path = grid;
  }
  const std::string file = path.toStdString();
  std::optional<maps::OccupancyGrid> grid;
  std::string why;
  if (path.endsWith(QLatin1String(".yaml"), Qt::CaseInsensitive) || path.endsWith(QLatin1String(".yml"), Qt::CaseInsensitive)) {
    auto r = maps::readMapServerYaml(file);
    if (r)
      grid = std::move(r.value().grid);
    else
      why = r.error();
  } else {
    auto r = maps::readMapInfoFile(file);
    if (r)
      grid = std::move(r.value());
    else
      why = r.error();
  }
  if (!grid) {
    if (error) *error = QString::fromStdString(why);
    return false;
  }
  world_ = std::move(*grid);
  worldPath_ = path;
  worldIsTeams_ = true;
  teamMap_->setGrid(world_);
  if (view3d_) view3d_->setFloor(view3d::floorFromGrid(world_));
  mapStatus_->setText(tr("%1 · %2 × %3 cells of %4 cm")
                          .arg(QFileInfo(path).fileName())
                          .arg(world_.cols())
                          .arg(world_.rows())
                          .arg(world_.cellWidth() * 100, 0, 'g', 3));
  return true;
}

using slam::composePoses;
using slam::relativePose;

void MapTabs::setOdometryOrigin(int robot, const Eigen::Vector3d &origin) { odometryOrigin_.insert(robot, origin); }

void MapTabs::onReport(const DecodedReport &report) {
  if (!report.packetLayout || report.packetLayout->name != "DeadReckoningData" || !report.values.ok()) return;
  const Eigen::Vector3d odometry(report.values.value("x"), report.values.value("y"), report.values.value("theta"));
  const Eigen::Vector3d pose = composePoses(odometryOrigin_.value(report.robot, Eigen::Vector3d::Zero()), odometry);
  deadReckoning_.insert(report.robot, pose);
  const Eigen::Vector3d shown = *latestPose(report.robot);
  teamMap_->setRobotPose(report.robot, shown);
  if (view3d_) view3d_->setRobotPose(report.robot, shown);
}

std::optional<Eigen::Vector3d> MapTabs::latestPose(int robot) const {
  const auto dr = deadReckoning_.constFind(robot);
  if (const auto it = slamPose_.constFind(robot); it != slamPose_.constEnd()) {
    const auto then = deadReckoningAtSnapshot_.constFind(robot);
    if (dr == deadReckoning_.constEnd() || then == deadReckoningAtSnapshot_.constEnd()) return *it;
    return composePoses(*it, relativePose(*then, *dr));
  }
  if (dr != deadReckoning_.constEnd()) return *dr;
  return std::nullopt;
}

void MapTabs::onLaserScan(const LaserScan &scan) {
  const auto pose = latestPose(scan.robot);
  if (!pose) return;  // no pose yet: the scan cannot be placed
  teamMap_->setLaserScan(scan, *pose);
  if (view3d_) view3d_->addLaserScan(scan, *pose);
}

void MapTabs::onDepthCloud(const DepthCloud &cloud) {
  if (!view3d_) return;
  const auto pose = latestPose(cloud.robot);
  if (!pose) return;  // no pose yet: the cloud cannot be placed
  Eigen::Matrix<double, 6, 1> mount;
  mount << 0.0, 0.0, 0.3, 0.0, 0.0, 0.0;  // the simulator's camera (core/sim DepthCameraOptions)
  if (const auto m = depthMounts_.constFind(cloud.robot); m != depthMounts_.constEnd()) mount = *m;
  const Eigen::Isometry3d cameraToWorld =
      Eigen::Translation3d((*pose)(0), (*pose)(1), 0.0) * Eigen::AngleAxisd((*pose)(2), Eigen::Vector3d::UnitZ()) *
      Eigen::Translation3d(mount(0), mount(1), mount(2)) * Eigen::AngleAxisd(mount(5), Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(mount(4), Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(mount(3), Eigen::Vector3d::UnitX());
  const Eigen::Isometry3f T = cameraToWorld.cast<float>();
  std::vector<Eigen::Vector3f> world;
  world.reserve(cloud.pointCount());
  for (std::size_t i = 0; i < cloud.pointCount(); ++i)
    world.push_back(T * Eigen::Vector3f(cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]));
  view3d_->addPoints(cloud.robot, world);
}

// Called by H1's SLAM worker wiring (SlamWorker::snapshotReady → MainWindow::showSlamSnapshot).
void MapTabs::showSlamSnapshot(const slam::SlamSnapshot &snapshot) {
  slamPose_.clear();
  deadReckoningAtSnapshot_.clear();
  for (const auto &robot : snapshot.robots) {
    slamPose_.insert(robot.id, robot.pose);
    if (const auto dr = deadReckoning_.constFind(robot.id); dr != deadReckoning_.constEnd())
      deadReckoningAtSnapshot_.insert(robot.id, *dr);
  }
  teamMap_->showSnapshot(snapshot);
  if (view3d_) view3d_->showSnapshot(snapshot);
}

void MapTabs::setSelectedRobot(int robot) {
  if (robot != selected_ && tourTool_ && tourTool_->isChecked()) showTourMessage(tourHint(robot), true);
  selected_ = robot;
  teamMap_->setSelectedRobot(robot);
  if (view3d_ && follow_ && follow_->isChecked()) view3d_->followRobot(robot);
}

void MapTabs::setWaypoints(int robot, const QList<widgets::Waypoint> &tour) {
  QList<QPointF> points;
  view3d::RobotPath path;
  for (const widgets::Waypoint &w : tour) {
    points << QPointF(w.x, w.y);
    path.waypoints.emplace_back(w.x, w.y);
  }
  teamMap_->setWaypoints(robot, points);
  if (view3d_) view3d_->setPath(robot, path);
}

bool MapTabs::editOnlineGrid() {
  if (teamMap_->onlineGrid().empty()) {
    emit problem(tr("no online grid yet: the robots' range sensors have not reported"));
    return false;
  }
  editor_->openGrid(teamMap_->onlineGrid(),
                    tr("the online grid of %1").arg(QTime::currentTime().toString(QStringLiteral("hh:mm:ss"))));
  emit editorRequested();
  return true;
}

void MapTabs::setOnlineGrid(const maps::OccupancyGrid &grid, const std::vector<maps::FrontierRegion> &frontiers) {
  teamMap_->setOnlineGrid(grid);
  teamMap_->setFrontiers(frontiers);
  const std::size_t known = grid.count(maps::CellState::Free) + grid.count(maps::CellState::Occupied);
  onlineGridStatus_->setText(tr("online grid: %1 m² seen, %2 cells occupied, %3 frontiers")
                                 .arg(double(known) * grid.cellWidth() * grid.cellHeight(), 0, 'f', 0)
                                 .arg(grid.count(maps::CellState::Occupied))
                                 .arg(frontiers.size()));
}

void MapTabs::redraw() {
  if (teamMap_->isVisible()) teamMap_->refresh();
}

void MapTabs::exportScreenshot() {
  const QString path = QFileDialog::getSaveFileName(view3dPage_, tr("Save the 3D view"), QStringLiteral("cairn-3d.png"),
                                                    tr("Images (*.png *.jpg)"));
  if (path.isEmpty()) return;
  QString why;
  if (!view3d_->saveScreenshot(path, &why)) emit problem(tr("3D screenshot not saved: %1").arg(why));
}

void MapTabs::exportMesh() {
  const QString path = QFileDialog::getSaveFileName(view3dPage_, tr("Export the map mesh"), QStringLiteral("cairn-map.ply"),
                                                    tr("Meshes (*.ply *.stl *.obj)"));
  if (path.isEmpty()) return;
  QString why;
  if (!view3d_->exportMesh(path, &why)) emit problem(tr("mesh not exported: %1").arg(why));
}

}  // namespace cairn::console
