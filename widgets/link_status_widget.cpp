#include "widgets/link_status_widget.h"

#include <QBrush>
#include <QColor>
#include <QHeaderView>
#include <QLocale>
#include <QStringList>
#include <QTableWidget>
#include <QVBoxLayout>

namespace cairn::widgets {

namespace {
QString bytesText(quint64 bytes) { return QLocale::system().formattedDataSize(static_cast<qint64>(bytes), 1); }

QColor stateColour(LinkState state) {
  switch (state) {
    case LinkState::Up: return QColor(0x20, 0x80, 0x20);
    case LinkState::Connecting: return QColor(0xB3, 0x80, 0x00);
    case LinkState::Lost: return QColor(0xC0, 0x10, 0x10);
    case LinkState::Closed: return QColor(0x70, 0x70, 0x70);
  }
  return {};
}
}  // namespace

LinkStatusWidget::LinkStatusWidget(QWidget *parent) : QWidget(parent) {
  table_ = new QTableWidget(0, ColumnCount, this);
  table_->setObjectName(QStringLiteral("linkTable"));
  table_->setHorizontalHeaderLabels({tr("Link"), tr("URI"), tr("State"), tr("Reason"), tr("Bytes in"), tr("Bytes out"),
                                     tr("Packets in"), tr("Packets out"), tr("Rejected"), tr("Rate"), tr("Reconnects")});
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->verticalHeader()->hide();
  table_->setWordWrap(false);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(ReasonColumn, QHeaderView::Stretch);
  auto *layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(table_);
}

QString LinkStatusWidget::rejectionsText(const FramerStats &stats) {
  QStringList parts;
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    const auto reason = static_cast<RejectReason>(i);
    const quint64 n = stats.rejected[i];
    if (n == 0) continue;
    QString part = QStringLiteral("%1 %2")
                       .arg(QString::fromUtf8(toString(reason).data(), static_cast<qsizetype>(toString(reason).size())))
                       .arg(n);
    if (reason == RejectReason::Garbage) part += QStringLiteral(" (%1 B)").arg(stats.garbageBytes);
    parts << part;
  }
  return parts.isEmpty() ? QStringLiteral("none") : parts.join(QStringLiteral(", "));
}

int LinkStatusWidget::rowOf(const QString &name) const {
  for (int row = 0; row < table_->rowCount(); ++row)
    if (table_->item(row, NameColumn)->text() == name) return row;
  return -1;
}

void LinkStatusWidget::setCell(int row, Column column, const QString &text) {
  QTableWidgetItem *item = table_->item(row, column);
  if (!item) {
    item = new QTableWidgetItem;
    if (column >= BytesInColumn && column != RejectedColumn) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    table_->setItem(row, column, item);
  }
  if (item->text() != text) item->setText(text);
}

void LinkStatusWidget::showLink(const LinkSettings &settings, LinkState state, const QString &reason,
                                const LinkStatistics &stats) {
  int row = rowOf(settings.name);
  if (row < 0) {
    row = table_->rowCount();
    table_->insertRow(row);
    setCell(row, NameColumn, settings.name);
  }
  setCell(row, UriColumn, settings.uri());
  setCell(row, StateColumn, toString(state));
  table_->item(row, StateColumn)->setForeground(QBrush(stateColour(state)));
  setCell(row, ReasonColumn, reason);
  table_->item(row, ReasonColumn)->setToolTip(reason);
  setCell(row, BytesInColumn, bytesText(stats.bytesIn));
  setCell(row, BytesOutColumn, bytesText(stats.bytesOut));
  setCell(row, PacketsInColumn, QString::number(stats.framer.packets));
  setCell(row, PacketsOutColumn, QString::number(stats.packetsOut));
  setCell(row, RejectedColumn, rejectionsText(stats.framer));
  setCell(
      row, RateColumn,
      tr("%1 pkt/s, %2/s").arg(stats.packetsInPerSecond, 0, 'f', 1).arg(bytesText(static_cast<quint64>(stats.bytesInPerSecond))));
  setCell(row, ReconnectsColumn, QString::number(stats.reconnects));
}

void LinkStatusWidget::removeLink(const QString &name) {
  const int row = rowOf(name);
  if (row >= 0) table_->removeRow(row);
}

int LinkStatusWidget::rowCount() const { return table_->rowCount(); }

QString LinkStatusWidget::cellText(int row, Column column) const {
  const QTableWidgetItem *item = table_->item(row, column);
  return item ? item->text() : QString();
}

}  // namespace cairn::widgets
