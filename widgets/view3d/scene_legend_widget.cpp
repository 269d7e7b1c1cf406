#include "widgets/view3d/scene_legend_widget.h"

#include <QColor>
#include <QLabel>
#include <QStringList>
#include <QVBoxLayout>

namespace cairn::view3d {

namespace {
QString swatch(const LegendEntry &e) {
  const QColor c = QColor::fromRgbF(float(e.colour.r), float(e.colour.g), float(e.colour.b));
  // A square for surfaces and clouds, a dash for lines (ellipses, trajectories).
  const QString glyph = e.symbol == LegendSymbol::Line ? QStringLiteral("━━") : QStringLiteral("■");
  return QStringLiteral("<span style=\"color:%1;\">%2</span>").arg(c.name(), glyph);
}
}  // namespace

SceneLegendWidget::SceneLegendWidget(QWidget *parent) : QWidget(parent) {
  setObjectName(QStringLiteral("view3dLegend"));
  // The scene's own dark background, so each swatch reads as its colour does in the view
  // (white landmarks, pale floor).
  setAttribute(Qt::WA_StyledBackground, true);
  setStyleSheet(QStringLiteral("#view3dLegend { background: #1c1e24; } #view3dLegend QLabel { color: #e4e4e0; }"));
  text_ = new QLabel(this);
  text_->setTextFormat(Qt::RichText);
  text_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  text_->setWordWrap(true);
  auto *layout = new QVBoxLayout(this);
  layout->setContentsMargins(6, 4, 6, 4);
  layout->addWidget(text_);
  layout->addStretch(1);
  setMinimumWidth(fontMetrics().horizontalAdvance(QStringLiteral("■ SLAM wall (line feature)")) + 16);
}

void SceneLegendWidget::showEntries(const std::vector<LegendEntry> &entries) {
  if (entries == shown_) return;
  shown_ = entries;
  QStringList rows;
  rows << tr("<b>Legend</b>");
  for (const LegendEntry &e : entries)
    rows << swatch(e) + QStringLiteral("&nbsp;") + QString::fromStdString(e.label).toHtmlEscaped();
  if (entries.empty()) rows << tr("<i>nothing drawn yet</i>");
  text_->setText(rows.join(QStringLiteral("<br>")));
}

QStringList SceneLegendWidget::labels() const {
  QStringList out;
  for (const LegendEntry &e : shown_) out << QString::fromStdString(e.label);
  return out;
}

}  // namespace cairn::view3d
