#pragma once
// The "Packets" tab, the packet debugger (thesis Fig. 5.10): a live log of every report,
// command sent, decode failure and rejected frame; a tree robot → packet type → packets
// with rates; the selected packet's fields beside its raw bytes; filters by robot, type
// and direction, search, pause, export of a selection (CSV or JSON lines), a count per
// packet type and how many packets the log keeps (a setting in its bar). add*() only
// store; refresh(), called by the owner's redraw timer (~25 Hz), brings the views up to
// date in one batch.

#include "widgets/packet_debugger_tree.h"
#include "widgets/packet_log_model.h"

#include <QWidget>

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QSpinBox;
class QTableView;
class QTableWidget;

namespace cairn::widgets {

class PacketDetailWidget;

class PacketLogWidget : public QWidget {
  Q_OBJECT
 public:
  explicit PacketLogWidget(std::size_t capacity = 20000, QWidget *parent = nullptr);

  void addReport(const DecodedReport &report);
  void addDecodeFailure(uint8_t robot, const ReceivedPacket &packet, const QString &error);
  void addRejection(const QString &link, const Rejection &rejection, qint64 nowMs);
  /// A command the console sent (Coordinator::commandSent), decoded by the robot's layout.
  void addCommand(uint8_t robot, const Packet &packet, const ProtocolLayoutPtr &layout, qint64 nowMs);

  /// Syncs the view (unless paused), the robot chooser and, once a second, the rates.
  void refresh(qint64 nowMs);

  void setRobotFilter(int robot);  ///< -1: all
  void setPacketNameFilter(const QString &text);
  void setDirectionFilter(PacketLogFilter::Direction direction);
  /// Shows only entries whose fields, raw bytes or name contain the text.
  void setSearchText(const QString &text);
  void setPaused(bool paused);
  bool isPaused() const { return paused_; }
  /// The "Keep N packets" setting of the bar: the log's capacity (clamped to 100…1 000 000).
  void setHistoryLimit(int packets);
  int historyLimit() const;

  PacketLogModel *model() const { return model_; }
  PacketTreeWidget *packetTree() const { return tree_; }
  QTableView *view() const { return view_; }
  /// The rows selected in the table, in order.
  QList<int> selectedRows() const;
  /// Writes rows of the table: CSV when the path ends in .csv, JSON lines otherwise.
  bool exportRows(const QList<int> &rows, const QString &path, QString *error) const;
  /// The detail pane: the chosen packet's fields, one a line, and its raw bytes.
  QString detailText() const;
  PacketDetailWidget *detail() const { return detail_; }
  /// Rows of the per-type count table, for tests: name, count.
  QList<QPair<QString, quint64>> shownTypeCounts() const;

 private:
  void applyFilter();
  void refreshRobotChooser();
  void refreshTypeCounts();
  void showDetail(const PacketLogEntry &entry);
  void exportSelection();

  PacketLogModel *model_ = nullptr;
  QTableView *view_ = nullptr;
  QComboBox *robotChooser_ = nullptr;
  QLineEdit *nameFilter_ = nullptr;
  QComboBox *directionChooser_ = nullptr;
  QLineEdit *search_ = nullptr;
  PacketTreeWidget *tree_ = nullptr;
  PacketDetailWidget *detail_ = nullptr;
  QCheckBox *pause_ = nullptr;
  QCheckBox *follow_ = nullptr;     ///< keep the newest row in view; a row the operator selects stops it
  QLabel *exportStatus_ = nullptr;  ///< what the last export did (the summary is rewritten every frame)
  QSpinBox *history_ = nullptr;
  QLabel *summary_ = nullptr;
  QTableWidget *typeCounts_ = nullptr;
  bool paused_ = false;
  qint64 lastRateMs_ = 0;
};

}  // namespace cairn::widgets
