#include "widgets/maps/team_map_view.h"

#include "common/segment_clip.h"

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
// The colours the view draws with, shared by the layers and their legend symbols.
const QColor kWorldFree(250, 250, 247), kWorldWall(40, 40, 46), kWorldUnknown(196, 198, 204);
const QColor kGridFree(150, 215, 160, 150), kGridOccupied(20, 40, 140, 235);
const QColor kFrontier(225, 30, 200, 235);  // magenta: apart from the orange walls and the grid's blue and green
const QColor kFeature(230, 120, 20);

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

TeamMapView::TeamMapView(QWidget *parent) : MapCanvas(parent) {
  setObjectName(QStringLiteral("teamMapView"));
  connect(this, &MapCanvas::viewChanged, this, [this] { backgroundStale_ = true; });
}

const QPixmap &TeamMapView::background() {
  const qreal dpr = devicePixelRatioF();
  if (!backgroundStale_ && background_.size() == size() * dpr) return background_;
  background_ = QPixmap(size() * dpr);
  background_.setDevicePixelRatio(dpr);
  background_.fill(QColor(30, 32, 36));
  QPainter painter(&background_);
  if (layerVisible(MapLayer::WorldMap)) drawWorldImage(painter, gridImage_, gridRect(grid_));
  if (layerVisible(MapLayer::OnlineGrid) && !onlineGrid_.empty())
    drawWorldImage(painter, onlineGridImage_, gridRect(onlineGrid_));
  if (layerVisible(MapLayer::Frontiers) && !frontierImage_.isNull() && !onlineGrid_.empty())
    drawWorldImage(painter, frontierImage_, gridRect(onlineGrid_));
  backgroundStale_ = false;
  return background_;
}

bool TeamMapView::inView(QPointF p, double margin) const {
  return p.x() >= -margin && p.y() >= -margin && p.x() <= width() + margin && p.y() <= height() + margin;
}

bool TeamMapView::clipToView(QLineF &line) const {
  // Against the widget grown by a margin, so round caps and pen width stay whole.
  constexpr double margin = 20.0;
  double t0 = 0.0, t1 = 1.0;
  if (!clipSegmentToBox(line.x1(), line.y1(), line.dx(), line.dy(), -margin, -margin, width() + margin, height() + margin, t0,
                        t1))
    return false;
  line = QLineF(line.pointAt(t0), line.pointAt(t1));
  return true;
}

void TeamMapView::setGrid(const maps::OccupancyGrid &grid) {
  grid_ = grid;
  gridImage_ = gridImage(grid_, kWorldFree, kWorldWall, kWorldUnknown);
  fitted_ = false;
  backgroundStale_ = true;
  markDirty();
}

void TeamMapView::setOnlineGrid(const maps::OccupancyGrid &grid) {
  onlineGrid_ = grid;
  onlineGridImage_ = gridImage(onlineGrid_, kGridFree, kGridOccupied, QColor(0, 0, 0, 0));
  if (frontierImage_.size() != onlineGridImage_.size()) {  // the frontiers were of another grid
    frontierImage_ = QImage();
    frontierGoals_.clear();
  }
  backgroundStale_ = true;
  markDirty();
}

void TeamMapView::setFrontiers(const std::vector<maps::FrontierRegion> &frontiers) {
  frontierGoals_.clear();
  frontierImage_ = QImage();
  if (onlineGrid_.empty()) return;
  frontierImage_ = QImage(onlineGrid_.cols(), onlineGrid_.rows(), QImage::Format_ARGB32_Premultiplied);
  frontierImage_.fill(Qt::transparent);
  const QRgb colour = qPremultiply(kFrontier.rgba());
  const int rows = onlineGrid_.rows();
  auto paint = [&](maps::CellIndex c) {
    if (onlineGrid_.contains(c))
      reinterpret_cast<QRgb *>(frontierImage_.scanLine(rows - 1 - c.row))[c.col] = colour;  // as gridImage: row 0 at the bottom
  };
  for (const maps::FrontierRegion &region : frontiers) {
    for (const maps::CellIndex &c : region.cells) paint(c);
    const maps::WorldPoint goal = onlineGrid_.cellCentre(region.nearestCell);
    frontierGoals_.emplace_back(goal.x, goal.y);
  }
  backgroundStale_ = true;
  markDirty();
}

void TeamMapView::setLayerVisible(MapLayer layer, bool visible) {
  if (visible == layerVisible(layer)) return;
  if (visible)
    hidden_.remove(layer);
  else
    hidden_.insert(layer);
  backgroundStale_ = true;
  markDirty();
}

QString TeamMapView::layerName(MapLayer layer) {
  switch (layer) {
    case MapLayer::WorldMap: return tr("World map");
    case MapLayer::OnlineGrid: return tr("Online grid");
    case MapLayer::Frontiers: return tr("Frontiers");
    case MapLayer::Scans: return tr("Laser scans");
    case MapLayer::Lines: return tr("SLAM walls (lines)");
    case MapLayer::Points: return tr("SLAM landmarks (points)");
    case MapLayer::Ellipses: return tr("Pose uncertainty");
    case MapLayer::Tours: return tr("Tours");
    case MapLayer::Legend: return tr("Legend");
  }
  return {};
}

namespace {
// The legend's symbols: each draws itself in a 22 × 12 px box.
enum class Symbol {
  Robot,
  ScanDots,
  Wall,
  Landmark,
  Ellipse,
  SentTour,
  DraftTour,
  GridOccupied,
  GridFree,
  Frontier,
  WorldWall,
  WorldFree,
  WorldUnknown
};
struct LegendRow {
  Symbol symbol;
  MapLayer layer;
  const char *text;
};
constexpr LegendRow kLegend[] = {
    {Symbol::Robot, MapLayer::Legend,
     QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "robot: its ID, heading tick; white ring = selected")},
    {Symbol::ScanDots, MapLayer::Scans, QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "latest laser scan, robot's colour")},
    {Symbol::Wall, MapLayer::Lines, QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "SLAM wall (line feature)")},
    {Symbol::Landmark, MapLayer::Points, QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "SLAM landmark (point feature)")},
    {Symbol::Ellipse, MapLayer::Ellipses, QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "SLAM pose uncertainty (2σ)")},
    {Symbol::SentTour, MapLayer::Tours, QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "tour sent (grey = reached)")},
    {Symbol::DraftTour, MapLayer::Tours, QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "tour draft, not sent")},
    {Symbol::GridOccupied, MapLayer::OnlineGrid, QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "online grid: seen occupied")},
    {Symbol::GridFree, MapLayer::OnlineGrid, QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "online grid: seen free")},
    {Symbol::Frontier, MapLayer::Frontiers,
     QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "frontier: seen free beside unseen; ring = its goal")},
    {Symbol::WorldWall, MapLayer::WorldMap, QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "world map: wall")},
    {Symbol::WorldFree, MapLayer::WorldMap, QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "world map: free")},
    {Symbol::WorldUnknown, MapLayer::WorldMap, QT_TRANSLATE_NOOP("cairn::widgets::TeamMapView", "world map: unknown")},
};
}  // namespace

QStringList TeamMapView::legendEntries() const {
  QStringList rows;
  for (const LegendRow &row : kLegend)
    if (layerVisible(row.layer)) rows << tr(row.text);
  return rows;
}

void TeamMapView::drawLegend(QPainter &painter) const {
  QList<const LegendRow *> rows;
  for (const LegendRow &row : kLegend)
    if (layerVisible(row.layer)) rows << &row;
  if (rows.isEmpty()) return;
  painter.save();
  QFont f = painter.font();
  f.setPointSizeF(std::max(7.0, f.pointSizeF() - 1));
  f.setBold(false);  // the robot labels before it are bold
  painter.setFont(f);
  const QFontMetrics fm(f);
  const int rowHeight = std::max(16, fm.height() + 2);
  int textWidth = 0;
  for (const LegendRow *row : rows) textWidth = std::max(textWidth, fm.horizontalAdvance(tr(row->text)));
  const QRectF box(width() - textWidth - 50.0, 8.0, textWidth + 42.0, rows.size() * rowHeight + 8.0);
  painter.setPen(QPen(QColor(0, 0, 0, 90), 1));
  painter.setBrush(QColor(255, 255, 255, 225));
  painter.drawRoundedRect(box, 4, 4);
  const QColor sample = colourOf(selected_ >= 0 ? selected_ : 1);
  for (int i = 0; i < rows.size(); ++i) {
    const QRectF icon(box.left() + 6, box.top() + 4 + i * rowHeight + (rowHeight - 12) / 2.0, 22, 12);
    const QPointF c = icon.center();
    painter.setPen(Qt::NoPen);
    painter.setBrush(Qt::NoBrush);
    switch (rows[i]->symbol) {
      case Symbol::Robot:
        painter.setPen(QPen(QColor(255, 255, 255), 2));
        painter.setBrush(sample);
        painter.drawEllipse(c, 5.5, 5.5);
        painter.setPen(QPen(QColor(20, 20, 20), 1.5));
        painter.drawLine(c, c + QPointF(9, 0));
        break;
      case Symbol::ScanDots:
        painter.setBrush(sample);
        for (int k = 0; k < 4; ++k) painter.drawEllipse(QPointF(icon.left() + 3 + 5 * k, c.y() + (k % 2 ? 2 : -2)), 1.6, 1.6);
        break;
      case Symbol::Wall:
        painter.setPen(QPen(kFeature, 3, Qt::SolidLine, Qt::RoundCap));
        painter.drawLine(icon.left() + 2, c.y(), icon.right() - 2, c.y());
        break;
      case Symbol::Landmark:
        painter.setPen(QPen(kFeature, 1.5));
        painter.drawLine(c + QPointF(-4, -4), c + QPointF(4, 4));
        painter.drawLine(c + QPointF(-4, 4), c + QPointF(4, -4));
        break;
      case Symbol::Ellipse: {
        QColor fill = sample;
        fill.setAlpha(50);
        painter.setBrush(fill);
        painter.setPen(QPen(sample, 1.2));
        painter.drawEllipse(c, 10, 5);
        break;
      }
      case Symbol::SentTour:
        painter.setPen(QPen(sample.darker(130), 2));
        painter.drawLine(icon.left(), c.y(), icon.right(), c.y());
        painter.setBrush(QColor(150, 150, 150));
        painter.drawRect(QRectF(icon.left(), c.y() - 4, 8, 8));
        painter.setBrush(sample);
        painter.drawRect(QRectF(icon.right() - 8, c.y() - 4, 8, 8));
        break;
      case Symbol::DraftTour:
        painter.setPen(QPen(sample, 1.5, Qt::DashLine));
        painter.drawLine(icon.left(), c.y(), icon.right(), c.y());
        painter.setPen(QPen(sample.darker(170), 1.5));
        painter.setBrush(QColor(255, 255, 255));
        painter.drawEllipse(QPointF(icon.right() - 4, c.y()), 4.5, 4.5);
        break;
      case Symbol::GridOccupied: painter.fillRect(icon, kGridOccupied); break;
      case Symbol::GridFree: painter.fillRect(icon, kGridFree); break;
      case Symbol::Frontier:
        painter.fillRect(QRectF(icon.left(), c.y() - 2, 12, 4), kFrontier);
        painter.setPen(QPen(kFrontier.darker(150), 1.5));
        painter.drawEllipse(QPointF(icon.right() - 4, c.y()), 4, 4);
        break;
      case Symbol::WorldWall: painter.fillRect(icon, kWorldWall); break;
      case Symbol::WorldFree:
        painter.setPen(QPen(QColor(0, 0, 0, 60), 1));
        painter.setBrush(kWorldFree);
        painter.drawRect(icon);
        break;
      case Symbol::WorldUnknown: painter.fillRect(icon, kWorldUnknown); break;
    }
    painter.setPen(QColor(20, 20, 24));
    painter.drawText(QPointF(icon.right() + 8, icon.top() + 6 + fm.ascent() / 2.0 - 1), tr(rows[i]->text));
  }
  painter.restore();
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
  painter.drawPixmap(0, 0, background());
  painter.setRenderHint(QPainter::Antialiasing, true);
  const double s = pixelsPerMetre();

  // SLAM features: walls as thick lines, points as small crosses.
  QPen linePen(kFeature, std::max(2.0, 0.06 * s));
  linePen.setCapStyle(Qt::RoundCap);
  painter.setPen(linePen);
  if (layerVisible(MapLayer::Lines))
    for (const auto &line : lines_) {
      QLineF shown(worldToWidget(QPointF(line.segment.a.x(), line.segment.a.y())),
                   worldToWidget(QPointF(line.segment.b.x(), line.segment.b.y())));
      if (clipToView(shown)) painter.drawLine(shown);
    }
  painter.setPen(QPen(kFeature, 1.5));
  if (layerVisible(MapLayer::Points))
    for (const auto &point : points_) {
      const QPointF p = worldToWidget(QPointF(point.position.x(), point.position.y()));
      if (!inView(p)) continue;
      painter.drawLine(p + QPointF(-4, -4), p + QPointF(4, 4));
      painter.drawLine(p + QPointF(-4, 4), p + QPointF(4, -4));
    }

  if (layerVisible(MapLayer::Frontiers)) {  // the cells are in the background; the goals here
    painter.setPen(QPen(kFrontier.darker(150), 2.0));
    painter.setBrush(Qt::NoBrush);
    const double ring = std::max(5.0, 0.15 * s);
    for (const QPointF &goal : frontierGoals_)
      if (const QPointF p = worldToWidget(goal); inView(p, ring)) painter.drawEllipse(p, ring, ring);
  }

  for (const auto &[id, r] : robots_) {
    const QColor colour = colourOf(id);
    // Scan points.
    painter.setPen(Qt::NoPen);
    QColor scanColour = colour;
    scanColour.setAlpha(200);
    painter.setBrush(scanColour);
    const double dot = std::clamp(0.04 * s, 1.5, 4.0);
    if (layerVisible(MapLayer::Scans))
      for (const QPointF &w : r.scan)
        if (const QPointF p = worldToWidget(w); inView(p)) painter.drawEllipse(p, dot, dot);
    // Planned path and waypoints.
    if (r.path.size() > 1) {
      QPen pathPen(colour, 2.0, Qt::DashLine);
      painter.setPen(pathPen);
      painter.setBrush(Qt::NoBrush);
      for (int i = 1; i < r.path.size(); ++i)
        if (QLineF leg(worldToWidget(r.path[i - 1]), worldToWidget(r.path[i])); clipToView(leg)) painter.drawLine(leg);
    }
    if (layerVisible(MapLayer::Tours)) {
      drawTour(painter, r, colour, false);
      drawTour(painter, r, colour, true);
    }
    const auto pose = drawnPose(id);
    if (!pose) continue;
    const QPointF centre = worldToWidget(QPointF(pose->x(), pose->y()));
    // Covariance ellipse of (x, y) at kEllipseSigma standard deviations.
    if (r.slamPose && layerVisible(MapLayer::Ellipses)) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(r.covariance.topLeftCorner<2, 2>());
      const double a = eig.info() == Eigen::Success ? kEllipseSigma * std::sqrt(std::max(0.0, eig.eigenvalues()(1))) * s : 0.0;
      const double b = eig.info() == Eigen::Success ? kEllipseSigma * std::sqrt(std::max(0.0, eig.eigenvalues()(0))) * s : 0.0;
      // An ellipse larger than the view says nothing it can show (and costs a huge stroke).
      const double diagonal = std::hypot(width(), height());
      if (eig.info() == Eigen::Success && eig.eigenvalues().minCoeff() >= 0 && std::isfinite(a) && a < 2.0 * diagonal &&
          inView(centre, a)) {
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
    if (!inView(centre, 2.0 * radius + 40.0)) continue;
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
  if (layerVisible(MapLayer::Legend)) drawLegend(painter);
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
  for (int i = 1; i < legs.size(); ++i)
    if (QLineF leg(legs[i - 1], legs[i]); clipToView(leg)) painter.drawLine(leg);
  QFont f = painter.font();
  f.setPointSizeF(std::max(7.0, f.pointSizeF() - 1));
  f.setBold(true);
  painter.setFont(f);
  QColor text = colour;
  for (int i = 0; i < 8 && text.lightnessF() > 0.35; ++i) text = text.darker(130);
  for (int i = 0; i < poly.size(); ++i) {
    if (!inView(poly[i])) continue;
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
