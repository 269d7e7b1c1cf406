#include "widgets/maps/map_canvas.h"

#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace cairn::widgets {

namespace {
constexpr double kMinScale = 0.05;  // pixels per metre: a 20 km site fits
constexpr double kMaxScale = 4000;  // a 1 cm cell is 40 px
}  // namespace

MapCanvas::MapCanvas(QWidget *parent) : QWidget(parent) {
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMinimumSize(200, 150);
}

QPointF MapCanvas::worldToWidget(QPointF w) const {
  return {width() / 2.0 + (w.x() - centre_.x()) * scale_, height() / 2.0 - (w.y() - centre_.y()) * scale_};
}

QPointF MapCanvas::widgetToWorld(QPointF p) const {
  return {centre_.x() + (p.x() - width() / 2.0) / scale_, centre_.y() - (p.y() - height() / 2.0) / scale_};
}

void MapCanvas::setView(QPointF centreWorld, double pixelsPerMetre) {
  centre_ = centreWorld;
  scale_ = std::clamp(pixelsPerMetre, kMinScale, kMaxScale);
  update();
  emit viewChanged();
}

void MapCanvas::fitRect(const QRectF &world) {
  if (world.width() <= 0 || world.height() <= 0) return;
  const double s = std::min((width() - 20) / world.width(), (height() - 20) / world.height());
  setView(world.center(), s > 0 ? s : 1.0);
}

void MapCanvas::zoomAt(QPointF widgetPosition, double factor) {
  const QPointF before = widgetToWorld(widgetPosition);
  scale_ = std::clamp(scale_ * factor, kMinScale, kMaxScale);
  const QPointF after = widgetToWorld(widgetPosition);
  centre_ += before - after;  // the point under the cursor stays put
  update();
  emit viewChanged();
}

void MapCanvas::panPixels(QPointF delta) {
  centre_ += QPointF(-delta.x() / scale_, delta.y() / scale_);
  update();
  emit viewChanged();
}

void MapCanvas::wheelEvent(QWheelEvent *event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps != 0) zoomAt(event->position(), std::pow(1.25, steps));
  event->accept();
}

void MapCanvas::resizeEvent(QResizeEvent *event) {
  QWidget::resizeEvent(event);
  emit viewChanged();
}

QImage MapCanvas::gridImage(const maps::OccupancyGrid &grid, QColor free, QColor occupied, QColor unknown) {
  QImage image(grid.cols(), grid.rows(), QImage::Format_ARGB32_Premultiplied);
  if (image.isNull()) return image;
  const QRgb f = free.rgba(), o = occupied.rgba(), u = unknown.rgba();
  auto premultiplied = [](QRgb c) { return qPremultiply(c); };
  const QRgb pf = premultiplied(f), po = premultiplied(o), pu = premultiplied(u);
  for (int row = 0; row < grid.rows(); ++row) {
    auto *line = reinterpret_cast<QRgb *>(image.scanLine(grid.rows() - 1 - row));
    const maps::CellState *cells = grid.cells().data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(grid.cols());
    for (int col = 0; col < grid.cols(); ++col)
      line[col] = cells[col] == maps::CellState::Free ? pf : cells[col] == maps::CellState::Occupied ? po : pu;
  }
  return image;
}

QRectF MapCanvas::gridRect(const maps::OccupancyGrid &grid) {
  return {grid.origin().x, grid.origin().y, grid.cols() * grid.cellWidth(), grid.rows() * grid.cellHeight()};
}

QRectF MapCanvas::visibleWorld() const {
  const QPointF a = widgetToWorld(QPointF(0, height())), b = widgetToWorld(QPointF(width(), 0));
  return QRectF(a, b).normalized();
}

void MapCanvas::drawWorldImage(QPainter &painter, const QImage &image, const QRectF &world, double opacity,
                               const QRectF &clip) const {
  if (image.isNull() || world.width() <= 0 || world.height() <= 0 || opacity <= 0) return;
  // Widget rectangle of the whole image, then only its visible part and the matching source.
  const QRectF target(worldToWidget(QPointF(world.left(), world.bottom())), worldToWidget(QPointF(world.right(), world.top())));
  const QRectF visible = target.normalized().intersected(clip.isEmpty() ? QRectF(rect()) : clip.intersected(QRectF(rect())));
  if (visible.isEmpty()) return;
  const double sx = image.width() / target.width(), sy = image.height() / target.height();
  QRectF source((visible.left() - target.left()) * sx, (visible.top() - target.top()) * sy, visible.width() * sx,
                visible.height() * sy);
  // Whole source pixels, and the target grown to match, so cells do not shimmer when panning.
  const QRect whole = source.toAlignedRect().intersected(image.rect());
  const QRectF wholeTarget(target.left() + whole.left() / sx, target.top() + whole.top() / sy, whole.width() / sx,
                           whole.height() / sy);
  painter.save();
  painter.setOpacity(opacity);
  painter.setRenderHint(QPainter::SmoothPixmapTransform, false);
  painter.drawImage(wholeTarget, image, QRectF(whole));
  painter.restore();
}

}  // namespace cairn::widgets
