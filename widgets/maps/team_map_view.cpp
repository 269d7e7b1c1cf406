#include "widgets/maps/team_map_view.h"

#include <Eigen/Eigenvalues>

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <cmath>
#include <numbers>
#include <utility>

namespace cairn::widgets {

namespace {
constexpr double kRobotRadiusM = 0.25;
constexpr double kEllipseSigma = 2.0;  // as the 3D view
constexpr int kClickSlopPx = 4;

/// Text readable on the light free cells and the dark walls alike: a light halo (the text's
/// outline stroked 3 px wide) under the glyphs in `fill`.
void drawHaloText(QPainter &painter, QPointF baseline, const QString &text, const QColor &fill) {
  QPainterPath path;
  path.addText(baseline, painter.font(), text);
  painter.save();
  painter.setRenderHint(QPainter::Antialiasing, true);
  painter.strokePath(path, QPen(QColor(255, 255, 255, 230), 3.0, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  painter.fillPath(path, fill);
  painter.restore();
}
}  // namespace

TeamMapView::TeamMapView(QWidget *parent) : MapCanvas(parent) { setObjectName(QStringLiteral("teamMapView")); }

void TeamMapView::setGrid(const maps::OccupancyGrid &grid) {
  grid_ = grid;
  gridImage_ = gridImage(grid_, QColor(250, 250, 247), QColor(40, 40, 46), QColor(196, 198, 204));
  fitted_ = false;
  markDirty();
}

void TeamMapView::setOnlineGrid(const maps::OccupancyGrid &grid) {
  onlineGrid_ = grid;
  onlineGridImage_ = gridImage(onlineGrid_, QColor(150, 215, 160, 150), QColor(20, 40, 140, 235), QColor(0, 0, 0, 0));
  markDirty();
}

void TeamMapView::setOnlineGridShown(bool shown) {
  onlineGridShown_ = shown;
  markDirty();
}

void TeamMapView::setRobotColours(std::function<QColor(int)> colourOf) {
  colourOf_ = std::move(colourOf);
  markDirty();
}

QColor TeamMapView::colourOf(int robot) const {
  if (colourOf_) return colourOf_(robot);
  return QColor::fromHsv((robot * 67) % 360, 200, 220);
}

void TeamMapView::setRobotPose(int robot, const Eigen::Vector3d &pose) {
  robots_[robot].deadReckoning = pose;
  markDirty();
}

void TeamMapView::setLaserScan(const LaserScan &scan, const Eigen::Vector3d &pose) {
  RobotView &r = robots_[scan.robot];
  r.scan.clear();
  r.scan.reserve(scan.ranges.size());
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double range = scan.ranges[i];
    if (!std::isfinite(range) || range <= 0.0 || range > 30.0) continue;  // NaN: no return
    const double a = scan.angleMin + static_cast<double>(i) * scan.angleStep;
    const double lx = range * std::cos(a), ly = range * std::sin(a);
    r.scan.emplace_back(pose.x() + c * lx - s * ly, pose.y() + s * lx + c * ly);
  }
  markDirty();
}

void TeamMapView::showSnapshot(const slam::SlamSnapshot &snapshot) {
  for (auto &[id, r] : robots_) r.slamPose.reset();
  for (const auto &robot : snapshot.robots) {
    RobotView &r = robots_[robot.id];
    r.slamPose = robot.pose;
    r.covariance = robot.covariance;
  }
  lines_ = snapshot.lines;
  points_ = snapshot.points;
  markDirty();
}

void TeamMapView::setWaypoints(int robot, const QList<QPointF> &waypoints) {
  robots_[robot].waypoints = waypoints;
  markDirty();
}

void TeamMapView::setWaypointsReached(int robot, int reached) {
  RobotView &r = robots_[robot];
  if (r.reached == reached) return;
  r.reached = reached;
  markDirty();
}

void TeamMapView::setDraft(int robot, const QList<QPointF> &draft) {
  robots_[robot].draft = draft;
  markDirty();
}

QList<QPointF> TeamMapView::draft(int robot) const {
  const auto it = robots_.find(robot);
  return it == robots_.end() ? QList<QPointF>{} : it->second.draft;
}

void TeamMapView::setTourEditing(bool on) {
  tourEditing_ = on;
  movingWaypoint_ = -1;
  setMouseTracking(true);  // the coordinates readout follows the mouse either way
  setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor);
  markDirty();
}

int TeamMapView::draftWaypointAt(QPointF position) const {
  const auto it = robots_.find(selected_);
  if (it == robots_.end()) return -1;
  int best = -1;
  double bestDistance = 9.0;  // px: the mark's size and a little
  for (int i = 0; i < it->second.draft.size(); ++i) {
    const QPointF d = worldToWidget(it->second.draft[i]) - position;
    const double distance = std::hypot(d.x(), d.y());
    if (distance <= bestDistance) {
      bestDistance = distance;
      best = i;
    }
  }
  return best;
}

void TeamMapView::setPath(int robot, const QList<QPointF> &path) {
  robots_[robot].path = path;
  markDirty();
}

void TeamMapView::setSelectedRobot(int robot) {
  if (robot == selected_) return;
  selected_ = robot;
  markDirty();
}

bool TeamMapView::refresh() {
  if (!fitted_ && isVisible() && width() > 0) fitAll();
  if (!dirty_) return false;
  dirty_ = false;
  update();
  return true;
}

void TeamMapView::fitAll() {
  QRectF world = grid_.empty() ? QRectF() : gridRect(grid_);
  if (world.isEmpty())
    for (const auto &[id, r] : robots_)
      if (const auto p = drawnPose(id)) world = world.united(QRectF(p->x() - 4, p->y() - 4, 8, 8));
  if (world.isEmpty()) world = QRectF(-5, -5, 10, 10);
  fitRect(world);
  fitted_ = true;
}

std::optional<Eigen::Vector3d> TeamMapView::drawnPose(int robot) const {
  const auto it = robots_.find(robot);
  if (it == robots_.end()) return std::nullopt;
  return it->second.slamPose ? it->second.slamPose : it->second.deadReckoning;
}

std::vector<QPointF> TeamMapView::scanPoints(int robot) const {
  const auto it = robots_.find(robot);
  return it == robots_.end() ? std::vector<QPointF>{} : it->second.scan;
}

int TeamMapView::robotAt(QPointF position) const {
  const double radius = std::max(8.0, kRobotRadiusM * pixelsPerMetre());
  int best = -1;
  double bestDistance = radius;
  for (const auto &[id, r] : robots_) {
    const auto p = drawnPose(id);
    if (!p) continue;
    const QPointF d = worldToWidget(QPointF(p->x(), p->y())) - position;
    const double distance = std::hypot(d.x(), d.y());
    if (distance <= bestDistance) {
      bestDistance = distance;
      best = id;
    }
  }
  return best;
}

void TeamMapView::paintEvent(QPaintEvent *) {
  ++paints_;
  QPainter painter(this);
  painter.fillRect(rect(), QColor(30, 32, 36));
  drawWorldImage(painter, gridImage_, gridRect(grid_));
  if (onlineGridShown_ && !onlineGrid_.empty()) drawWorldImage(painter, onlineGridImage_, gridRect(onlineGrid_));
  painter.setRenderHint(QPainter::Antialiasing, true);
  const double s = pixelsPerMetre();

  // SLAM features: walls as thick lines, points as small crosses.
  QPen linePen(QColor(230, 120, 20), std::max(2.0, 0.06 * s));
  linePen.setCapStyle(Qt::RoundCap);
  painter.setPen(linePen);
  for (const auto &line : lines_)
    painter.drawLine(worldToWidget(QPointF(line.segment.a.x(), line.segment.a.y())),
                     worldToWidget(QPointF(line.segment.b.x(), line.segment.b.y())));
  painter.setPen(QPen(QColor(230, 120, 20), 1.5));
  for (const auto &point : points_) {
    const QPointF p = worldToWidget(QPointF(point.position.x(), point.position.y()));
    painter.drawLine(p + QPointF(-4, -4), p + QPointF(4, 4));
    painter.drawLine(p + QPointF(-4, 4), p + QPointF(4, -4));
  }

  for (const auto &[id, r] : robots_) {
    const QColor colour = colourOf(id);
    // Scan points.
    painter.setPen(Qt::NoPen);
    QColor scanColour = colour;
    scanColour.setAlpha(200);
    painter.setBrush(scanColour);
    const double dot = std::clamp(0.04 * s, 1.5, 4.0);
    for (const QPointF &w : r.scan) painter.drawEllipse(worldToWidget(w), dot, dot);
    // Planned path and waypoints.
    if (r.path.size() > 1) {
      QPen pathPen(colour, 2.0, Qt::DashLine);
      painter.setPen(pathPen);
      painter.setBrush(Qt::NoBrush);
      QPolygonF poly;
      for (const QPointF &w : r.path) poly << worldToWidget(w);
      painter.drawPolyline(poly);
    }
    drawTour(painter, r, colour, false);
    drawTour(painter, r, colour, true);
    const auto pose = drawnPose(id);
    if (!pose) continue;
    const QPointF centre = worldToWidget(QPointF(pose->x(), pose->y()));
    // Covariance ellipse of (x, y) at kEllipseSigma standard deviations.
    if (r.slamPose) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(r.covariance.topLeftCorner<2, 2>());
      if (eig.info() == Eigen::Success && eig.eigenvalues().minCoeff() >= 0) {
        const double a = kEllipseSigma * std::sqrt(eig.eigenvalues()(1)) * s;
        const double b = kEllipseSigma * std::sqrt(eig.eigenvalues()(0)) * s;
        const Eigen::Vector2d major = eig.eigenvectors().col(1);
        painter.save();
        painter.translate(centre);
        painter.rotate(-std::atan2(major.y(), major.x()) * 180.0 / std::numbers::pi);  // y up in the world, down on screen
        QColor fill = colour;
        fill.setAlpha(50);
        painter.setBrush(fill);
        painter.setPen(QPen(colour, 1.2));
        painter.drawEllipse(QPointF(0, 0), std::max(a, 1.0), std::max(b, 1.0));
        painter.restore();
      }
    }
    // The robot: a disc with a heading tick, larger than life when zoomed out.
    const double radius = std::max(7.0, kRobotRadiusM * s);
    painter.setPen(QPen(id == selected_ ? QColor(255, 255, 255) : colour.darker(180), id == selected_ ? 3.0 : 1.5));
    painter.setBrush(colour);
    painter.drawEllipse(centre, radius, radius);
    const QPointF tip = centre + QPointF(std::cos(pose->z()), -std::sin(pose->z())) * radius * 1.6;
    painter.setPen(QPen(QColor(20, 20, 20), 2.0));
    painter.drawLine(centre, tip);
    // The label in the robot's colour, darkened until it reads on the light grid, with a halo.
    QFont f = painter.font();
    f.setBold(true);
    painter.setFont(f);
    QColor text = colour;
    for (int i = 0; i < 8 && text.lightnessF() > 0.35; ++i) text = text.darker(130);
    drawHaloText(painter, QPointF(centre.x() + radius + 3, centre.y() - radius - 2), QString::number(id), text);
  }

  // Scale bar, bottom left.
  // The longest of 1, 2, 5 × 10^k metres that fits in 120 px.
  const double decade = std::pow(10.0, std::floor(std::log10(120.0 / s)));
  const double barMetres = decade * (5 * decade * s <= 120 ? 5 : 2 * decade * s <= 120 ? 2 : 1);
  const double bar = barMetres * s;
  const QPointF b0(12, height() - 14);
  painter.setPen(QPen(QColor(255, 255, 255, 230), 5, Qt::SolidLine, Qt::FlatCap));  // halo, as the labels
  painter.drawLine(b0, b0 + QPointF(bar, 0));
  painter.setPen(QPen(QColor(20, 20, 24), 2, Qt::SolidLine, Qt::FlatCap));
  painter.drawLine(b0, b0 + QPointF(bar, 0));
  drawHaloText(painter, QPointF(b0.x(), b0.y() - 5),
               barMetres >= 1 ? QStringLiteral("%1 m").arg(barMetres) : QStringLiteral("%1 cm").arg(barMetres * 100),
               QColor(20, 20, 24));
}

void TeamMapView::drawTour(QPainter &painter, const RobotView &r, const QColor &colour, bool draft) const {
  const QList<QPointF> &tour = draft ? r.draft : r.waypoints;
  if (tour.isEmpty()) return;
  QPolygonF poly;
  for (int i = 0; i < tour.size(); ++i)
    poly << worldToWidget(draft && i == movingWaypoint_ && &r == &robots_.at(selected_) ? movingTo_ : tour[i]);
  painter.save();
  QPen line(draft ? colour : colour.darker(130), draft ? 1.8 : 2.2, draft ? Qt::DashLine : Qt::SolidLine);
  painter.setPen(line);
  painter.setBrush(Qt::NoBrush);
  // A draft starts where the robot is drawn, so its first leg shows too.
  QPolygonF legs = poly;
  if (draft)
    if (const auto pose = r.slamPose ? r.slamPose : r.deadReckoning) legs.prepend(worldToWidget(QPointF(pose->x(), pose->y())));
  painter.drawPolyline(legs);
  QFont f = painter.font();
  f.setPointSizeF(std::max(7.0, f.pointSizeF() - 1));
  f.setBold(true);
  painter.setFont(f);
  QColor text = colour;
  for (int i = 0; i < 8 && text.lightnessF() > 0.35; ++i) text = text.darker(130);
  for (int i = 0; i < poly.size(); ++i) {
    const bool reached = !draft && i < r.reached;
    const QColor mark = reached ? QColor(150, 150, 150) : colour;
    painter.setPen(QPen(mark.darker(170), 1.5));
    painter.setBrush(draft ? QBrush(QColor(255, 255, 255, 220)) : QBrush(mark));
    if (draft)
      painter.drawEllipse(poly[i], 6.0, 6.0);
    else
      painter.drawRect(QRectF(poly[i] - QPointF(5, 5), QSizeF(10, 10)));
    drawHaloText(painter, poly[i] + QPointF(7, -7), QString::number(i + 1), reached ? QColor(110, 110, 110) : text);
  }
  painter.restore();
}

void TeamMapView::mousePressEvent(QMouseEvent *event) {
  pressAt_ = lastAt_ = event->position();
  dragging_ = false;
  movingWaypoint_ = tourEditing_ && event->button() == Qt::LeftButton ? draftWaypointAt(event->position()) : -1;
  if (movingWaypoint_ >= 0) movingTo_ = robots_[selected_].draft[movingWaypoint_];
}

void TeamMapView::mouseMoveEvent(QMouseEvent *event) {
  emit cursorMoved(widgetToWorld(event->position()));
  if (!(event->buttons() & (Qt::LeftButton | Qt::MiddleButton | Qt::RightButton))) return;
  if (!dragging_ && (event->position() - pressAt_).manhattanLength() > kClickSlopPx) dragging_ = true;
  if (!dragging_) return;
  if (movingWaypoint_ >= 0) {  // the mark follows; the owner decides on release
    movingTo_ = widgetToWorld(event->position());
    update();
    return;
  }
  fitted_ = true;
  panPixels(event->position() - lastAt_);
  lastAt_ = event->position();
}

void TeamMapView::mouseReleaseEvent(QMouseEvent *event) {
  const QPointF at = event->position();
  if (movingWaypoint_ >= 0) {
    const int index = std::exchange(movingWaypoint_, -1);
    if (dragging_) emit draftWaypointMoved(selected_, index, widgetToWorld(at));
    update();
  } else if (!dragging_ && event->button() == Qt::LeftButton) {
    const int robot = robotAt(at);
    if (robot >= 0) {
      setSelectedRobot(robot);
      refresh();
      emit robotPicked(robot);
    } else if (tourEditing_ && selected_ >= 0) {
      emit draftWaypointPlaced(selected_, widgetToWorld(at));
    }
  } else if (!dragging_ && event->button() == Qt::RightButton && tourEditing_) {
    if (const int index = draftWaypointAt(at); index >= 0) emit draftWaypointDeleted(selected_, index);
  }
  dragging_ = false;
}

void TeamMapView::wheelEvent(QWheelEvent *event) {
  fitted_ = true;  // the user chose a view: keep it
  MapCanvas::wheelEvent(event);
}

void TeamMapView::mouseDoubleClickEvent(QMouseEvent *) { fitAll(); }

}  // namespace cairn::widgets
