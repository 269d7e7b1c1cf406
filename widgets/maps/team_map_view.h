#pragma once
// The console's "Map" tab: a 2D top view of the world's occupancy grid with the live team
// over it — each robot's pose (dead reckoning, or the SLAM estimate with its covariance
// ellipse), its latest laser scan, the SLAM line and point features, waypoints and planned
// paths. Setters only store; refresh() (the window's frame timer) repaints when something
// changed, so a burst of packets costs one repaint.
// Mouse: left drag pans, the wheel zooms, a click on a robot emits robotPicked,
// a double click fits the map. With tour editing on (setTourEditing), a click elsewhere
// places a waypoint of the selected robot's draft, dragging one of its waypoints moves it
// and a right click deletes it: the view only emits these, the owner checks and keeps the
// draft and hands it back with setDraft. Each robot's sent tour is drawn solid in its colour
// with the waypoints it has reached greyed; a draft dashed, with hollow numbered marks.
// Thread affinity: the GUI thread.

#include "widgets/maps/map_canvas.h"

#include "slam/slam_snapshot.h"
#include "maps/occupancy_grid.h"
#include "maps/online_grid.h"
#include "protocol/laser_scan_assembler.h"

#include <Eigen/Core>

#include <QColor>
#include <QList>
#include <QLineF>
#include <QPixmap>
#include <QPointF>
#include <QSet>
#include <QStringList>

#include <functional>
#include <map>
#include <optional>
#include <vector>

namespace cairn::widgets {

/// What the Map tab draws, each shown or hidden on its own (the layer panel), and named in
/// the legend while shown.
enum class MapLayer { WorldMap, OnlineGrid, Frontiers, Scans, Lines, Points, Ellipses, Tours, Legend };
inline constexpr MapLayer kMapLayers[] = {MapLayer::WorldMap, MapLayer::OnlineGrid, MapLayer::Frontiers,
                                          MapLayer::Scans,    MapLayer::Lines,      MapLayer::Points,
                                          MapLayer::Ellipses, MapLayer::Tours,      MapLayer::Legend};

class TeamMapView : public MapCanvas {
  Q_OBJECT
 public:
  explicit TeamMapView(QWidget *parent = nullptr);

  void setGrid(const maps::OccupancyGrid &grid);
  const maps::OccupancyGrid &grid() const { return grid_; }
  /// The team's online occupancy grid (runtime/team_grid.h), drawn over the world's grid:
  /// occupied dark blue, free pale green, unknown left clear (the floor plan shows through).
  void setOnlineGrid(const maps::OccupancyGrid &grid);
  void setOnlineGridShown(bool shown) { setLayerVisible(MapLayer::OnlineGrid, shown); }
  /// The online grid's frontiers (cells of the grid given to setOnlineGrid last): where seen
  /// free space meets the unseen, the goals of exploration. Each region's cells are drawn
  /// magenta, its goal cell (FrontierRegion::nearestCell) ringed.
  void setFrontiers(const std::vector<maps::FrontierRegion> &frontiers);
  std::size_t frontierCount() const { return frontierGoals_.size(); }
  bool onlineGridShown() const { return layerVisible(MapLayer::OnlineGrid); }
  void setLayerVisible(MapLayer layer, bool visible);
  bool layerVisible(MapLayer layer) const { return !hidden_.contains(layer); }
  /// The layer's name in the layer panel ("Laser scans", …).
  static QString layerName(MapLayer layer);
  /// The legend's rows as drawn now: one per shown layer's symbol ("SLAM wall (line feature)", …).
  QStringList legendEntries() const;
  const maps::OccupancyGrid &onlineGrid() const { return onlineGrid_; }
  /// Robot colours (the 3D view's palette, so a robot looks the same in both).
  void setRobotColours(std::function<QColor(int)> colourOf);

  /// The robot's own estimate (x, y, θ).
  void setRobotPose(int robot, const Eigen::Vector3d &pose);
  /// The scan replaces the robot's previous one; drawn as points from the pose at the scan.
  void setLaserScan(const LaserScan &scan, const Eigen::Vector3d &poseAtScan);
  /// SLAM poses (with covariance) take precedence over dead reckoning for the robots in it.
  void showSnapshot(const slam::SlamSnapshot &snapshot);
  /// The tour the robot was sent (world frame) and how many of its waypoints it reached.
  void setWaypoints(int robot, const QList<QPointF> &waypoints);
  void setWaypointsReached(int robot, int reached);
  /// The tour being drafted for the robot, not sent yet (empty: none).
  void setDraft(int robot, const QList<QPointF> &draft);
  QList<QPointF> draft(int robot) const;
  /// Clicks place, move and delete the selected robot's draft waypoints.
  void setTourEditing(bool on);
  bool tourEditing() const { return tourEditing_; }
  /// The selected robot's draft waypoint drawn at a widget position, or −1.
  int draftWaypointAt(QPointF widgetPosition) const;
  void setPath(int robot, const QList<QPointF> &path);
  void setSelectedRobot(int robot);
  int selectedRobot() const { return selected_; }

  /// Repaints if anything changed since the last call; true when it did.
  bool refresh();
  /// Shows the grid (or, without one, everything drawn) whole.
  void fitAll();
  /// The robot drawn at a widget position, or −1.
  int robotAt(QPointF widgetPosition) const;
  /// Where a robot is drawn (SLAM pose if any, else dead reckoning).
  std::optional<Eigen::Vector3d> drawnPose(int robot) const;
  long paints() const { return paints_; }
  /// World points of the robot's latest scan as drawn.
  std::vector<QPointF> scanPoints(int robot) const;

 signals:
  void robotPicked(int robot);
  /// Tour editing: a click at `world` (metres, map frame) for the selected robot's draft.
  void draftWaypointPlaced(int robot, QPointF world);
  void draftWaypointMoved(int robot, int index, QPointF world);
  void draftWaypointDeleted(int robot, int index);
  /// Where the mouse is over the map (metres, map frame), for the coordinates readout.
  void cursorMoved(QPointF world);

 protected:
  void paintEvent(QPaintEvent *event) override;
  void mousePressEvent(QMouseEvent *event) override;
  void mouseMoveEvent(QMouseEvent *event) override;
  void mouseReleaseEvent(QMouseEvent *event) override;
  void mouseDoubleClickEvent(QMouseEvent *event) override;
  void wheelEvent(QWheelEvent *event) override;

 private:
  maps::OccupancyGrid onlineGrid_;
  QImage onlineGridImage_;
  QImage frontierImage_;                ///< one pixel per online-grid cell, clear but on frontiers
  std::vector<QPointF> frontierGoals_;  ///< world points
  QSet<MapLayer> hidden_;
  struct RobotView {
    std::optional<Eigen::Vector3d> deadReckoning;
    std::optional<Eigen::Vector3d> slamPose;
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    std::vector<QPointF> scan;  ///< world points of the latest scan
    QList<QPointF> waypoints;
    int reached = 0;
    QList<QPointF> draft;
    QList<QPointF> path;
  };
  void drawTour(QPainter &painter, const RobotView &r, const QColor &colour, bool draft) const;
  void drawLegend(QPainter &painter) const;
  QColor colourOf(int robot) const;
  void markDirty() { dirty_ = true; }
  /// The world map and the online grid drawn at the current view, kept until either or the
  /// view changes: a paint then blits one pixmap instead of scaling two images.
  const QPixmap &background();
  /// `line` cut to the widget's rectangle grown by a margin; false when none of it is inside
  /// (a feature kilometres away must not cost a kilometre of antialiased stroke).
  bool clipToView(QLineF &line) const;
  bool inView(QPointF widgetPoint, double margin = 20.0) const;

  maps::OccupancyGrid grid_;
  QImage gridImage_;
  QPixmap background_;
  bool backgroundStale_ = true;
  std::function<QColor(int)> colourOf_;
  std::map<int, RobotView> robots_;
  std::vector<slam::SlamSnapshot::Line> lines_;
  std::vector<slam::SlamSnapshot::Point> points_;
  int selected_ = -1;
  bool dirty_ = true;
  bool fitted_ = false;
  long paints_ = 0;
  QPointF pressAt_, lastAt_;
  bool dragging_ = false;
  bool tourEditing_ = false;
  int movingWaypoint_ = -1;  ///< draft waypoint being dragged
  QPointF movingTo_;         ///< its position while dragged (world)
};

}  // namespace cairn::widgets
