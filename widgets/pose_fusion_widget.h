#pragma once
// The "Pose Fusion" tab (issue 16): for the selected robot, its heading from each source
// against time — wheels, raw gyro, the filter's fused heading, every compass reading (used
// or refused) and every vision heading — and each source's offset from the fused heading;
// the sensor errors the filter estimates with their 2σ; the compass and vision verdicts
// and the vision latency. It shows the filter (core/fusion) handed to it on the owner's
// redraw timer; it never feeds or steps one.
#include "fusion/heading_trace.h"
#include "fusion/pose_fusion_filter.h"
#include "widgets/time_plot_widget.h"

#include <QWidget>

class QLabel;
class QTableWidget;

namespace cairn::widgets {

class PoseFusionWidget : public QWidget {
  Q_OBJECT
 public:
  enum Column { QuantityColumn, EstimateColumn, TwoSigmaColumn, UnitColumn, ColumnCount };
  /// Rows of the estimates table, in the filter's state order.
  enum Row {
    LeftScaleRow,
    RightScaleRow,
    WheelBaseRow,
    GyroScaleRow,
    GyroBiasRow,
    AccelScaleRow,
    AccelBiasRow,
    CompassBiasRow,
    RowCount
  };

  explicit PoseFusionWidget(QWidget *parent = nullptr);

  /// The robot shown, its trace and filter (null: it sends no IMU reports, nothing is
  /// fused), and a line on how SLAM uses it. Copies what it draws; keeps no pointer.
  void showRobot(int robot, const fusion::HeadingTrace *trace, const fusion::PoseFusionFilter *filter, const QString &motionNote,
                 long compassRefusedByFirmware);

  TimePlotWidget *plot() const { return plot_; }
  QTableWidget *estimates() const { return estimates_; }
  QString headline() const;
  QString verdicts() const;

 private:
  void showSeries(const fusion::HeadingTrace &trace);
  void showEstimates(const fusion::PoseFusionFilter &filter);
  void showVerdicts(const fusion::HeadingTrace &trace, const fusion::PoseFusionFilter &filter, long compassRefusedByFirmware);

  QLabel *headline_;
  TimePlotWidget *plot_;
  QTableWidget *estimates_;
  QLabel *verdicts_;
};

}  // namespace cairn::widgets
