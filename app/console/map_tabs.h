#pragma once
// The console's map pages (issues 7 and 8), kept out of MainWindow: the "3D Map" tab (VTK
// view with a camera toolbar, or a label saying why OpenGL is off), the "Map" tab (2D top
// view of the world's occupancy grid with the live team) and the "Map Editor" tab (grid
// editor and path planner). Fed by the window: reports (DeadReckoningData poses), laser
// scans, SLAM snapshots, waypoint tours; the Map tab repaints on the window's frame timer.
// Thread affinity: the GUI thread.

#include "team/coordinator.h"

#include "slam/slam_snapshot.h"
#include "maps/occupancy_grid.h"
#include "maps/online_grid.h"
#include "widgets/waypoint_list_widget.h"  // Waypoint: complete for the signal's metatype

#include <Eigen/Core>

#include <QHash>
#include <QList>
#include <QObject>
#include <QPointF>
#include <QString>

#include <optional>

class QAction;
class QLabel;
class QWidget;

namespace cairn {
struct RobotDefinition;
}
namespace cairn::view3d {
class SceneLegendWidget;
class VtkViewWidget;
}  // namespace cairn::view3d
namespace cairn::widgets {
class GridEditorWidget;
class TeamMapView;
}  // namespace cairn::widgets

namespace cairn::console {

class Session3dPanel;

class MapTabs : public QObject {
  Q_OBJECT
 public:
  /// Pages are children of `pageParent`. The GL widget is created only when
  /// VtkViewWidget::openGlUsable() says so (never on the offscreen platform).
  explicit MapTabs(QWidget *pageParent);

  QWidget *view3dPage() const { return view3dPage_; }
  QWidget *mapPage() const { return mapPage_; }
  QWidget *editorPage() const { return editorPage_; }
  /// Null when OpenGL is not usable; then view3dProblem() says why.
  view3d::VtkViewWidget *view3d() const { return view3d_; }
  QString view3dProblem() const { return view3dProblem_; }
  /// The legend beside the 3D view; null when OpenGL is not usable.
  view3d::SceneLegendWidget *legend3d() const { return legend3d_; }
  /// The 3D tab's recorded-session chooser and time slider; null when OpenGL is not usable.
  Session3dPanel *session3d() const { return session3d_; }
  widgets::TeamMapView *teamMap() const { return teamMap_; }
  widgets::GridEditorWidget *editor() const { return editor_; }

  /// The world shown under the team (MAPINFO .xml or map_server .yaml); false + why.
  bool loadWorld(const QString &path, QString *error = nullptr);
  const QString &worldPath() const { return worldPath_; }
  /// resources/maps/office.xml from the source tree or the installed data, or empty.
  static QString defaultWorldPath();

  void onReport(const DecodedReport &report);
  void onLaserScan(const LaserScan &scan);
  /// A depth cloud (camera frame): placed by the robot's latest pose and its depth_camera
  /// mount (the wizard's, else 0.3 m above the robot's origin, looking ahead) and drawn in
  /// the 3D view as points in the robot's colour. SLAM planes come with the snapshots.
  void onDepthCloud(const DepthCloud &cloud);
  void showSlamSnapshot(const slam::SlamSnapshot &snapshot);
  void setSelectedRobot(int robot);
  /// A robot's tour as the console sent it, drawn as its waypoints.
  void setWaypoints(int robot, const QList<widgets::Waypoint> &tour);
  /// A robot's draft tour (the Waypoints tab's, not sent yet), drawn dashed on the Map tab.
  void setDraft(int robot, const QList<widgets::Waypoint> &draft);
  /// How many of the robot's tour waypoints it reached (greyed on the Map tab).
  void setWaypointsReached(int robot, int reached);
  /// The world the team is drawn on (empty before one is loaded).
  const maps::OccupancyGrid &world() const { return world_; }
  /// Whether the world is the team's own (a scenario's, or one the operator opened), so
  /// tours are checked on it; the built-in office shown before either is only a backdrop.
  bool worldIsTeams() const { return worldIsTeams_; }
  /// The Map tab's line under the toolbar: why a placed waypoint was refused, or a hint.
  void showTourMessage(const QString &text, bool ok);
  QString tourMessage() const;
  /// The wizard's description of a robot for the 3D view: its sensors' mount poses (drawn
  /// as frames; the first laser is the mount its scans are placed by) and its model file.
  void setRobotDefinition(const RobotDefinition &robot);
  /// The team's online occupancy grid (the runtime's TeamGrid read out), drawn over the
  /// world, with its frontiers (cells of that grid); "Save online grid…" writes the latest
  /// as MAPINFO XML or map_server YAML.
  /// The online grid as it is now into the Map Editor, for hand corrections and planning;
  /// false (and problem()) when there is none yet.
  bool editOnlineGrid();
  void setOnlineGrid(const maps::OccupancyGrid &grid, const std::vector<maps::FrontierRegion> &frontiers = {});
  /// Frame timer: the Map tab repaints if something changed (the 3D view has its own timer).
  void redraw();
  /// Where the robot's odometry frame starts in the world (a simulated robot's start pose);
  /// dead reckoning is drawn as origin ⊕ odometry. Without one it is taken as the world frame.
  void setOdometryOrigin(int robot, const Eigen::Vector3d &origin);
  /// Where the team is drawn for robot: the latest SLAM estimate moved on by the dead
  /// reckoning since that snapshot arrived (snapshots lag the reports), else dead reckoning.
  std::optional<Eigen::Vector3d> latestPose(int robot) const;

 signals:
  /// A click on a robot in the 3D or 2D map.
  void robotPicked(int robot);
  /// The editor's "Send to robot": the path's corner points as a tour for `robot`.
  void pathSendRequested(int robot, const QList<cairn::widgets::Waypoint> &tour);
  /// The Map tab's tour tool (map frame, metres): place, move or delete a draft waypoint of
  /// the selected robot. The window checks it and hands the draft back with setDraft.
  void draftWaypointPlaced(int robot, QPointF world);
  void draftWaypointMoved(int robot, int index, QPointF world);
  void draftWaypointDeleted(int robot, int index);
  void problem(const QString &message);
  /// The editor has a new document to show (Edit online grid).
  void editorRequested();

 private:
  void build3dPage(QWidget *parent);
  void refreshLegend3d();
  void buildMapPage(QWidget *parent);
  void exportScreenshot();
  void exportMesh();
  static QString tourHint(int robot);

  QWidget *view3dPage_ = nullptr;
  QWidget *mapPage_ = nullptr;
  QWidget *editorPage_ = nullptr;
  view3d::VtkViewWidget *view3d_ = nullptr;
  Session3dPanel *session3d_ = nullptr;
  QString view3dProblem_;
  QAction *follow_ = nullptr;
  view3d::SceneLegendWidget *legend3d_ = nullptr;  ///< beside the 3D view
  widgets::TeamMapView *teamMap_ = nullptr;
  widgets::GridEditorWidget *editor_ = nullptr;
  QLabel *mapStatus_ = nullptr;
  QLabel *onlineGridStatus_ = nullptr;
  QAction *tourTool_ = nullptr;
  QLabel *tourLine_ = nullptr;    ///< the tour tool's hint, or why a waypoint was refused
  QLabel *cursorLine_ = nullptr;  ///< the mouse position in the map frame
  QString worldPath_;
  maps::OccupancyGrid world_;
  bool worldIsTeams_ = false;
  QHash<int, Eigen::Vector3d> odometryOrigin_;
  QHash<int, Eigen::Vector3d> deadReckoning_;  ///< in the world: origin ⊕ the robot's report
  QHash<int, Eigen::Vector3d> slamPose_;
  QHash<int, Eigen::Vector3d> deadReckoningAtSnapshot_;  ///< deadReckoning_ when slamPose_ came
  QHash<int, Eigen::Matrix<double, 6, 1>> depthMounts_;  ///< x, y, z, roll, pitch, yaw of a wizard robot's depth camera
  int selected_ = -1;
};

}  // namespace cairn::console
