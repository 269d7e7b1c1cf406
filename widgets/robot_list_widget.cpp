#include "widgets/robot_list_widget.h"

#include <QBrush>
#include <QColor>
#include <QHeaderView>
#include <QScrollBar>
#include <QTableWidget>
#include <QVBoxLayout>

#include <QStringList>

#include <algorithm>
#include <cmath>
#include <utility>

namespace cairn::widgets {

namespace {
// A report older than this means the robot went quiet: its age is drawn in a warning colour.
constexpr qint64 kQuietAfterMs = 3000;
// On the ID cell: the row is a configured robot that has not been heard.
constexpr int SilentConfiguredRole = Qt::UserRole + 1;

QString firmwareText(int version) {
  if (version < 0) return QStringLiteral("—");
  return QStringLiteral("%1.%2").arg(version >> 8).arg(version & 0xFF);
}

QString ageText(qint64 lastSeenMs, qint64 nowMs) {
  if (lastSeenMs <= 0) return QStringLiteral("—");
  const double seconds = std::max<qint64>(0, nowMs - lastSeenMs) / 1000.0;
  if (seconds < 10) return QStringLiteral("%1 s").arg(seconds, 0, 'f', 1);
  if (seconds < 120) return QStringLiteral("%1 s").arg(seconds, 0, 'f', 0);
  return QStringLiteral("%1 min").arg(seconds / 60, 0, 'f', 0);
}
// Below this charge the battery cell is drawn in the warning colour.
constexpr double kLowChargePercent = 20;

QString classText(const RobotInfo &robot) {
  if (robot.robotClass < 0) return QStringLiteral("—");
  // The boot-up report's enumeration names the class ("ground", "aerial", …).
  if (robot.layout)
    if (const PacketLayout *boot = robot.layout->findByName("BootUp"))
      if (const FieldSpec *f = boot->field("robot_class"))
        if (const std::string name = f->enumName(robot.robotClass); !name.empty()) return QString::fromStdString(name);
  return QString::number(robot.robotClass);
}

}  // namespace

RobotListWidget::RobotListWidget(QWidget *parent) : QWidget(parent) {
  table_ = new QTableWidget(0, ColumnCount, this);
  table_->setObjectName(QStringLiteral("robotTable"));
  table_->setHorizontalHeaderLabels({tr("ID"), tr("Name"), tr("Class"), tr("Link"), tr("Link state"), tr("Link quality"),
                                     tr("Mode"), tr("Battery"), tr("Firmware"), tr("Clock"), tr("Packets"), tr("Decode errors"),
                                     tr("Last report")});
  table_->horizontalHeaderItem(ClockColumn)
      ->setToolTip(tr("The robot's clock as estimated from its reports: how many ppm it runs fast (or slow) against "
                      "the console's (its tooltip: how much later than the fastest path its latest report came). SLAM times "
                      "every report by this clock; \"—\": the robot's reports carry no time (firmware 1.1)."));
  table_->horizontalHeaderItem(QualityColumn)
      ->setToolTip(tr("Share of the link's frames accepted over the last %1 s, and its packets per second")
                       .arg(LinkStatistics::kQualityWindowMs / 1000));
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  QHeaderView *header = table_->horizontalHeader();
  header->setSectionResizeMode(QHeaderView::ResizeToContents);
  header->setSectionResizeMode(LinkColumn, QHeaderView::Stretch);
  // Cells that change every frame get fixed widths: a column sized to its contents is
  // measured again on each change, row by row, on the UI thread.
  const int digit = table_->fontMetrics().horizontalAdvance(QLatin1Char('0'));
  for (const auto &[column, digits] : {std::pair{QualityColumn, 13},
                                       {ModeColumn, 0},
                                       {BatteryColumn, 13},
                                       {ClockColumn, 14},
                                       {PacketsColumn, 10},
                                       {AgeColumn, 10}}) {
    header->setSectionResizeMode(column, QHeaderView::Interactive);
    table_->setColumnWidth(column, digit * digits);
  }
  // The mode column is as wide as "semi autonomous", the longest mode name, so it does not
  // jump as the mode text changes.
  table_->setColumnWidth(ModeColumn, table_->fontMetrics().horizontalAdvance(QStringLiteral("semi autonomous")) + 3 * digit);
  header->setMinimumSectionSize(40);
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 8);
  header->setHighlightSections(false);
  table_->setAlternatingRowColors(true);
  table_->setVerticalScrollMode(QAbstractItemView::ScrollPerPixel);
  setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Maximum);
  auto *layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(table_);
  fitHeight();
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    const int robot = selectedRobot();
    if (robot == lastSelected_) return;
    lastSelected_ = robot;
    emit selectedRobotChanged(robot);
  });
}

void RobotListWidget::noteReport(const DecodedReport &report) {
  const PacketLayout *pl = report.packetLayout;
  if (!pl || pl->role != ModuleRole::Data) return;
  if (const FieldValue *mode = report.values.find("mode"); mode && mode->spec && !mode->spec->enumNames.empty()) {
    const std::string name = mode->spec->enumName(static_cast<int64_t>(mode->value()));
    Telemetry &t = telemetry_[report.robot];
    t.mode =
        name.empty() ? QString::number(mode->value()) : QString::fromStdString(name).replace(QLatin1Char('_'), QLatin1Char(' '));
  }
  if (pl->name.find("Battery") != std::string::npos || pl->name.find("battery") != std::string::npos) {
    Telemetry &t = telemetry_[report.robot];
    if (const FieldValue *charge = report.values.find("charge")) t.chargePercent = charge->value();
    if (const FieldValue *voltage = report.values.find("voltage")) t.voltage = voltage->value();
  }
}

QString RobotListWidget::qualityText(const LinkSummary &summary) {
  // The link worker measures it (links/link.h); a link that is not up carries nothing.
  if (summary.state != LinkState::Up) return tr("none (link %1)").arg(toString(summary.state));
  if (summary.quality < 0) return tr("no frames yet");
  if (summary.quality == 0 && summary.packetsPerSecond == 0)
    return tr("silent %1 s").arg(LinkStatistics::kQualityWindowMs / 1000);
  return QStringLiteral("%1% · %2/s").arg(100.0 * summary.quality, 0, 'f', 0).arg(summary.packetsPerSecond, 0, 'f', 0);
}

int RobotListWidget::rowOf(int robot) const {
  for (int row = 0; row < table_->rowCount(); ++row)
    if (table_->item(row, IdColumn)->data(Qt::UserRole).toInt() == robot) return row;
  return -1;
}

void RobotListWidget::setCell(int row, Column column, const QString &text) {
  QTableWidgetItem *item = table_->item(row, column);
  if (!item) {
    item = new QTableWidgetItem;
    if (column == IdColumn || column == FirmwareColumn || column == ClockColumn || column == PacketsColumn ||
        column == ErrorsColumn || column == AgeColumn || column == QualityColumn || column == BatteryColumn)
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    table_->setItem(row, column, item);
  }
  if (item->text() != text) item->setText(text);  // unchanged cells cost no repaint
}

int RobotListWidget::insertRowFor(int robot) {
  // Rows stay sorted by ID so the list does not jump when a robot appears.
  int row = 0;
  while (row < table_->rowCount() && table_->item(row, IdColumn)->data(Qt::UserRole).toInt() < robot) ++row;
  table_->insertRow(row);
  setCell(row, IdColumn, QString::number(robot));
  table_->item(row, IdColumn)->setData(Qt::UserRole, robot);
  fitHeight();
  return row;
}

void RobotListWidget::setConfiguredRobot(int robot, const QString &name, const QString &linkUri) {
  configured_.insert(robot, {name, linkUri});
}

bool RobotListWidget::rowIsSilentConfigured(int row) const {
  const QTableWidgetItem *item = table_->item(row, IdColumn);
  return item && item->data(SilentConfiguredRole).toBool();
}

void RobotListWidget::showConfigured(const QSet<int> &heard) {
  const QBrush grey(palette().color(QPalette::Disabled, QPalette::Text));
  for (auto it = configured_.cbegin(); it != configured_.cend(); ++it) {
    if (heard.contains(it.key())) continue;
    int row = rowOf(it.key());
    if (row < 0) row = insertRowFor(it.key());
    setCell(row, NameColumn, it->name.isEmpty() ? QStringLiteral("—") : it->name);
    setCell(row, LinkColumn, it->linkUri.isEmpty() ? tr("no link set") : it->linkUri);
    setCell(row, LinkStateColumn, tr("not heard yet"));
    for (Column c : {ClassColumn, QualityColumn, ModeColumn, BatteryColumn, FirmwareColumn, ClockColumn, PacketsColumn,
                     ErrorsColumn, AgeColumn})
      setCell(row, c, QStringLiteral("—"));
    if (table_->item(row, IdColumn)->data(SilentConfiguredRole).toBool()) continue;
    table_->item(row, IdColumn)->setData(SilentConfiguredRole, true);
    const QString tip = tr("robot %1 is in the team database but has sent nothing yet").arg(it.key());
    for (int c = 0; c < ColumnCount; ++c)
      if (QTableWidgetItem *item = table_->item(row, c)) {
        item->setForeground(grey);
        item->setToolTip(tip);
      }
  }
}

void RobotListWidget::fitHeight() {
  const int rows = std::clamp(table_->rowCount(), 1, kMaxRowsShown);
  const int height = table_->horizontalHeader()->sizeHint().height() + rows * table_->verticalHeader()->defaultSectionSize() +
                     2 * table_->frameWidth() + table_->horizontalScrollBar()->sizeHint().height();
  if (table_->maximumHeight() == height) return;
  table_->setMaximumHeight(height);
  table_->setMinimumHeight(table_->horizontalHeader()->sizeHint().height() + table_->verticalHeader()->defaultSectionSize() +
                           2 * table_->frameWidth());
  updateGeometry();
}

QSize RobotListWidget::sizeHint() const { return {QWidget::sizeHint().width(), table_->maximumHeight()}; }

void RobotListWidget::showRobots(const QList<RobotInfo> &robots, const QHash<QString, LinkSummary> &links, qint64 nowMs) {
  QSet<int> heard;
  for (const RobotInfo &robot : robots) {
    heard.insert(robot.id);
    int row = rowOf(robot.id);
    if (row < 0) row = insertRowFor(robot.id);
    if (QTableWidgetItem *id = table_->item(row, IdColumn); id->data(SilentConfiguredRole).toBool()) {
      // Heard at last: the row is a live robot's from now on.
      id->setData(SilentConfiguredRole, false);
      for (int c = 0; c < ColumnCount; ++c)
        if (QTableWidgetItem *item = table_->item(row, c)) {
          item->setForeground(QBrush());
          item->setToolTip(QString());
        }
    }
    const auto link = links.constFind(robot.linkName);
    const bool known = link != links.constEnd();
    setCell(row, NameColumn, robot.name.isEmpty() ? QStringLiteral("—") : robot.name);
    setCell(row, ClassColumn, classText(robot));
    setCell(row, LinkColumn,
            known && link->uri != robot.linkName ? QStringLiteral("%1  (%2)").arg(robot.linkName, link->uri) : robot.linkName);
    setCell(row, LinkStateColumn, known ? toString(link->state) : QStringLiteral("—"));
    setCell(row, QualityColumn, known ? qualityText(*link) : QStringLiteral("—"));
    const Telemetry t = telemetry_.value(robot.id);
    setCell(row, ModeColumn, t.mode.isEmpty() ? QStringLiteral("—") : t.mode);
    QStringList battery;
    if (t.chargePercent >= 0) battery << QStringLiteral("%1 %").arg(t.chargePercent, 0, 'f', 0);
    if (t.voltage >= 0) battery << QStringLiteral("%1 V").arg(t.voltage, 0, 'f', 1);
    setCell(row, BatteryColumn, battery.isEmpty() ? QStringLiteral("—") : battery.join(QStringLiteral(" · ")));
    const bool low = t.chargePercent >= 0 && t.chargePercent < kLowChargePercent;
    if (QTableWidgetItem *item = table_->item(row, BatteryColumn); item->data(Qt::UserRole).toBool() != low) {
      item->setData(Qt::UserRole, low);
      item->setForeground(low ? QBrush(QColor(0xC0, 0x20, 0x20)) : QBrush());
    }
    setCell(row, FirmwareColumn, firmwareText(robot.firmwareVersion));
    const QString bootTip = robot.bootCount >= 0 ? tr("boot count %1").arg(robot.bootCount) : QString();
    if (QTableWidgetItem *item = table_->item(row, FirmwareColumn); item->toolTip() != bootTip) item->setToolTip(bootTip);
    const auto clock = clocks_.constFind(robot.id);
    // The drift with its spread once there is one (a few seconds of reports); the latest
    // report's delay and the restarts in the tooltip.
    const bool clocked = clock != clocks_.constEnd();
    setCell(row, ClockColumn,
            !clocked ? QStringLiteral("—")
            : std::isfinite(clock->fastSigmaPpm)
                ? QStringLiteral("%1 ± %2 ppm").arg(clock->fastPpm, 0, 'f', 0).arg(clock->fastSigmaPpm, 0, 'f', 0)
                : tr("measuring"));
    QString clockTip;
    if (clocked) {
      clockTip = tr("latest report %1 ms later than the fastest path").arg(std::max(0.0, clock->delayMs), 0, 'f', 0);
      if (clock->resets > 0)
        clockTip +=
            tr("; the estimate started afresh %n time(s) (the robot rebooted or its clock jumped)", nullptr, clock->resets);
    }
    if (QTableWidgetItem *item = table_->item(row, ClockColumn); item->toolTip() != clockTip) item->setToolTip(clockTip);
    setCell(row, PacketsColumn, QString::number(robot.packets));
    setCell(row, ErrorsColumn, QString::number(robot.decodeErrors));
    setCell(row, AgeColumn, ageText(robot.lastHeardMs, nowMs));
    const bool quiet = robot.lastHeardMs > 0 && nowMs - robot.lastHeardMs > kQuietAfterMs;
    if (QTableWidgetItem *item = table_->item(row, AgeColumn); item->data(Qt::UserRole).toBool() != quiet) {
      item->setData(Qt::UserRole, quiet);
      item->setForeground(quiet ? QBrush(QColor(0xC0, 0x50, 0x00)) : QBrush());
    }
  }
  showConfigured(heard);
}

int RobotListWidget::selectedRobot() const {
  const auto rows = table_->selectionModel()->selectedRows();
  if (rows.isEmpty()) return -1;
  return table_->item(rows.first().row(), IdColumn)->data(Qt::UserRole).toInt();
}

void RobotListWidget::selectRobot(int robot) {
  const int row = rowOf(robot);
  if (row < 0) {
    table_->clearSelection();
    return;
  }
  table_->selectRow(row);
}

int RobotListWidget::rowCount() const { return table_->rowCount(); }

QString RobotListWidget::cellText(int row, Column column) const {
  const QTableWidgetItem *item = table_->item(row, column);
  return item ? item->text() : QString();
}

}  // namespace cairn::widgets
