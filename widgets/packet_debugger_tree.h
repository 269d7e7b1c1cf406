#pragma once
// The packet debugger's tree (thesis Fig. 5.10): robot → packet type (with direction,
// count and rate) → the newest packets of that type. Rejected frames hang under their
// link, grouped by reason. add() only stores; refresh() on the owner's timer updates
// the items (the packets of a type only while it is expanded).

#include "widgets/packet_log_model.h"

#include <QMap>
#include <QWidget>

#include <deque>

class QTreeWidget;
class QTreeWidgetItem;

namespace cairn::widgets {

class PacketTreeWidget : public QWidget {
  Q_OBJECT
 public:
  static constexpr std::size_t kPacketsPerType = 50;
  enum Column { NameColumn, CountColumn, RateColumn, ColumnCount };

  explicit PacketTreeWidget(QWidget *parent = nullptr);

  void add(const PacketLogEntry &entry);
  void refresh(qint64 nowMs);
  void setFilter(const PacketLogFilter &filter);
  void clear();

  /// "Robot 1", "Rejected on sim robot 1", … in the order shown.
  QStringList groupNames() const;
  /// The type rows under a group: "in DeadReckoningData", "out Velocity", …
  QStringList typeNames(const QString &group) const;
  quint64 count(const QString &group, const QString &type) const;
  double rate(const QString &group, const QString &type) const;
  QTreeWidget *tree() const { return tree_; }

 signals:
  void entrySelected(const cairn::widgets::PacketLogEntry &entry);

 private:
  struct TypeNode {
    quint64 count = 0, countAtRate = 0;
    double perSecond = 0;
    qint64 lastMs = 0;
    std::deque<PacketLogEntry> recent;
    QTreeWidgetItem *item = nullptr;
    quint64 shownCount = ~quint64(0);  ///< count when its children were last drawn
  };
  struct Group {
    int robot = -1;
    QMap<QString, TypeNode> types;
    QTreeWidgetItem *item = nullptr;
  };
  static QString groupKey(const PacketLogEntry &e);
  static QString typeKey(const PacketLogEntry &e);
  bool groupVisible(const Group &g) const;
  void rebuild();

  QTreeWidget *tree_ = nullptr;
  QMap<QString, Group> groups_;
  PacketLogFilter filter_;
  qint64 lastRateMs_ = 0;
  bool structureDirty_ = true;
};

}  // namespace cairn::widgets
