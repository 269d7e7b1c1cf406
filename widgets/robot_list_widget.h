#pragma once
// The team at a glance: one row per robot the coordinator knows. The owner hands in
// snapshots (RobotInfo) on its redraw timer; the widget only formats them.

#include "links/link.h"
#include "team/coordinator.h"

#include <QHash>
#include <QList>
#include <QWidget>

class QTableWidget;

namespace cairn::widgets {

class RobotListWidget : public QWidget {
  Q_OBJECT
 public:
  enum Column { IdColumn, LinkColumn, FirmwareColumn, LinkStateColumn, PacketsColumn, ErrorsColumn, AgeColumn, ColumnCount };

  /// What the list shows of the link a robot was last heard on.
  struct LinkSummary {
    LinkState state = LinkState::Closed;
    QString uri;
  };

  explicit RobotListWidget(QWidget *parent = nullptr);

  /// Updates the rows in place (selection is kept); `links` is keyed by link name.
  void showRobots(const QList<RobotInfo> &robots, const QHash<QString, LinkSummary> &links, qint64 nowMs);
  /// The selected robot's ID, or -1.
  int selectedRobot() const;
  void selectRobot(int robot);
  int rowCount() const;
  /// The text of one cell, for tests and tooltips.
  QString cellText(int row, Column column) const;

 signals:
  void selectedRobotChanged(int robot);

 private:
  int rowOf(int robot) const;
  void setCell(int row, Column column, const QString &text);

  QTableWidget *table_ = nullptr;
  int lastSelected_ = -1;
};

}  // namespace cairn::widgets
