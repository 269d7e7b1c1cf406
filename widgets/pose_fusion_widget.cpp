#include "widgets/pose_fusion_widget.h"

#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QSplitter>
#include <QTableWidget>
#include <QBoxLayout>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cairn::widgets {

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const QString kHeadingUnit = QStringLiteral("°");
const QString kOffsetUnit = QStringLiteral("° off fused");

double wrappedDegrees(double radians) { return std::remainder(radians, 2.0 * M_PI) * kDegPerRad; }

/// The fused heading at `time`, interpolated between the steps around it (unwrapped); NaN
/// outside the trace.
double fusedAt(const std::deque<fusion::HeadingTrace::Step> &steps, double time) {
  if (steps.empty() || time < steps.front().time || time > steps.back().time) return kNaN;
  const auto after = std::lower_bound(steps.begin(), steps.end(), time,
                                      [](const fusion::HeadingTrace::Step &s, double t) { return s.time < t; });
  if (after == steps.begin()) return after->fused;
  const auto before = std::prev(after);
  const double span = after->time - before->time;
  return span > 0 ? before->fused + (time - before->time) / span * (after->fused - before->fused) : after->fused;
}

/// Wrapped degrees with a gap where the heading crosses ±180°, so no line runs across the pane.
void appendWrapped(PlotSeries &series, double x, double radians) {
  const double y = wrappedDegrees(radians);
  if (!series.points.empty() && std::isfinite(series.points.back().y()) && std::fabs(y - series.points.back().y()) > 180.0)
    series.points.emplace_back(x, kNaN);
  series.points.emplace_back(x, y);
}

struct Quantity {
  const char *name;
  fusion::StateIndex index;
  double scale;  ///< state unit → shown unit
  const char *unit;
};

// One row per Row, in its order.
constexpr Quantity kQuantities[] = {
    {"left wheel scale k_L", fusion::kLeftScale, 100.0, "%"},    {"right wheel scale k_R", fusion::kRightScale, 100.0, "%"},
    {"wheel distance k_b", fusion::kBaseError, 100.0, "%"},      {"gyro scale k_g", fusion::kGyroScale, 100.0, "%"},
    {"gyro bias b_g", fusion::kGyroBias, kDegPerRad, "°/s"},     {"accelerometer scale k_a", fusion::kAccelScale, 100.0, "%"},
    {"accelerometer bias b_a", fusion::kAccelBias, 1.0, "m/s²"}, {"compass bias b_c", fusion::kCompassBias, kDegPerRad, "°"},
};
static_assert(std::size(kQuantities) == PoseFusionWidget::RowCount);

}  // namespace

PoseFusionWidget::PoseFusionWidget(QWidget *parent) : QWidget(parent) {
  headline_ = new QLabel(this);
  headline_->setWordWrap(true);
  plot_ = new TimePlotWidget(this);
  plot_->setTimeSpan(60);
  estimates_ = new QTableWidget(RowCount, ColumnCount, this);
  estimates_->setHorizontalHeaderLabels({tr("Sensor error"), tr("Estimate"), tr("± 2σ"), tr("Unit")});
  estimates_->verticalHeader()->hide();
  estimates_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  estimates_->setSelectionMode(QAbstractItemView::NoSelection);
  estimates_->horizontalHeader()->setSectionResizeMode(QuantityColumn, QHeaderView::Stretch);
  for (int row = 0; row < RowCount; ++row) {
    estimates_->setItem(row, QuantityColumn, new QTableWidgetItem(tr(kQuantities[row].name)));
    estimates_->setItem(row, UnitColumn, new QTableWidgetItem(QString::fromUtf8(kQuantities[row].unit)));
    for (int column : {EstimateColumn, TwoSigmaColumn}) {
      auto *item = new QTableWidgetItem(QStringLiteral("—"));
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      estimates_->setItem(row, column, item);
    }
  }
  estimates_->setToolTip(
      tr("What the filter has learnt about the robot's sensors (true = reading corrected by these); "
         "± 2σ from its covariance. Fed back into the dead reckoning after every update."));
  verdicts_ = new QLabel(this);
  verdicts_->setWordWrap(true);
  verdicts_->setTextInteractionFlags(Qt::TextSelectableByMouse);

  estimates_->verticalHeader()->setDefaultSectionSize(estimates_->fontMetrics().height() + 6);
  verdicts_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  // The estimates and the verdicts side by side: the plot keeps the height.
  auto *lower = new QWidget(this);
  auto *lowerLayout = new QHBoxLayout(lower);
  lowerLayout->setContentsMargins(0, 0, 0, 0);
  lowerLayout->addWidget(estimates_, 3);
  lowerLayout->addWidget(verdicts_, 2);
  auto *split = new QSplitter(Qt::Vertical, this);
  split->addWidget(plot_);
  split->addWidget(lower);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 1);
  auto *layout = new QVBoxLayout(this);
  layout->addWidget(headline_);
  layout->addWidget(split, 1);
  showRobot(-1, nullptr, nullptr, QString(), 0);
}

QString PoseFusionWidget::headline() const { return headline_->text(); }
QString PoseFusionWidget::verdicts() const { return verdicts_->text(); }

void PoseFusionWidget::showRobot(int robot, const fusion::HeadingTrace *trace, const fusion::PoseFusionFilter *filter,
                                 const QString &motionNote, long compassRefusedByFirmware) {
  const bool fused = trace && filter && !trace->steps().empty();
  plot_->setEnabled(fused);
  estimates_->setEnabled(fused);
  if (robot < 0) {
    headline_->setText(tr("Select a robot to see how its pose is fused from wheels, gyro, compass and vision."));
  } else if (!fused) {
    headline_->setText(tr("Robot %1 sends no IMU reports (yet): its pose comes from its wheels alone, there is nothing "
                          "to fuse.%2")
                           .arg(robot)
                           .arg(motionNote.isEmpty() ? QString() : QStringLiteral(" ") + motionNote));
  } else {
    headline_->setText(tr("<b>Robot %1</b> — heading from each source over the last %2 s (robot clock), the "
                          "filter's estimates of its sensors' errors, and what it did with each reading. %3")
                           .arg(robot)
                           .arg(plot_->timeSpan(), 0, 'g', 3)
                           .arg(motionNote));
  }
  if (!fused) {
    plot_->setSeries({});
    for (int row = 0; row < RowCount; ++row)
      for (int column : {EstimateColumn, TwoSigmaColumn}) estimates_->item(row, column)->setText(QStringLiteral("—"));
    verdicts_->clear();
    return;
  }
  showSeries(*trace);
  showEstimates(*filter);
  showVerdicts(*trace, *filter, compassRefusedByFirmware);
}

void PoseFusionWidget::showSeries(const fusion::HeadingTrace &trace) {
  const double now = trace.latestTime(), from = now - plot_->timeSpan() * 1.05;
  const QColor wheelsColor(140, 100, 60), gyroColor(230, 130, 20), fusedColor(30, 90, 200), compassColor(40, 160, 70),
      refusedColor(210, 40, 40), visionColor(150, 60, 190);
  PlotSeries wheels{tr("wheels"), kHeadingUnit, wheelsColor, {}}, gyro{tr("gyro (raw)"), kHeadingUnit, gyroColor, {}},
      fused{tr("fused"), kHeadingUnit, fusedColor, {}};
  PlotSeries wheelsOff{tr("wheels"), kOffsetUnit, wheelsColor, {}}, gyroOff{tr("gyro (raw)"), kOffsetUnit, gyroColor, {}};
  for (const fusion::HeadingTrace::Step &s : trace.steps()) {
    if (s.time < from) continue;
    const double x = s.time - now;
    appendWrapped(wheels, x, s.wheels);
    appendWrapped(gyro, x, s.gyro);
    appendWrapped(fused, x, s.fused);
    wheelsOff.points.emplace_back(x, (s.wheels - s.fused) * kDegPerRad);
    gyroOff.points.emplace_back(x, (s.gyro - s.fused) * kDegPerRad);
  }
  auto readings = [&](const std::deque<fusion::HeadingTrace::Reading> &list, bool used, const QString &name, QColor color,
                      PlotSeries *offsets) {
    PlotSeries heading{name, kHeadingUnit, color, {}, true};
    for (const fusion::HeadingTrace::Reading &r : list) {
      if (r.time < from || r.used != used) continue;
      heading.points.emplace_back(r.time - now, wrappedDegrees(r.heading));
      if (offsets) offsets->points.emplace_back(r.time - now, wrappedDegrees(r.heading - fusedAt(trace.steps(), r.time)));
    }
    return heading;
  };
  PlotSeries compassOff{tr("compass (used)"), kOffsetUnit, compassColor, {}, true},
      refusedOff{tr("compass (refused)"), kOffsetUnit, refusedColor, {}, true},
      visionOff{tr("vision"), kOffsetUnit, visionColor, {}, true};
  QList<PlotSeries> series{wheels, gyro, fused};
  series << readings(trace.compass(), true, tr("compass (used)"), compassColor, &compassOff)
         << readings(trace.compass(), false, tr("compass (refused)"), refusedColor, &refusedOff);
  PlotSeries vision = readings(trace.vision(), true, tr("vision"), visionColor, &visionOff);
  // Refused vision headings (too old, ahead of the filter) go with the refused compass colour.
  PlotSeries visionRefused = readings(trace.vision(), false, tr("vision (refused)"), refusedColor, nullptr);
  if (!trace.vision().empty()) series << vision;
  if (!visionRefused.points.empty()) series << visionRefused;
  series << wheelsOff << gyroOff << compassOff;
  if (!refusedOff.points.empty()) series << refusedOff;
  if (!trace.vision().empty()) series << visionOff;
  plot_->setSeries(series);
}

void PoseFusionWidget::showEstimates(const fusion::PoseFusionFilter &filter) {
  const QLocale locale;
  for (int row = 0; row < RowCount; ++row) {
    const Quantity &q = kQuantities[row];
    const double value = filter.state()[q.index] * q.scale;
    const double twoSigma = 2.0 * std::sqrt(std::max(0.0, filter.covariance()(q.index, q.index))) * q.scale;
    estimates_->item(row, EstimateColumn)->setText(locale.toString(value, 'f', 4));
    estimates_->item(row, TwoSigmaColumn)->setText(locale.toString(twoSigma, 'f', 4));
  }
  // Without an accelerometer the filter keeps k_a and b_a at their priors: nothing learnt, not shown.
  const bool accel = filter.options().useAccelerometer;
  estimates_->setRowHidden(AccelScaleRow, !accel);
  estimates_->setRowHidden(AccelBiasRow, !accel);
}

void PoseFusionWidget::showVerdicts(const fusion::HeadingTrace &trace, const fusion::PoseFusionFilter &filter,
                                    long compassRefusedByFirmware) {
  const fusion::FusionCounters &c = filter.counters();
  const QLocale locale;
  QStringList lines;
  lines << tr("Compass since the start: %1 used · %2 refused, field strength away from its start value %3 µT · %4 "
              "refused, too far from the estimate (gate) · %5 refused near a disturbance · %6 refused by the firmware "
              "(its field threshold) · %7 gate lock-outs ended")
               .arg(locale.toString(qulonglong(c.compassAccepted)), locale.toString(qulonglong(c.compassDisturbed)))
               .arg(filter.referenceField(), 0, 'f', 1)
               .arg(locale.toString(qulonglong(c.compassInnovation)), locale.toString(qulonglong(c.compassNearDisturbance)),
                    locale.toString(compassRefusedByFirmware), locale.toString(qulonglong(c.compassRecoveries)));
  if (c.visionApplied + c.visionTooOld + c.visionInFuture == 0 && trace.vision().empty()) {
    lines << tr("Vision: no heading received (the robot has no vision heading sensor, or it has seen nothing yet).");
  } else {
    double sum = 0, last = kNaN;
    int n = 0;
    for (const fusion::HeadingTrace::Reading &r : trace.vision())
      if (std::isfinite(r.latency)) {
        sum += r.latency;
        last = r.latency;
        ++n;
      }
    lines << tr("Vision: %1 applied at the time they were taken · %2 older than the filter's %3 s history · %4 ahead of "
                "it; latency %5")
                 .arg(locale.toString(qulonglong(c.visionApplied)), locale.toString(qulonglong(c.visionTooOld)))
                 .arg(filter.options().historySeconds, 0, 'g', 3)
                 .arg(locale.toString(qulonglong(c.visionInFuture)))
                 .arg(n > 0 ? tr("%1 ms last, %2 ms mean over the plot").arg(last * 1e3, 0, 'f', 0).arg(sum / n * 1e3, 0, 'f', 0)
                            : tr("unknown"));
  }
  lines << tr("Filter: %1 steps, %2 run again for late readings.")
               .arg(locale.toString(qulonglong(c.steps)), locale.toString(qulonglong(c.replayedSteps)));
  verdicts_->setText(lines.join(QStringLiteral("\n\n")));
}

}  // namespace cairn::widgets
