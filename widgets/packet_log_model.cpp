#include "widgets/packet_log_model.h"

#include <QBrush>
#include <QColor>
#include <QDateTime>

#include <algorithm>
#include <vector>

namespace cairn::widgets {

bool PacketLogFilter::matches(const PacketLogEntry &entry) const {
  if (robot >= 0 && entry.robot != robot) return false;
  if (!nameContains.isEmpty() && !entry.typeKey().contains(nameContains, Qt::CaseInsensitive)) return false;
  using Kind = PacketLogEntry::Kind;
  switch (direction) {
    case Direction::Any: break;
    case Direction::In:
      if (entry.kind != Kind::Report && entry.kind != Kind::DecodeFailure) return false;
      break;
    case Direction::Out:
      if (entry.kind != Kind::Command) return false;
      break;
    case Direction::Rejected:
      if (entry.kind != Kind::Rejection && entry.kind != Kind::DecodeFailure) return false;
      break;
  }
  if (!textContains.isEmpty() && !entry.fields.contains(textContains, Qt::CaseInsensitive) &&
      !entry.rawHex.contains(textContains, Qt::CaseInsensitive) && !entry.name.contains(textContains, Qt::CaseInsensitive))
    return false;
  return true;
}

PacketLogModel::PacketLogModel(std::size_t capacity, QObject *parent)
    : QAbstractTableModel(parent), capacity_(std::max<std::size_t>(1, capacity)) {}

void PacketLogModel::append(PacketLogEntry entry) {
  ++totalAppended_;
  PacketTypeCount &count = typeCounts_[entry.typeKey()];
  ++count.count;
  if (entry.robot >= 0) robotsSeen_.insert(entry.robot);
  incoming_.push_back(std::move(entry));
  if (incoming_.size() > capacity_) incoming_.pop_front();  // paused for long: keep the newest only
}

void PacketLogModel::sync() {
  if (incoming_.empty()) return;
  const std::size_t total = entries_.size() + incoming_.size();
  dropOldest(std::min(total > capacity_ ? total - capacity_ : 0, entries_.size()));
  std::vector<quint64> added;
  for (PacketLogEntry &entry : incoming_) {
    const quint64 seq = firstSeq_ + entries_.size();
    if (filter_.matches(entry)) added.push_back(seq);
    entries_.push_back(std::move(entry));
  }
  incoming_.clear();
  if (added.empty()) return;
  const int first = static_cast<int>(visible_.size());
  beginInsertRows({}, first, first + static_cast<int>(added.size()) - 1);
  visible_.insert(visible_.end(), added.begin(), added.end());
  endInsertRows();
}

void PacketLogModel::dropOldest(std::size_t drop) {
  if (drop == 0) return;
  // One removal of the oldest rows, however many: the view is told once.
  const quint64 newFirst = firstSeq_ + drop;
  std::size_t rows = 0;
  while (rows < visible_.size() && visible_[rows] < newFirst) ++rows;
  if (rows > 0) {
    beginRemoveRows({}, 0, static_cast<int>(rows) - 1);
    visible_.erase(visible_.begin(), visible_.begin() + static_cast<std::ptrdiff_t>(rows));
    endRemoveRows();
  }
  entries_.erase(entries_.begin(), entries_.begin() + static_cast<std::ptrdiff_t>(drop));
  firstSeq_ = newFirst;
}

void PacketLogModel::setCapacity(std::size_t capacity) {
  capacity_ = std::max<std::size_t>(1, capacity);
  while (incoming_.size() > capacity_) incoming_.pop_front();
  if (entries_.size() > capacity_) dropOldest(entries_.size() - capacity_);
}

void PacketLogModel::setFilter(PacketLogFilter filter) {
  beginResetModel();
  filter_ = std::move(filter);
  visible_.clear();
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (filter_.matches(entries_[i])) visible_.push_back(firstSeq_ + i);
  endResetModel();
}

void PacketLogModel::updateRates(double elapsedSeconds) {
  if (elapsedSeconds <= 0) return;
  for (PacketTypeCount &count : typeCounts_) {
    count.perSecond = static_cast<double>(count.count - count.countAtLastRate) / elapsedSeconds;
    count.countAtLastRate = count.count;
  }
}

void PacketLogModel::clear() {
  beginResetModel();
  entries_.clear();
  incoming_.clear();
  visible_.clear();
  firstSeq_ = 0;
  typeCounts_.clear();
  robotsSeen_.clear();
  totalAppended_ = 0;
  endResetModel();
}

const PacketLogEntry *PacketLogModel::entryAt(int row) const {
  if (row < 0 || static_cast<std::size_t>(row) >= visible_.size()) return nullptr;
  return &entries_[visible_[static_cast<std::size_t>(row)] - firstSeq_];
}

int PacketLogModel::rowCount(const QModelIndex &parent) const { return parent.isValid() ? 0 : static_cast<int>(visible_.size()); }

int PacketLogModel::columnCount(const QModelIndex &parent) const { return parent.isValid() ? 0 : ColumnCount; }

QVariant PacketLogModel::data(const QModelIndex &index, int role) const {
  const PacketLogEntry *e = entryAt(index.row());
  if (!e) return {};
  if (role == Qt::ForegroundRole && e->kind == PacketLogEntry::Kind::Command) return QBrush(QColor(0x10, 0x50, 0xA0));
  if (role == Qt::ForegroundRole && e->kind != PacketLogEntry::Kind::Report) return QBrush(QColor(0xB0, 0x20, 0x20));
  if (role == Qt::ToolTipRole && index.column() >= FieldsColumn) return index.column() == FieldsColumn ? e->fields : e->rawHex;
  if (role != Qt::DisplayRole) return {};
  switch (index.column()) {
    case TimeColumn: return QDateTime::fromMSecsSinceEpoch(e->timeMs).toString(QStringLiteral("HH:mm:ss.zzz"));
    case RobotColumn: return e->robot >= 0 ? QString::number(e->robot) : e->link;
    case DirectionColumn: return e->directionText();
    case TypeColumn: return e->type >= 0 ? QStringLiteral("0x%1").arg(e->type, 2, 16, QLatin1Char('0')) : QString();
    case NameColumn: return e->name;
    case FieldsColumn: return e->fields;
    case RawColumn: return e->rawHex;
    default: return {};
  }
}

QVariant PacketLogModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  switch (section) {
    case TimeColumn: return tr("Time");
    case RobotColumn: return tr("Robot");
    case DirectionColumn: return tr("Dir");
    case TypeColumn: return tr("Type");
    case NameColumn: return tr("Packet");
    case FieldsColumn: return tr("Fields");
    case RawColumn: return tr("Raw frame");
    default: return {};
  }
}

}  // namespace cairn::widgets
