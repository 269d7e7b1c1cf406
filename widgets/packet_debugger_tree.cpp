#include "widgets/packet_debugger_tree.h"

#include <QDateTime>
#include <QFont>
#include <QHeaderView>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace cairn::widgets {

namespace {
constexpr qint64 kRateIntervalMs = 1000;
constexpr int kEntryRole = Qt::UserRole + 1;  // children: index into the type's recent packets
QString timeText(qint64 ms) { return QDateTime::fromMSecsSinceEpoch(ms).toString(QStringLiteral("HH:mm:ss.zzz")); }
// Group keys sort robots (by ID) before the links' rejected frames; the first letter only orders.
QString displayName(const QString &groupKey) { return groupKey.mid(1).simplified(); }
}  // namespace

PacketTreeWidget::PacketTreeWidget(QWidget *parent) : QWidget(parent) {
  tree_ = new QTreeWidget(this);
  tree_->setObjectName(QStringLiteral("packetTree"));
  tree_->setColumnCount(ColumnCount);
  tree_->setHeaderLabels({tr("Robot / packet type / packet"), tr("Count"), tr("Rate /s")});
  tree_->setUniformRowHeights(true);
  tree_->header()->setStretchLastSection(false);
  tree_->header()->setSectionResizeMode(NameColumn, QHeaderView::Stretch);
  const int digit = fontMetrics().horizontalAdvance(QLatin1Char('0'));
  tree_->setColumnWidth(CountColumn, digit * 7);
  tree_->setColumnWidth(RateColumn, digit * 7);
  auto *layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(tree_);
  connect(tree_, &QTreeWidget::itemExpanded, this, [this](QTreeWidgetItem *) { refresh(QDateTime::currentMSecsSinceEpoch()); });
  connect(tree_, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem *item) {
    if (!item || !item->parent() || !item->parent()->parent()) return;
    const QString group = item->parent()->parent()->data(NameColumn, Qt::UserRole).toString();
    const QString type = item->parent()->data(NameColumn, Qt::UserRole).toString();
    const auto g = groups_.constFind(group);
    if (g == groups_.constEnd()) return;
    const auto t = g->types.constFind(type);
    const int index = item->data(NameColumn, kEntryRole).toInt();
    if (t != g->types.constEnd() && index >= 0 && std::size_t(index) < t->recent.size())
      emit entrySelected(t->recent[std::size_t(index)]);
  });
}

QString PacketTreeWidget::groupKey(const PacketLogEntry &e) {
  if (e.kind == PacketLogEntry::Kind::Rejection) return QStringLiteral("ZRejected on %1").arg(e.link);
  return QStringLiteral("ARobot %1").arg(e.robot, 3, 10, QLatin1Char(' '));  // padded: robots sort by ID
}

QString PacketTreeWidget::typeKey(const PacketLogEntry &e) {
  if (e.kind == PacketLogEntry::Kind::Rejection) return e.name.mid(e.name.indexOf(QLatin1Char(':')) + 2);  // the reason
  return e.directionText() + QLatin1Char(' ') + e.typeKey();
}

void PacketTreeWidget::add(const PacketLogEntry &entry) {
  const QString gk = groupKey(entry);
  Group &g = groups_[gk];
  g.robot = entry.robot;
  auto it = g.types.find(typeKey(entry));
  if (it == g.types.end()) {
    it = g.types.insert(typeKey(entry), TypeNode{});
    structureDirty_ = true;
  }
  ++it->count;
  it->lastMs = entry.timeMs;
  it->recent.push_back(entry);
  if (it->recent.size() > kPacketsPerType) it->recent.pop_front();
}

void PacketTreeWidget::setFilter(const PacketLogFilter &filter) {
  filter_ = filter;
  structureDirty_ = true;
  for (Group &g : groups_)
    for (TypeNode &t : g.types) t.shownCount = ~quint64(0);
  refresh(QDateTime::currentMSecsSinceEpoch());
}

void PacketTreeWidget::clear() {
  groups_.clear();
  tree_->clear();
  structureDirty_ = true;
}

bool PacketTreeWidget::groupVisible(const Group &g) const { return filter_.robot < 0 || g.robot == filter_.robot; }

void PacketTreeWidget::rebuild() {
  // Keeps the items that exist (their expansion stays); adds new ones in key order.
  for (auto gi = groups_.begin(); gi != groups_.end(); ++gi) {
    Group &g = *gi;
    if (!g.item) {
      g.item = new QTreeWidgetItem;
      g.item->setData(NameColumn, Qt::UserRole, gi.key());
      QFont bold = g.item->font(NameColumn);
      bold.setBold(true);
      g.item->setFont(NameColumn, bold);
      const int at = int(std::distance(groups_.begin(), gi));
      tree_->insertTopLevelItem(std::min(at, tree_->topLevelItemCount()), g.item);
      g.item->setExpanded(true);
    }
    int row = 0;
    for (auto ti = g.types.begin(); ti != g.types.end(); ++ti, ++row) {
      if (ti->item) continue;
      ti->item = new QTreeWidgetItem;
      ti->item->setData(NameColumn, Qt::UserRole, ti.key());
      ti->item->setText(NameColumn, ti.key());
      ti->item->setChildIndicatorPolicy(QTreeWidgetItem::ShowIndicator);
      for (int c = CountColumn; c < ColumnCount; ++c) ti->item->setTextAlignment(c, Qt::AlignRight | Qt::AlignVCenter);
      g.item->insertChild(std::min(row, g.item->childCount()), ti->item);
    }
  }
}

void PacketTreeWidget::refresh(qint64 nowMs) {
  if (structureDirty_) {
    rebuild();
    structureDirty_ = false;
  }
  const bool rates = lastRateMs_ == 0 || nowMs - lastRateMs_ >= kRateIntervalMs;
  const double elapsed = lastRateMs_ ? (nowMs - lastRateMs_) / 1000.0 : 0;
  if (rates) lastRateMs_ = nowMs;
  for (auto gi = groups_.begin(); gi != groups_.end(); ++gi) {
    Group &g = *gi;
    g.item->setHidden(!groupVisible(g));
    quint64 total = 0;
    for (auto ti = g.types.begin(); ti != g.types.end(); ++ti) {
      TypeNode &t = *ti;
      total += t.count;
      if (rates && elapsed > 0) {
        t.perSecond = double(t.count - t.countAtRate) / elapsed;
        t.countAtRate = t.count;
      } else if (rates) {
        t.countAtRate = t.count;
      }
      // The direction and text filters pick packets; a type with none that match is hidden.
      PacketLogFilter f = filter_;
      f.robot = -1;
      bool any = false;
      for (const PacketLogEntry &e : t.recent) any = any || f.matches(e);
      t.item->setHidden(!any);
      const QString values[] = {QString::number(t.count), QString::number(t.perSecond, 'f', 1)};
      const QString tip = tr("last at %1").arg(timeText(t.lastMs));
      if (t.item->toolTip(NameColumn) != tip) t.item->setToolTip(NameColumn, tip);
      for (int c = CountColumn; c < ColumnCount; ++c)
        if (t.item->text(c) != values[c - CountColumn]) t.item->setText(c, values[c - CountColumn]);
      if (!t.item->isExpanded() || t.shownCount == t.count) continue;
      // Expanded: the newest packets first, as many as are kept.
      t.shownCount = t.count;
      QList<QTreeWidgetItem *> children;
      for (int i = int(t.recent.size()) - 1; i >= 0; --i) {
        const PacketLogEntry &e = t.recent[std::size_t(i)];
        if (!f.matches(e)) continue;
        auto *child = new QTreeWidgetItem;
        child->setText(NameColumn, timeText(e.timeMs) + QStringLiteral("  ") + e.fields);
        child->setToolTip(NameColumn, e.rawHex.isEmpty() ? e.fields : e.fields + QLatin1Char('\n') + e.rawHex);
        child->setData(NameColumn, kEntryRole, i);
        children << child;
      }
      qDeleteAll(t.item->takeChildren());
      t.item->addChildren(children);
    }
    const QString title = QStringLiteral("%1 — %2 packets").arg(displayName(gi.key())).arg(total);
    if (g.item->text(NameColumn) != title) g.item->setText(NameColumn, title);
  }
}

QStringList PacketTreeWidget::groupNames() const {
  QStringList names;
  for (auto it = groups_.cbegin(); it != groups_.cend(); ++it) names << displayName(it.key());
  return names;
}

QStringList PacketTreeWidget::typeNames(const QString &group) const {
  for (auto it = groups_.cbegin(); it != groups_.cend(); ++it)
    if (displayName(it.key()) == group) return it->types.keys();
  return {};
}

quint64 PacketTreeWidget::count(const QString &group, const QString &type) const {
  for (auto it = groups_.cbegin(); it != groups_.cend(); ++it)
    if (displayName(it.key()) == group) return it->types.value(type).count;
  return 0;
}

double PacketTreeWidget::rate(const QString &group, const QString &type) const {
  for (auto it = groups_.cbegin(); it != groups_.cend(); ++it)
    if (displayName(it.key()) == group) return it->types.value(type).perSecond;
  return 0;
}

}  // namespace cairn::widgets
