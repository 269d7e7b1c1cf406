#pragma once
// The "Waypoints" tab: a tour to add to, edit (x, y, θ), reorder, send and clear; the
// control mode switch; the robot's waypoint navigation (mode, phase, index, distance)
// live. The widget emits what the operator asked for; the owner sends the commands.

#include "protocol/payload_codec.h"

#include <QList>
#include <QWidget>

class QButtonGroup;
class QLabel;
class QPushButton;
class QTableWidget;

namespace cairn::widgets {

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

  void setRobot(int robot);
  int robot() const { return robot_; }

  QList<Waypoint> waypoints() const;
  void setWaypoints(const QList<Waypoint> &tour);
  void addWaypoint(const Waypoint &waypoint);
  int currentRow() const;
  void setCurrentRow(int row);
  void removeCurrent();
  void moveCurrent(int delta);
  void clear();

  /// The robot's WaypointNavigationData report (mode, phase, index, count, distance).
  void showNavigation(const DecodedPayload &navigation, qint64 receivedAtMs);
  void showAge(qint64 nowMs);
  void showStatus(const QString &text, bool ok);
  QString statusText() const;
  QString navigationText() const;
  /// The mode the robot reported last (0 manual, 1 semi-autonomous, 2 autonomous), −1 unknown.
  int reportedMode() const { return reportedMode_; }

 signals:
  void sendRequested(const QList<cairn::widgets::Waypoint> &tour);
  void modeRequested(int mode);

 private:
  void setRow(int row, const Waypoint &w);
  void updateButtons();
  void highlight(int index);

  int robot_ = -1;
  int reportedMode_ = -1;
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
