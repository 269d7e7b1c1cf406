#pragma once
// The "Packets" tab: a live log of every report, decode failure and rejected frame,
// with filters, pause and a count per packet type. add*() only store; refresh(), called
// by the owner's redraw timer (~25 Hz), brings the view up to date.

#include "packet_log_model.h"

#include <QWidget>

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QTableView;
class QTableWidget;

namespace cairn::widgets {

class PacketLogWidget : public QWidget {
  Q_OBJECT
 public:
  explicit PacketLogWidget(std::size_t capacity = 20000, QWidget *parent = nullptr);

  void addReport(const DecodedReport &report);
  void addDecodeFailure(uint8_t robot, const ReceivedPacket &packet, const QString &error);
  void addRejection(const QString &link, const Rejection &rejection, qint64 nowMs);

  /// Syncs the view (unless paused), the robot chooser and, once a second, the rates.
  void refresh(qint64 nowMs);

  void setRobotFilter(int robot);  ///< -1: all
  void setPacketNameFilter(const QString &text);
  void setPaused(bool paused);
  bool isPaused() const { return paused_; }

  PacketLogModel *model() const { return model_; }
  /// Rows of the per-type count table, for tests: name, count.
  QList<QPair<QString, quint64>> shownTypeCounts() const;

 private:
  void applyFilter();
  void refreshRobotChooser();
  void refreshTypeCounts();

  PacketLogModel *model_ = nullptr;
  QTableView *view_ = nullptr;
  QComboBox *robotChooser_ = nullptr;
  QLineEdit *nameFilter_ = nullptr;
  QCheckBox *pause_ = nullptr;
  QLabel *summary_ = nullptr;
  QTableWidget *typeCounts_ = nullptr;
  bool paused_ = false;
  qint64 lastRateMs_ = 0;
};

}  // namespace cairn::widgets
