#pragma once
// Ring buffer of packet log entries behind a table view. Entries are appended at any
// rate but reach the view only in sync(), which the owner calls from its redraw timer;
// so a burst of packets costs one row insertion, not one per packet.

#include "widgets/packet_log_entry.h"

#include <QAbstractTableModel>
#include <QMap>
#include <QSet>

#include <deque>

namespace cairn::widgets {

struct PacketLogFilter {
  enum class Direction { Any, In, Out, Rejected };
  int robot = -1;                        ///< -1: every robot and the rejected frames; else that robot only
  QString nameContains;                  ///< case-insensitive part of the packet name; empty: any
  Direction direction = Direction::Any;  ///< In: reports and decode failures; Rejected: frames and decode failures
  QString textContains;                  ///< case-insensitive part of the fields or raw bytes; empty: any

  bool matches(const PacketLogEntry &entry) const;
};

/// How often one packet type arrived.
struct PacketTypeCount {
  quint64 count = 0;
  quint64 countAtLastRate = 0;
  double perSecond = 0;
};

class PacketLogModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column { TimeColumn, RobotColumn, DirectionColumn, TypeColumn, NameColumn, FieldsColumn, RawColumn, ColumnCount };

  explicit PacketLogModel(std::size_t capacity = 20000, QObject *parent = nullptr);

  /// Stores an entry; it becomes visible at the next sync(). Counts update at once.
  void append(PacketLogEntry entry);
  /// Moves the stored entries into the view, dropping the oldest beyond the capacity.
  void sync();
  void setFilter(PacketLogFilter filter);
  const PacketLogFilter &filter() const { return filter_; }
  /// Recomputes the per-type rates over the time since the last call.
  void updateRates(double elapsedSeconds);
  void clear();

  std::size_t capacity() const { return capacity_; }
  /// How many entries the log keeps (at least 1); the oldest beyond it are dropped now.
  void setCapacity(std::size_t capacity);
  /// Entries held: at most the capacity once synced; while the view is held (paused),
  /// the shown entries plus at most `capacity` newer ones.
  std::size_t storedCount() const { return entries_.size() + incoming_.size(); }
  quint64 totalAppended() const { return totalAppended_; }
  const QMap<QString, PacketTypeCount> &typeCounts() const { return typeCounts_; }
  const QSet<int> &robotsSeen() const { return robotsSeen_; }
  /// The entry shown in a row (after filtering), or null.
  const PacketLogEntry *entryAt(int row) const;

  int rowCount(const QModelIndex &parent = {}) const override;
  int columnCount(const QModelIndex &parent = {}) const override;
  QVariant data(const QModelIndex &index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

 private:
  /// Forgets the oldest `drop` synced entries and their rows.
  void dropOldest(std::size_t drop);

  std::size_t capacity_;
  std::deque<PacketLogEntry> entries_;   ///< synced; entries_[0] has sequence number firstSeq_
  std::deque<PacketLogEntry> incoming_;  ///< appended since the last sync
  quint64 firstSeq_ = 0;
  std::deque<quint64> visible_;  ///< sequence numbers of the rows that pass the filter
  PacketLogFilter filter_;
  QMap<QString, PacketTypeCount> typeCounts_;
  QSet<int> robotsSeen_;
  quint64 totalAppended_ = 0;
};

}  // namespace cairn::widgets
