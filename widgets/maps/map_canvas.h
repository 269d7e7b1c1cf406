#pragma once
// MapCanvas: the common base of the 2D map views (the console's Map tab and the grid
// editor): a world frame in metres (x right, y up) shown at some pixels per metre around a
// centre; the wheel zooms about the cursor; images are drawn clipped to what is visible,
// so a 4000 × 4000 plan costs only the visible part at any zoom.
// Thread affinity: the GUI thread.

#include "maps/occupancy_grid.h"

#include <QColor>
#include <QImage>
#include <QPointF>
#include <QRectF>
#include <QWidget>

namespace cairn::widgets {

class MapCanvas : public QWidget {
  Q_OBJECT
 public:
  explicit MapCanvas(QWidget *parent = nullptr);

  QPointF worldToWidget(QPointF world) const;
  QPointF widgetToWorld(QPointF widget) const;
  double pixelsPerMetre() const { return scale_; }
  QPointF viewCentre() const { return centre_; }
  void setView(QPointF centreWorld, double pixelsPerMetre);
  /// Shows the whole world rectangle (x, y = lower-left corner, metres) with a margin.
  void fitRect(const QRectF &world);
  void zoomAt(QPointF widgetPosition, double factor);
  void panPixels(QPointF delta);

  /// One pixel per cell, top image row = the grid's highest row; free/occupied/unknown in
  /// the given colours (alpha allowed).
  static QImage gridImage(const maps::OccupancyGrid &grid, QColor free, QColor occupied, QColor unknown);
  /// The grid's cells in world coordinates (x, y = lower-left corner).
  static QRectF gridRect(const maps::OccupancyGrid &grid);

 signals:
  void viewChanged();

 protected:
  void wheelEvent(QWheelEvent *event) override;
  void resizeEvent(QResizeEvent *event) override;
  /// Draws `image` (top row at the rectangle's top, i.e. its highest y) over the world
  /// rectangle, only its visible part (within `clip` if given), without smoothing (cells stay crisp).
  void drawWorldImage(QPainter &painter, const QImage &image, const QRectF &world, double opacity = 1.0,
                      const QRectF &clip = QRectF()) const;
  /// The world rectangle the widget shows.
  QRectF visibleWorld() const;

 private:
  QPointF centre_{0, 0};
  double scale_ = 40.0;  ///< pixels per metre
};

}  // namespace cairn::widgets
