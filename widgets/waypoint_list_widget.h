#pragma once
// The "Waypoints" tab: a tour to add to, edit (x, y, θ in the map frame), reorder, send and
// clear — one draft per robot, so selecting another robot never sends it the first one's
// tour; the control mode switch (Manual while a tour runs asks for a second click); the
// robot's waypoint navigation (mode, phase, index, distance) live, numbered along the
// whole tour even after the rest of it was re-sent. The widget emits what the operator
// asked for; the owner sends the commands.

#include "protocol/payload_codec.h"

#include <QHash>
#include <QList>
#include <QWidget>

class QButtonGroup;
class QLabel;
class QPushButton;
class QTableWidget;

namespace cairn::widgets {

class ConfirmGuard;

struct Waypoint {
  double x = 0;      ///< m
  double y = 0;      ///< m
  double theta = 0;  ///< rad, the heading to turn to on arrival
  bool operator==(const Waypoint &) const = default;
};

class WaypointListWidget : public QWidget {
  Q_OBJECT
 public:
  enum Column { XColumn, YColumn, ThetaColumn, ColumnCount };

  explicit WaypointListWidget(QWidget *parent = nullptr);

  /// Shows `robot`'s own draft and status line; the previous robot's stay with it.
  void setRobot(int robot);
  int robot() const { return robot_; }
  /// The draft kept for a robot (the shown one included).
  QList<Waypoint> draftOf(int robot) const;

  QList<Waypoint> waypoints() const;
  void setWaypoints(const QList<Waypoint> &tour);
  void addWaypoint(const Waypoint &waypoint);
  int currentRow() const;
  void setCurrentRow(int row);
  void removeCurrent();
  void moveCurrent(int delta);
  void clear();

  /// The robot's WaypointNavigationData report (mode, phase, index, count, distance). Its
  /// index counts in the list last uploaded, which starts at tour waypoint `listStart` of a
  /// tour of `tourLength` (−1: the list is the whole tour).
  void showNavigation(const DecodedPayload &navigation, qint64 receivedAtMs, int listStart = 0, int tourLength = -1);
  void showAge(qint64 nowMs);
  /// The shown robot's status line.
  void showStatus(const QString &text, bool ok);
  /// A robot's status line: shown now if it is the shown robot, else when it is selected.
  void showRobotStatus(int robot, const QString &text, bool ok);
  QString statusText() const;
  QString navigationText() const;
  /// The mode the robot reported last (0 manual, 1 semi-autonomous, 2 autonomous), −1 unknown.
  int reportedMode() const { return reportedMode_; }

 signals:
  void sendRequested(const QList<cairn::widgets::Waypoint> &tour);
  /// `hazard`: what the operator confirmed (Manual cancelling a running tour), else empty.
  void modeRequested(int mode, const QString &hazard);
  /// The shown robot's draft changed (an edit, a map click, a robot switch).
  void draftChanged(int robot, const QList<cairn::widgets::Waypoint> &draft);

 private:
  void setRow(int row, const Waypoint &w);
  void updateButtons();
  void highlight(int index);
  void emitDraft();
  /// Whether the robot's last report says it is driving a tour.
  bool tourRunning() const;

  struct StatusLine {
    QString text;
    bool ok = true;
  };
  QHash<int, QList<Waypoint>> drafts_;  ///< robots not shown; the shown one's is the table
  QHash<int, StatusLine> statuses_;
  int robot_ = -1;
  int reportedMode_ = -1;
  int reportedPhase_ = -1;
  int reportedIndex_ = 0, reportedCount_ = 0;
  bool filling_ = false;  ///< the table is being filled, not edited
  ConfirmGuard *confirmManual_ = nullptr;
  int highlighted_ = -1;
  qint64 navigationAtMs_ = 0;
  QLabel *robotLabel_ = nullptr;
  QTableWidget *table_ = nullptr;
  QPushButton *add_ = nullptr, *remove_ = nullptr, *up_ = nullptr, *down_ = nullptr, *clear_ = nullptr, *send_ = nullptr;
  QButtonGroup *modes_ = nullptr;
  QLabel *mode_ = nullptr, *phase_ = nullptr, *index_ = nullptr, *distance_ = nullptr, *age_ = nullptr;
  QLabel *status_ = nullptr;
};

}  // namespace cairn::widgets

Q_DECLARE_METATYPE(cairn::widgets::Waypoint)
