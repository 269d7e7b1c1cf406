#include "widgets/sensor_data_widget.h"

#include <QCheckBox>
#include <QDateTime>
#include <QFont>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <limits>

namespace cairn::widgets {

namespace {
constexpr std::size_t kMaxSamples = 20000;
const QString kEchoField = QStringLiteral("echo");
const QString kRangeField = QStringLiteral("range");

QString elementKey(const QString &base, std::size_t i) { return QStringLiteral("%1[%2]").arg(base).arg(i); }

QString valueWithEnum(const FieldSpec *spec, double v) {
  if (!spec) return QString::number(v);
  QString text = QString::fromStdString(formatValue(*spec, v));
  if (!spec->enumNames.empty()) {
    const std::string name = spec->enumName(static_cast<int64_t>(v));
    if (!name.empty()) text += QStringLiteral(" (%1)").arg(QString::fromStdString(name));
  }
  return text;
}
}  // namespace

SensorDataWidget::SensorDataWidget(QWidget *parent) : QWidget(parent) {
  robotLabel_ = new QLabel(this);
  robotLabel_->setObjectName(QStringLiteral("sensorRobot"));
  QFont bold = robotLabel_->font();
  bold.setBold(true);
  robotLabel_->setFont(bold);

  tree_ = new QTreeWidget(this);
  tree_->setObjectName(QStringLiteral("sensorValues"));
  tree_->setColumnCount(ColumnCount);
  tree_->setHeaderLabels({tr("Report / field (tick to plot)"), tr("Value"), tr("Unit")});
  tree_->setUniformRowHeights(true);
  tree_->setAlternatingRowColors(true);
  tree_->header()->setSectionResizeMode(FieldColumn, QHeaderView::Interactive);
  tree_->header()->setStretchLastSection(false);
  tree_->header()->setSectionResizeMode(ValueColumn, QHeaderView::Stretch);
  const int digit = fontMetrics().horizontalAdvance(QLatin1Char('0'));
  tree_->setColumnWidth(FieldColumn, digit * 32);
  tree_->setColumnWidth(UnitColumn, digit * 8);

  plot_ = new TimePlotWidget(this);
  pause_ = new QCheckBox(tr("Pause"), this);
  pause_->setObjectName(QStringLiteral("plotPause"));
  span_ = new QSpinBox(this);
  span_->setObjectName(QStringLiteral("plotSpan"));
  span_->setRange(1, int(kHistorySeconds));
  span_->setPrefix(tr("last "));
  span_->setSuffix(tr(" s"));
  span_->setValue(30);
  resetZoom_ = new QPushButton(tr("Reset zoom"), this);
  clearPlot_ = new QPushButton(tr("Untick all"), this);
  auto *controls = new QHBoxLayout;
  controls->addWidget(span_);
  controls->addWidget(pause_);
  controls->addWidget(resetZoom_);
  controls->addWidget(clearPlot_);
  controls->addStretch(1);
  controls->addWidget(new QLabel(tr("wheel: time zoom · Ctrl+wheel: value zoom"), this));

  auto *plotSide = new QWidget(this);
  auto *plotLayout = new QVBoxLayout(plotSide);
  plotLayout->setContentsMargins(0, 0, 0, 0);
  plotLayout->addLayout(controls);
  plotLayout->addWidget(plot_, 1);

  auto *splitter = new QSplitter(Qt::Horizontal, this);
  splitter->addWidget(tree_);
  splitter->addWidget(plotSide);
  splitter->setStretchFactor(0, 2);
  splitter->setStretchFactor(1, 3);
  splitter->setSizes({480, 720});

  auto *layout = new QVBoxLayout(this);
  layout->addWidget(robotLabel_);
  layout->addWidget(splitter, 1);

  connect(tree_, &QTreeWidget::itemChanged, this, [this](QTreeWidgetItem *item, int column) {
    if (rebuilding_ || column != FieldColumn) return;
    const QString key = item->data(FieldColumn, Qt::UserRole).toString();
    if (key.isEmpty() || !(item->flags() & Qt::ItemIsUserCheckable)) return;
    const bool on = item->checkState(FieldColumn) == Qt::Checked;
    if (on == plotted_.contains(key)) return;
    if (on)
      plotted_.insert(key);
    else
      plotted_.remove(key);
    dirty_ = true;
    updatePlot(pause_->isChecked() ? pausedAtMs_ : QDateTime::currentMSecsSinceEpoch());
  });
  connect(span_, &QSpinBox::valueChanged, this, [this](int s) {
    plot_->setTimeSpan(s);
    if (pause_->isChecked()) updatePlot(pausedAtMs_);
  });
  connect(plot_, &TimePlotWidget::timeSpanChanged, this, [this](double s) {
    const QSignalBlocker block(span_);
    span_->setValue(int(std::lround(s)));
    if (pause_->isChecked()) updatePlot(pausedAtMs_);  // a frozen plot still zooms out over what it holds
  });
  connect(pause_, &QCheckBox::toggled, this, [this](bool on) {
    if (on) pausedAtMs_ = QDateTime::currentMSecsSinceEpoch();
  });
  connect(resetZoom_, &QPushButton::clicked, plot_, &TimePlotWidget::resetZoom);
  connect(clearPlot_, &QPushButton::clicked, this, [this] {
    for (const QString &key : plotted_.values()) setPlotted(key, false);
  });
  plotted_ = {QStringLiteral("DeadReckoningData.v"), QStringLiteral("DeadReckoningData.w")};
  plot_->setTimeSpan(span_->value());
  setRobot(-1, nullptr);
}

void SensorDataWidget::setRobot(int robot, ProtocolLayoutPtr layout) {
  if (robot == robot_ && layout == layout_) return;
  robot_ = robot;
  layout_ = std::move(layout);
  robotLabel_->setText(robot >= 0 ? tr("Sensor data of robot %1").arg(robot) : tr("No robot selected"));
  rebuildTree();
  dirty_ = true;
}

void SensorDataWidget::setSpeedOfSound(double c) {
  if (c == speedOfSound_) return;
  speedOfSound_ = c;
  for (RobotData &d : data_)
    for (Latest &l : d.latest) l.shown = false;  // the ranges change with it
  dirty_ = true;
}

void SensorDataWidget::setTimeSpan(int seconds) { span_->setValue(seconds); }

bool SensorDataWidget::isEchoField(const FieldValue &field) {
  return field.repeated && field.spec && QString::fromStdString(field.name) == kEchoField && field.spec->unit == "us";
}

void SensorDataWidget::addReport(const DecodedReport &report) {
  if (!report.packetLayout || report.packetLayout->role != ModuleRole::Data) return;
  RobotData &d = data_[report.robot];
  Latest &latest = d.latest[report.packet.type];
  latest.report = report;
  latest.shown = false;
  const double t = report.receivedAtMs / 1000.0;
  const QString packet = QString::fromStdString(report.packetLayout->name) + QLatin1Char('.');
  auto append = [&](const QString &key, double v) {
    std::deque<Sample> &s = d.series[key];
    s.push_back({t, v});
    while (!s.empty() && (s.size() > kMaxSamples || s.front().t < t - kHistorySeconds)) s.pop_front();
  };
  for (const FieldValue &f : report.values.fields) {
    const QString base = packet + QString::fromStdString(f.name);
    if (!f.repeated)
      append(base, f.value());
    else if (f.values.size() <= std::size_t(kMaxPlottedElements))
      for (std::size_t i = 0; i < f.values.size(); ++i) append(elementKey(base, i), f.values[i]);
  }
  if (report.robot == robot_) dirty_ = true;
}

QTreeWidgetItem *SensorDataWidget::leaf(QTreeWidgetItem *parent, const QString &key, const QString &label, const QString &unit,
                                        bool plottable) {
  if (QTreeWidgetItem *item = items_.value(key)) return item;
  auto *item = new QTreeWidgetItem(parent);
  item->setText(FieldColumn, label);
  item->setText(UnitColumn, unit);
  item->setData(FieldColumn, Qt::UserRole, key);
  item->setTextAlignment(ValueColumn, Qt::AlignRight | Qt::AlignVCenter);
  if (plottable) {
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(FieldColumn, plotted_.contains(key) ? Qt::Checked : Qt::Unchecked);
  } else {
    item->setFlags(item->flags() & ~Qt::ItemIsUserCheckable);
  }
  items_.insert(key, item);
  return item;
}

void SensorDataWidget::rebuildTree() {
  rebuilding_ = true;
  tree_->clear();
  items_.clear();
  packets_.clear();
  if (layout_) {
    for (const PacketLayout &pl : layout_->packets()) {
      if (pl.kind != PacketKind::Report || pl.role != ModuleRole::Data) continue;
      const ModuleLayout *m = layout_->module(pl.module);
      auto *top = new QTreeWidgetItem(tree_);
      top->setText(FieldColumn, m ? QString::fromStdString(m->title) : QString::fromStdString(pl.name));
      top->setToolTip(FieldColumn,
                      QStringLiteral("%1, type 0x%2").arg(QString::fromStdString(pl.name)).arg(pl.type, 2, 16, QLatin1Char('0')));
      top->setText(ValueColumn, tr("no report yet"));
      top->setFirstColumnSpanned(false);
      top->setData(FieldColumn, Qt::UserRole + 1, int(pl.type));
      QFont f = top->font(FieldColumn);
      f.setBold(true);
      top->setFont(FieldColumn, f);
      packets_.insert(pl.type, top);
    }
  }
  rebuilding_ = false;
  for (Latest &l : data_[robot_].latest) l.shown = false;
}

void SensorDataWidget::updateValues(qint64 nowMs) {
  if (robot_ < 0) return;
  RobotData &d = data_[robot_];
  rebuilding_ = true;  // setText below must not look like a tick
  for (auto it = d.latest.begin(); it != d.latest.end(); ++it) {
    QTreeWidgetItem *top = packets_.value(it.key());
    if (!top) continue;
    const double age = (nowMs - it->report.receivedAtMs) / 1000.0;
    const QString ageText = age < 10 ? tr("%1 s ago").arg(std::max(0.0, age), 0, 'f', 1) : tr("%1 s ago").arg(age, 0, 'f', 0);
    if (top->text(ValueColumn) != ageText) top->setText(ValueColumn, ageText);
    if (it->shown) continue;
    it->shown = true;
    const DecodedReport &r = it->report;
    const QString packet = QString::fromStdString(r.packetLayout->name) + QLatin1Char('.');
    for (const FieldValue &f : r.values.fields) {
      const QString name = QString::fromStdString(f.name);
      const QString unit = f.spec ? QString::fromStdString(f.spec->unit) : QString();
      const QString base = packet + name;
      if (!f.repeated) {
        leaf(top, base, name, unit, true)->setText(ValueColumn, valueWithEnum(f.spec, f.value()));
        continue;
      }
      if (f.values.size() > std::size_t(kMaxPlottedElements)) {  // laser ranges: a summary line
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        std::size_t valid = 0;
        for (double v : f.values)
          if (std::isfinite(v) && v > 0) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            ++valid;
          }
        leaf(top, base, name, unit, false)
            ->setText(
                ValueColumn,
                valid ? tr("%1 values, %2 valid, %3 … %4").arg(f.values.size()).arg(valid).arg(lo, 0, 'f', 3).arg(hi, 0, 'f', 3)
                      : tr("%1 values, none valid").arg(f.values.size()));
        continue;
      }
      const bool echo = isEchoField(f);
      for (std::size_t i = 0; i < f.values.size(); ++i) {
        const double v = f.values[i];
        leaf(top, elementKey(base, i), QStringLiteral("%1[%2]").arg(name).arg(i), unit, true)
            ->setText(ValueColumn, valueWithEnum(f.spec, v));
        if (echo) {
          const QString text = v > 0 ? QString::number(v * 1e-6 * speedOfSound_ / 2.0, 'f', 3) : tr("no echo");
          leaf(top, elementKey(packet + kRangeField, i), QStringLiteral("range[%1] (echo × c/2)").arg(i), QStringLiteral("m"),
               true)
              ->setText(ValueColumn, text);
        }
      }
    }
  }
  rebuilding_ = false;
}

void SensorDataWidget::updatePlot(qint64 nowMs) {
  QList<PlotSeries> list;
  const RobotData &d = data_[robot_];
  const double now = nowMs / 1000.0;
  const double from = now - plot_->timeSpan() * 1.05;
  QStringList keys = plotted_.values();
  keys.sort();
  for (const QString &key : keys) {
    // A range is its echo time converted; "UltrasonicData.range[2]" reads "UltrasonicData.echo[2]".
    QString source = key;
    bool range = false;
    const qsizetype dot = key.indexOf(QLatin1Char('.'));
    if (dot > 0 && key.mid(dot + 1).startsWith(kRangeField + QLatin1Char('[')) && key.startsWith(QLatin1String("Ultrasonic"))) {
      source = key.left(dot + 1) + kEchoField + key.mid(dot + 1 + kRangeField.size());
      range = true;
    }
    PlotSeries s;
    s.name = key;
    // A series keeps its colour while others come and go.
    if (!colourOf_.contains(key)) colourOf_.insert(key, int(colourOf_.size()));
    s.color = TimePlotWidget::colorFor(colourOf_.value(key));
    if (const QTreeWidgetItem *item = items_.value(key)) s.unit = item->text(UnitColumn);
    // Angles are unwrapped, so a heading through 360 → 0 is a line and not a cliff.
    const double period = s.unit == QLatin1String("deg") ? 360.0 : s.unit == QLatin1String("rad") ? 2.0 * std::numbers::pi : 0.0;
    if (period > 0) s.name += tr(" (unwrapped)");
    const auto it = d.series.constFind(source);
    if (it != d.series.constEnd()) {
      const std::deque<Sample> &samples = *it;
      auto first = std::lower_bound(samples.begin(), samples.end(), from, [](const Sample &a, double t) { return a.t < t; });
      s.points.reserve(static_cast<std::size_t>(samples.end() - first));
      double turns = 0.0, previous = std::numeric_limits<double>::quiet_NaN();
      for (auto p = first; p != samples.end(); ++p) {
        double v = p->v;
        if (range) v = v > 0 ? v * 1e-6 * speedOfSound_ / 2.0 : std::numeric_limits<double>::quiet_NaN();
        if (period > 0 && std::isfinite(v)) {
          if (std::isfinite(previous)) turns -= std::round((v - previous) / period);
          previous = v;
          v += turns * period;
        }
        s.points.emplace_back(p->t - now, v);
      }
    }
    list.append(std::move(s));
  }
  plot_->setSeries(std::move(list));
}

void SensorDataWidget::refresh(qint64 nowMs) {
  if (robot_ < 0) return;
  updateValues(nowMs);
  if (!pause_->isChecked()) updatePlot(nowMs);
  dirty_ = false;
}

void SensorDataWidget::setPaused(bool paused) { pause_->setChecked(paused); }
bool SensorDataWidget::isPaused() const { return pause_->isChecked(); }

void SensorDataWidget::setPlotted(const QString &key, bool plotted) {
  if (plotted)
    plotted_.insert(key);
  else
    plotted_.remove(key);
  if (QTreeWidgetItem *item = items_.value(key)) {
    rebuilding_ = true;
    item->setCheckState(FieldColumn, plotted ? Qt::Checked : Qt::Unchecked);
    rebuilding_ = false;
  }
  dirty_ = true;
}

QStringList SensorDataWidget::plottedKeys() const {
  QStringList keys = plotted_.values();
  keys.sort();
  return keys;
}

QString SensorDataWidget::valueText(const QString &key) const {
  const QTreeWidgetItem *item = items_.value(key);
  return item ? item->text(ValueColumn) : QString();
}

std::size_t SensorDataWidget::historySize(const QString &key) const {
  const auto r = data_.constFind(robot_);
  if (r == data_.constEnd()) return 0;
  const auto s = r->series.constFind(key);
  return s == r->series.constEnd() ? 0 : s->size();
}

}  // namespace cairn::widgets
