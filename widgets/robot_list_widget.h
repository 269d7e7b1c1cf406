#pragma once
// The team at a glance: one row per robot the coordinator knows — ID, name, class, link
// with its state and quality, mode, battery, firmware, packets, decode errors, age of the
// last report. The owner hands in snapshots (RobotInfo, link summaries) on its redraw
// timer and every report through noteReport(), which only keeps the newest mode and
// battery values; the widget formats them, changing only the cells whose text changed.
// Thread affinity: the GUI thread.

#include "links/link.h"
#include "team/coordinator.h"

#include <QHash>
#include <QList>
#include <QSet>
#include <QWidget>

#include <limits>

class QTableWidget;

namespace cairn::widgets {

class RobotListWidget : public QWidget {
  Q_OBJECT
 public:
  enum Column {
    IdColumn,
    NameColumn,
    ClassColumn,
    LinkColumn,
    LinkStateColumn,
    QualityColumn,
    ModeColumn,
    BatteryColumn,
    FirmwareColumn,
    ClockColumn,
    PacketsColumn,
    ErrorsColumn,
    AgeColumn,
    ColumnCount
  };

  /// What the list shows of the link a robot was last heard on.
  struct LinkSummary {
    LinkState state = LinkState::Closed;
    QString uri;
    quint64 packets = 0;   ///< frames accepted so far
    quint64 rejected = 0;  ///< frames rejected so far (bad checksum, length, …)
    double packetsPerSecond = 0;
    double quality = -1;  ///< LinkStatistics::quality: share accepted over its window, −1 nothing heard yet
  };

  /// What the console estimated of a robot's clock (team/device_clock.h), for its Clock cell.
  struct ClockSummary {
    double fastPpm = 0.0;                                           ///< how much faster the robot's clock runs than the console's
    double fastSigmaPpm = std::numeric_limits<double>::infinity();  ///< its standard error
    double delayMs = 0.0;                                           ///< its latest report's delay beyond the fastest seen
    int resets = 0;                                                 ///< the estimate started afresh (reboots)
  };

  explicit RobotListWidget(QWidget *parent = nullptr);

  /// A team robot from the database (the wizard's): listed, greyed, until it is heard.
  void setConfiguredRobot(int robot, const QString &name, const QString &linkUri);
  /// Whether the row's robot is configured but has not been heard (drawn greyed).
  bool rowIsSilentConfigured(int row) const;
  /// Header and every row, up to kMaxRowsShown (more rows scroll): the list takes no more
  /// height than its robots need, so the tabs below get the rest.
  QSize sizeHint() const override;
  static constexpr int kMaxRowsShown = 8;

  /// Updates the rows in place (selection is kept); `links` is keyed by link name.
  void showRobots(const QList<RobotInfo> &robots, const QHash<QString, LinkSummary> &links, qint64 nowMs);
  /// Keeps the robot's newest mode (a data report with an enumerated "mode" field) and
  /// battery (a battery data report's "charge" and "voltage"); shown at the next showRobots.
  void noteReport(const DecodedReport &report);
  /// The robot's clock estimate; shown at the next showRobots. A robot never given one (its
  /// reports carry no acquisition time: firmware 1.1) shows "—".
  void noteClock(int robot, const ClockSummary &clock) { clocks_.insert(robot, clock); }
  /// The selected robot's ID, or -1.
  int selectedRobot() const;
  void selectRobot(int robot);
  int rowCount() const;
  /// The text of one cell, for tests and tooltips.
  QString cellText(int row, Column column) const;

 signals:
  void selectedRobotChanged(int robot);

 private:
  struct Telemetry {
    QString mode;
    double chargePercent = -1, voltage = -1;
  };
  struct Configured {
    QString name;
    QString linkUri;
  };
  int rowOf(int robot) const;
  int insertRowFor(int robot);
  void showConfigured(const QSet<int> &heard);
  void fitHeight();
  void setCell(int row, Column column, const QString &text);
  static QString qualityText(const LinkSummary &summary);

  QTableWidget *table_ = nullptr;
  int lastSelected_ = -1;
  QHash<int, Telemetry> telemetry_;
  QHash<int, Configured> configured_;
  QHash<int, ClockSummary> clocks_;
};

}  // namespace cairn::widgets
