#pragma once
// Every coordinator of the deployment, one row each, with its robots as child rows: link
// state (joined / silent N s / never heard), restarts, local-map version and lines, bytes/s,
// placement kind, the placement's reason and transform ± σ; a robot row shows its global
// pose. Selecting a robot row emits robotSelected (the mission tools act on it). Rows are
// refilled in place, so the selection survives a refresh. Thread affinity: the GUI thread.

#include <QColor>
#include <QList>
#include <QString>
#include <QTreeWidget>

#include <map>

namespace cairn::widgets {

struct CoordinatorRow {
  struct Robot {
    int id = 0;
    QString pose;  ///< "x, y, θ" in the global frame, or why there is none
  };
  int id = 0;
  QColor colour;     ///< its robots' colour on the map
  QString link;      ///< "joined", "silent 7 s", "never heard"
  int restarts = 0;
  int mapVersion = 0;
  int lines = 0;
  double bytesPerSecond = 0.0;
  QString placement;  ///< "reference", "known", "aligned", "manual", "unplaced"
  QString transform;  ///< "x, y, θ ± σx, σy, σθ", or empty while unplaced
  QString reason;
  QList<Robot> robots;
};

class CoordinatorTableWidget : public QTreeWidget {
  Q_OBJECT
 public:
  // The reason before the transform: it is what the operator acts on.
  enum Column { Name, Link, Restarts, MapVersion, Lines, BytesPerSecond, Placement, Reason, Transform, ColumnCount };

  explicit CoordinatorTableWidget(QWidget *parent = nullptr);
  void showCoordinators(const QList<CoordinatorRow> &rows);
  /// Selects the robot's row (−1: none) without emitting robotSelected.
  void setSelectedRobot(int robot);
  int selectedRobot() const;
  /// The coordinator's row text in a column ("" when there is no such row).
  QString text(int coordinator, Column column) const;
  /// The robot's child row, or null.
  QTreeWidgetItem *robotItem(int robot) const;

 signals:
  void robotSelected(int robot);

 private:
  std::map<int, QTreeWidgetItem *> coordinators_;
};

}  // namespace cairn::widgets
