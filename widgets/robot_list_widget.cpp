#include "robot_list_widget.h"

#include <QBrush>
#include <QColor>
#include <QHeaderView>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>

namespace cairn::widgets {

namespace {
// A report older than this means the robot went quiet: its age is drawn in a warning colour.
constexpr qint64 kQuietAfterMs = 3000;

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
}  // namespace

RobotListWidget::RobotListWidget(QWidget *parent) : QWidget(parent) {
  table_ = new QTableWidget(0, ColumnCount, this);
  table_->setObjectName(QStringLiteral("robotTable"));
  table_->setHorizontalHeaderLabels({tr("ID"), tr("Link"), tr("Firmware"), tr("Link state"), tr("Packets"),
                                     tr("Decode errors"), tr("Last report")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(LinkColumn, QHeaderView::Stretch);
  table_->horizontalHeader()->setMinimumSectionSize(90);
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 8);
  table_->horizontalHeader()->setHighlightSections(false);
  table_->setAlternatingRowColors(true);
  auto *layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(table_);
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    const int robot = selectedRobot();
    if (robot == lastSelected_) return;
    lastSelected_ = robot;
    emit selectedRobotChanged(robot);
  });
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
    if (column != LinkColumn && column != LinkStateColumn) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    table_->setItem(row, column, item);
  }
  if (item->text() != text) item->setText(text);  // unchanged cells cost no repaint
}

void RobotListWidget::showRobots(const QList<RobotInfo> &robots, const QHash<QString, LinkSummary> &links, qint64 nowMs) {
  for (const RobotInfo &robot : robots) {
    int row = rowOf(robot.id);
    if (row < 0) {
      // Rows stay sorted by ID so the list does not jump when a robot appears.
      row = 0;
      while (row < table_->rowCount() && table_->item(row, IdColumn)->data(Qt::UserRole).toInt() < robot.id) ++row;
      table_->insertRow(row);
      setCell(row, IdColumn, QString::number(robot.id));
      table_->item(row, IdColumn)->setData(Qt::UserRole, int(robot.id));
    }
    const auto link = links.constFind(robot.linkName);
    const bool known = link != links.constEnd();
    setCell(row, LinkColumn, known && link->uri != robot.linkName ? QStringLiteral("%1  (%2)").arg(robot.linkName, link->uri)
                                                                  : robot.linkName);
    setCell(row, FirmwareColumn, firmwareText(robot.firmwareVersion));
    table_->item(row, FirmwareColumn)->setToolTip(robot.bootCount >= 0 ? tr("boot count %1").arg(robot.bootCount) : QString());
    setCell(row, LinkStateColumn, known ? toString(link->state) : QStringLiteral("—"));
    setCell(row, PacketsColumn, QString::number(robot.packets));
    setCell(row, ErrorsColumn, QString::number(robot.decodeErrors));
    setCell(row, AgeColumn, ageText(robot.lastSeenMs, nowMs));
    const bool quiet = robot.lastSeenMs > 0 && nowMs - robot.lastSeenMs > kQuietAfterMs;
    table_->item(row, AgeColumn)->setForeground(quiet ? QBrush(QColor(0xC0, 0x50, 0x00)) : QBrush());
  }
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
