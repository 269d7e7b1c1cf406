#include "widgets/time_plot_widget.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QPen>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cairn::widgets {

TimePlotWidget::TimePlotWidget(QWidget *parent) : QWidget(parent) {
  setObjectName(QStringLiteral("timePlot"));
  setAttribute(Qt::WA_OpaquePaintEvent);
  setToolTip(tr("Wheel: zoom time · Ctrl+wheel: zoom values · double-click: reset"));
}

QColor TimePlotWidget::colorFor(int index) {
  static const QColor colors[] = {QColor(0x1f, 0x77, 0xb4), QColor(0xd6, 0x27, 0x28), QColor(0x2c, 0xa0, 0x2c),
                                  QColor(0xff, 0x7f, 0x0e), QColor(0x94, 0x67, 0xbd), QColor(0x8c, 0x56, 0x4b),
                                  QColor(0xe3, 0x77, 0xc2), QColor(0x17, 0xbe, 0xcf)};
  return colors[static_cast<std::size_t>(index) % std::size(colors)];
}

double TimePlotWidget::niceStep(double range, int target) {
  if (!(range > 0) || target < 1) return 1;
  const double raw = range / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  const double nice = f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10;
  return nice * magnitude;
}

void TimePlotWidget::setSeries(QList<PlotSeries> series) {
  series_ = std::move(series);
  fitValues();
  update();
}

void TimePlotWidget::setTimeSpan(double seconds) {
  seconds = std::clamp(seconds, 1.0, 3600.0);
  defaultSpan_ = seconds;
  if (span_ == seconds) return;
  span_ = seconds;
  fitValues();
  update();
}

void TimePlotWidget::setValueZoom(double zoom) {
  valueZoom_ = std::clamp(zoom, 0.05, 1000.0);
  fitValues();
  update();
}

void TimePlotWidget::resetZoom() {
  valueZoom_ = 1;
  if (span_ != defaultSpan_) {
    span_ = defaultSpan_;
    emit timeSpanChanged(span_);
  }
  fitValues();
  update();
}

QPair<double, double> TimePlotWidget::valueRange(const QString &unit) const {
  if (panes_.empty()) return {0.0, 1.0};
  for (const Pane &pane : panes_)
    if (pane.unit == unit) return {pane.yMin, pane.yMax};
  return {panes_.front().yMin, panes_.front().yMax};
}

QStringList TimePlotWidget::paneUnits() const {
  QStringList units;
  for (const Pane &pane : panes_) units << pane.unit;
  return units;
}

void TimePlotWidget::fitValues() {
  // One pane per unit, in the order the units first appear.
  panes_.clear();
  for (int i = 0; i < series_.size(); ++i) {
    auto pane = std::find_if(panes_.begin(), panes_.end(), [&](const Pane &p) { return p.unit == series_[i].unit; });
    if (pane == panes_.end()) pane = panes_.insert(panes_.end(), Pane{series_[i].unit, {}, 0, 1});
    pane->series << i;
  }
  for (Pane &pane : panes_) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i : pane.series)
      for (const QPointF &p : series_[i].points)
        if (p.x() >= -span_ && std::isfinite(p.y())) {
          lo = std::min(lo, p.y());
          hi = std::max(hi, p.y());
        }
    if (!std::isfinite(lo)) {
      lo = 0;
      hi = 1;
    }
    if (hi - lo < 1e-9) {  // a flat line: give it room around its value
      const double pad = std::max(std::abs(lo) * 0.1, 0.05);
      lo -= pad;
      hi += pad;
    }
    const double margin = (hi - lo) * 0.06;
    lo -= margin;
    hi += margin;
    const double mid = (lo + hi) / 2, half = (hi - lo) / 2 / valueZoom_;
    pane.yMin = mid - half;
    pane.yMax = mid + half;
  }
}

void TimePlotWidget::paintEvent(QPaintEvent *) {
  QPainter p(this);
  p.fillRect(rect(), palette().base());
  const QFontMetrics fm = fontMetrics();
  const int left = fm.horizontalAdvance(QStringLiteral("-00000.00")) + 8;
  const int bottom = fm.height() + 8;
  const QRectF all(left, 6, std::max(10, width() - left - 10), std::max(10, height() - bottom - 6));
  if (panes_.empty()) {
    p.setPen(QPen(palette().text().color(), 1));
    p.drawRect(all);
    p.setPen(palette().mid().color());
    p.drawText(all, Qt::AlignCenter, tr("tick values in the list to plot them"));
    return;
  }
  const double gap = 8;
  const double paneHeight = (all.height() - gap * double(panes_.size() - 1)) / double(panes_.size());
  for (std::size_t i = 0; i < panes_.size(); ++i) {
    const QRectF plot(all.left(), all.top() + double(i) * (paneHeight + gap), all.width(), std::max(10.0, paneHeight));
    paintPane(p, panes_[i], plot, i + 1 == panes_.size());
  }
}

void TimePlotWidget::paintPane(QPainter &p, const Pane &pane, const QRectF &plot, bool timeLabels) const {
  const QFontMetrics fm = fontMetrics();
  const int left = int(plot.left());
  const double yMin = pane.yMin, yMax = pane.yMax;
  // Grid and labels.
  const QColor gridColor = palette().mid().color();
  const double yStep = niceStep(yMax - yMin, std::max(2, int(plot.height() / (fm.height() * 2.5))));
  const int yDecimals = std::max(0, int(-std::floor(std::log10(yStep))));
  auto yPixel = [&](double v) { return plot.bottom() - (v - yMin) / (yMax - yMin) * plot.height(); };
  auto xPixel = [&](double t) { return plot.right() + t / span_ * plot.width(); };
  for (double v = std::ceil(yMin / yStep) * yStep; v <= yMax + 1e-12; v += yStep) {
    const double y = yPixel(v);
    p.setPen(QPen(gridColor, 0, Qt::DotLine));
    p.drawLine(QPointF(plot.left(), y), QPointF(plot.right(), y));
    p.setPen(palette().text().color());
    const double shown = std::abs(v) < yStep * 1e-6 ? 0.0 : v;
    p.drawText(QRectF(0, y - fm.height() / 2.0, left - 4, fm.height()), Qt::AlignRight | Qt::AlignVCenter,
               QString::number(shown, 'f', std::min(yDecimals, 6)));
  }
  const double tStep = niceStep(span_, std::max(2, int(plot.width() / (fm.horizontalAdvance(QStringLiteral("-000 s")) * 2))));
  for (double t = 0; t >= -span_ - 1e-9; t -= tStep) {
    const double x = xPixel(t);
    p.setPen(QPen(gridColor, 0, Qt::DotLine));
    p.drawLine(QPointF(x, plot.top()), QPointF(x, plot.bottom()));
    if (!timeLabels) continue;
    p.setPen(palette().text().color());
    const QString label = t == 0 ? tr("now") : tr("%1 s").arg(t, 0, 'g', 4);
    p.drawText(QRectF(x - 40, plot.bottom() + 2, 80, fm.height() + 4), Qt::AlignHCenter | Qt::AlignTop, label);
  }
  p.setPen(QPen(palette().text().color(), 1));
  p.drawRect(plot);

  // Series, clipped to the pane.
  p.save();
  p.setClipRect(plot.adjusted(1, 1, -1, -1));
  p.setRenderHint(QPainter::Antialiasing, true);
  for (int i : pane.series) {
    const PlotSeries &s = series_[i];
    if (s.dots) {
      p.setPen(Qt::NoPen);
      p.setBrush(s.color);
      for (const QPointF &pt : s.points)
        if (pt.x() >= -span_ * 1.02 && std::isfinite(pt.y())) p.drawEllipse(QPointF(xPixel(pt.x()), yPixel(pt.y())), 2.2, 2.2);
      p.setBrush(Qt::NoBrush);
      continue;
    }
    QPainterPath path;
    bool pen = false;
    for (const QPointF &pt : s.points) {
      if (pt.x() < -span_ * 1.02 || !std::isfinite(pt.y())) {
        pen = false;  // a gap (no echo, no value) breaks the line
        continue;
      }
      const QPointF px(xPixel(pt.x()), yPixel(pt.y()));
      if (pen)
        path.lineTo(px);
      else
        path.moveTo(px);
      pen = true;
    }
    p.setPen(QPen(s.color, 1.6));
    p.drawPath(path);
  }
  p.restore();

  // The pane's unit in its top right corner, the legend with the newest values top left.
  const QString unit = pane.unit.isEmpty() ? tr("(no unit)") : pane.unit;
  const QRect unitBox(int(plot.right()) - fm.horizontalAdvance(unit) - 10, int(plot.top()) + 3, fm.horizontalAdvance(unit) + 6,
                      fm.height());
  QColor back = palette().base().color();
  back.setAlpha(210);
  p.fillRect(unitBox, back);
  QFont bold = p.font();
  bold.setBold(true);
  p.save();
  p.setFont(bold);
  p.setPen(palette().text().color());
  p.drawText(unitBox, Qt::AlignCenter, unit);
  p.restore();
  int y = int(plot.top()) + 4;
  for (int i : pane.series) {
    const PlotSeries &s = series_[i];
    QString text = s.name;
    if (!s.points.empty() && std::isfinite(s.points.back().y()))
      text += QStringLiteral(" = %1").arg(s.points.back().y(), 0, 'g', 5);
    if (!s.unit.isEmpty()) text += QLatin1Char(' ') + s.unit;
    const QRect box(int(plot.left()) + 6, y, fm.horizontalAdvance(text) + 22, fm.height() + 2);
    p.fillRect(box, back);
    if (s.dots) {
      p.setPen(Qt::NoPen);
      p.setBrush(s.color);
      p.drawEllipse(QPointF(box.left() + 9, box.center().y()), 3, 3);
      p.setBrush(Qt::NoBrush);
    } else {
      p.fillRect(QRect(box.left() + 3, box.center().y() - 1, 12, 3), s.color);
    }
    p.setPen(palette().text().color());
    p.drawText(box.adjusted(18, 0, 0, 0), Qt::AlignVCenter | Qt::AlignLeft, text);
    y += fm.height() + 3;
  }
}

void TimePlotWidget::wheelEvent(QWheelEvent *event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps == 0) return;
  const double factor = std::pow(1.25, steps);
  if (event->modifiers() & Qt::ControlModifier) {
    setValueZoom(valueZoom_ * factor);
  } else {
    span_ = std::clamp(span_ / factor, 1.0, 3600.0);
    fitValues();
    update();
    emit timeSpanChanged(span_);
  }
  event->accept();
}

void TimePlotWidget::mouseDoubleClickEvent(QMouseEvent *event) {
  resetZoom();
  event->accept();
}

}  // namespace cairn::widgets
