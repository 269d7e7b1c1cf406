#include "widgets/center/coordinator_table_widget.h"

#include <QHeaderView>
#include <QPixmap>
#include <QSignalBlocker>

namespace cairn::widgets {

namespace {
constexpr int kRobotRole = Qt::UserRole + 1;  ///< robot id on a robot row; absent on a coordinator row

void setText(QTreeWidgetItem *item, int column, const QString &text) {
  if (item->text(column) == text) return;
  item->setText(column, text);
  item->setToolTip(column, text);
}

QIcon swatch(const QColor &colour) {
  QPixmap p(12, 12);
  p.fill(colour);
  return QIcon(p);
}
}  // namespace

CoordinatorTableWidget::CoordinatorTableWidget(QWidget *parent) : QTreeWidget(parent) {
  setColumnCount(ColumnCount);
  setHeaderLabels({tr("Coordinator"), tr("Link"), tr("Restarts"), tr("Map v."), tr("Lines"), tr("B/s"), tr("Placement"),
                   tr("Reason"), tr("Transform ± σ")});
  setRootIsDecorated(true);
  setUniformRowHeights(true);
  setSelectionMode(QAbstractItemView::SingleSelection);
  header()->setStretchLastSection(true);
  // Numbers and states are short: size them to their text so the reason gets the room.
  for (int c = 0; c < Transform; ++c) header()->setSectionResizeMode(c, QHeaderView::ResizeToContents);
  connect(this, &QTreeWidget::itemSelectionChanged, this, [this] {
    if (const int robot = selectedRobot(); robot >= 0) emit robotSelected(robot);
  });
}

void CoordinatorTableWidget::showCoordinators(const QList<CoordinatorRow> &rows) {
  const QSignalBlocker quiet(this);  // a refresh is no selection by the operator
  std::map<int, QTreeWidgetItem *> kept;
  for (const CoordinatorRow &row : rows) {
    QTreeWidgetItem *item = coordinators_.count(row.id) ? coordinators_.at(row.id) : nullptr;
    if (!item) {
      item = new QTreeWidgetItem(this);
      item->setIcon(Name, swatch(row.colour));
      item->setExpanded(true);
    }
    kept[row.id] = item;
    setText(item, Name, tr("coordinator %1").arg(row.id));
    setText(item, Link, row.link);
    setText(item, Restarts, QString::number(row.restarts));
    setText(item, MapVersion, QString::number(row.mapVersion));
    setText(item, Lines, QString::number(row.lines));
    setText(item, BytesPerSecond, QString::number(row.bytesPerSecond, 'f', 0));
    setText(item, Placement, row.placement);
    setText(item, Transform, row.transform);
    setText(item, Reason, row.reason);
    // Robot rows: the first n children, refilled in order.
    while (item->childCount() > row.robots.size()) delete item->takeChild(item->childCount() - 1);
    for (int i = 0; i < row.robots.size(); ++i) {
      QTreeWidgetItem *child = i < item->childCount() ? item->child(i) : new QTreeWidgetItem(item);
      if (child->data(Name, kRobotRole).toInt() != row.robots[i].id || child->text(Name).isEmpty()) {
        child->setData(Name, kRobotRole, row.robots[i].id);
        child->setIcon(Name, swatch(row.colour));
        setText(child, Name, tr("robot %1").arg(row.robots[i].id));
      }
      setText(child, Transform, row.robots[i].pose);
    }
    if (indexOfTopLevelItem(item) != int(kept.size()) - 1) {  // keep the rows in the order given
      takeTopLevelItem(indexOfTopLevelItem(item));
      insertTopLevelItem(int(kept.size()) - 1, item);
      item->setExpanded(true);
    }
  }
  for (auto &[id, item] : coordinators_)
    if (!kept.count(id)) delete item;
  coordinators_ = std::move(kept);
}

void CoordinatorTableWidget::setSelectedRobot(int robot) {
  const QSignalBlocker quiet(this);
  QTreeWidgetItem *item = robotItem(robot);
  if (item) setCurrentItem(item);
  else clearSelection();
}

int CoordinatorTableWidget::selectedRobot() const {
  const QList<QTreeWidgetItem *> selected = selectedItems();
  if (selected.isEmpty()) return -1;
  const QVariant robot = selected.front()->data(Name, kRobotRole);
  return robot.isValid() ? robot.toInt() : -1;
}

QString CoordinatorTableWidget::text(int coordinator, Column column) const {
  const auto it = coordinators_.find(coordinator);
  return it == coordinators_.end() ? QString() : it->second->text(column);
}

QTreeWidgetItem *CoordinatorTableWidget::robotItem(int robot) const {
  for (const auto &[id, item] : coordinators_)
    for (int i = 0; i < item->childCount(); ++i)
      if (item->child(i)->data(Name, kRobotRole).toInt() == robot) return item->child(i);
  return nullptr;
}

}  // namespace cairn::widgets
