#pragma once
// The "Robot Sensor Data" tab: the newest value of every data report of the selected
// robot, laid out by its protocol layout with units (ultrasonic echo times also as
// ranges, with the coordinator's speed of sound), and a live plot of the ticked values
// over the last N seconds with pause and zoom. addReport() only stores (cheap, per
// packet); refresh(), on the owner's redraw timer, brings the list and the plot up to date.

#include "team/coordinator.h"
#include "widgets/time_plot_widget.h"

#include <QHash>
#include <QSet>
#include <QWidget>

#include <deque>

class QCheckBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTreeWidget;
class QTreeWidgetItem;

namespace cairn::widgets {

class SensorDataWidget : public QWidget {
  Q_OBJECT
 public:
  enum Column { FieldColumn, ValueColumn, UnitColumn, ColumnCount };
  static constexpr int kMaxPlottedElements = 16;  ///< longer arrays (laser ranges) are summarised, not plotted
  static constexpr double kHistorySeconds = 600;

  explicit SensorDataWidget(QWidget *parent = nullptr);

  void setRobot(int robot, ProtocolLayoutPtr layout);
  int robot() const { return robot_; }
  void setSpeedOfSound(double metresPerSecond);
  double speedOfSound() const { return speedOfSound_; }
  void setTimeSpan(int seconds);

  /// Stores a report's values (any robot); shown at the next refresh.
  void addReport(const DecodedReport &report);
  void refresh(qint64 nowMs);

  void setPaused(bool paused);
  bool isPaused() const;
  /// Series keys look like "DeadReckoningData.x" or "UltrasonicData.range[3]".
  void setPlotted(const QString &key, bool plotted);
  QStringList plottedKeys() const;
  /// The text shown for a value, for tests: empty when the key is not in the list.
  QString valueText(const QString &key) const;
  /// Points of a series held for the selected robot.
  std::size_t historySize(const QString &key) const;
  TimePlotWidget *plot() const { return plot_; }
  QTreeWidget *tree() const { return tree_; }

 private:
  struct Sample {
    double t;  ///< seconds since the epoch
    double v;
  };
  struct Latest {
    DecodedReport report;
    bool shown = false;  ///< drawn since it arrived
  };
  struct RobotData {
    QHash<QString, std::deque<Sample>> series;  ///< by key, raw values (echo in µs)
    QHash<uint8_t, Latest> latest;              ///< by packet type
  };

  void rebuildTree();
  void updateValues(qint64 nowMs);
  void updatePlot(qint64 nowMs);
  QTreeWidgetItem *leaf(QTreeWidgetItem *parent, const QString &key, const QString &label, const QString &unit, bool plottable);
  /// An echo-time key's range twin: "UltrasonicData.echo[2]" → "UltrasonicData.range[2]".
  static bool isEchoField(const FieldValue &field);

  int robot_ = -1;
  ProtocolLayoutPtr layout_;
  double speedOfSound_ = 343.0;
  QHash<int, RobotData> data_;
  QHash<QString, QTreeWidgetItem *> items_;    ///< by series key
  QHash<uint8_t, QTreeWidgetItem *> packets_;  ///< top-level item per data report type
  QSet<QString> plotted_;
  QHash<QString, int> colourOf_;  ///< key → palette index, kept while other series come and go
  bool dirty_ = true;
  qint64 pausedAtMs_ = 0;  ///< the plot's right edge while paused
  bool rebuilding_ = false;

  QLabel *robotLabel_ = nullptr;
  QTreeWidget *tree_ = nullptr;
  TimePlotWidget *plot_ = nullptr;
  QCheckBox *pause_ = nullptr;
  QSpinBox *span_ = nullptr;
  QPushButton *resetZoom_ = nullptr;
  QPushButton *clearPlot_ = nullptr;
};

}  // namespace cairn::widgets
