#pragma once
// A small live plot drawn with QPainter: several series over the last N seconds, one pane
// per unit stacked over a shared time axis (degrees never flatten metres per second), each
// pane with its own value axis labelled with its unit, a grid, and a legend with the
// newest values. The owner hands in copies of the visible points on its redraw timer; the
// widget never sees packets. Wheel zooms time, Ctrl+wheel zooms the value axes,
// double-click resets the zoom.

#include <QColor>
#include <QList>
#include <QPointF>
#include <QString>
#include <QStringList>
#include <QWidget>

#include <vector>

namespace cairn::widgets {

struct PlotSeries {
  QString name;
  QString unit;
  QColor color;
  std::vector<QPointF> points;  ///< x: seconds relative to the right edge (≤ 0), y: value
  bool dots = false;            ///< one dot per point (sparse readings) instead of a line
};

class TimePlotWidget : public QWidget {
  Q_OBJECT
 public:
  explicit TimePlotWidget(QWidget *parent = nullptr);

  void setSeries(QList<PlotSeries> series);
  const QList<PlotSeries> &series() const { return series_; }
  /// Seconds shown, right edge = now.
  void setTimeSpan(double seconds);
  double timeSpan() const { return span_; }
  /// Value-axis zoom: 1 = fit the data, 2 = twice as close around the middle.
  void setValueZoom(double zoom);
  double valueZoom() const { return valueZoom_; }
  void resetZoom();
  /// The value range drawn last (after fitting and zoom) of the pane of `unit` (the first
  /// pane when no pane has that unit).
  QPair<double, double> valueRange(const QString &unit = QString()) const;
  /// The panes' units, top to bottom (one per distinct unit of the series).
  QStringList paneUnits() const;

  QSize sizeHint() const override { return {480, 260}; }
  QSize minimumSizeHint() const override { return {200, 120}; }

  static QColor colorFor(int index);
  /// Round steps (1, 2, 5 × 10^k) for about `target` grid lines over `range`.
  static double niceStep(double range, int target);

 signals:
  void timeSpanChanged(double seconds);

 protected:
  void paintEvent(QPaintEvent *event) override;
  void wheelEvent(QWheelEvent *event) override;
  void mouseDoubleClickEvent(QMouseEvent *event) override;

 private:
  void fitValues();

  struct Pane {
    QString unit;
    QList<int> series;  ///< indices into series_
    double yMin = 0, yMax = 1;
  };
  void paintPane(QPainter &p, const Pane &pane, const QRectF &plot, bool timeLabels) const;

  QList<PlotSeries> series_;
  std::vector<Pane> panes_;
  double span_ = 30;
  double defaultSpan_ = 30;
  double valueZoom_ = 1;
};

}  // namespace cairn::widgets
