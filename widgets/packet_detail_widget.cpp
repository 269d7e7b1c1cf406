#include "widgets/packet_detail_widget.h"

#include "protocol/packet.h"
#include "protocol/payload_codec.h"

#include <QDateTime>
#include <QFontDatabase>
#include <QHeaderView>
#include <QLabel>
#include <QPlainTextEdit>
#include <QSplitter>
#include <QStringList>
#include <QTextBlock>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <span>

namespace cairn::widgets {

namespace {
// "0000  " before each line of bytes: the offset of its first byte.
constexpr int kOffsetChars = 6;
// The payload starts after the header, dst, size, src and type bytes (docs/protocol.md).
constexpr int kPayloadStart = int(frame::kTypeOffset) + 1;

QString runsText(const QList<QPair<int, int>> &runs) {
  if (runs.isEmpty()) return {};
  const int first = runs.front().first, last = runs.back().second - 1;
  QString text = first == last ? QString::number(first) : QStringLiteral("%1–%2").arg(first).arg(last);
  if (runs.size() > 1) text += QObject::tr(" (%1 runs)").arg(runs.size());
  return text;
}
}  // namespace

PacketDetailWidget::PacketDetailWidget(QWidget *parent) : QWidget(parent) {
  header_ = new QLabel(this);
  header_->setObjectName(QStringLiteral("packetDetailHeader"));
  header_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  header_->setText(tr("choose a packet in the table or the tree"));
  fields_ = new QTreeWidget(this);
  fields_->setObjectName(QStringLiteral("packetDetailFields"));
  fields_->setColumnCount(ColumnCount);
  fields_->setHeaderLabels({tr("Field"), tr("Value"), tr("Bytes")});
  fields_->setRootIsDecorated(false);
  fields_->setUniformRowHeights(true);
  fields_->header()->setSectionResizeMode(FieldColumn, QHeaderView::ResizeToContents);
  fields_->header()->setSectionResizeMode(ValueColumn, QHeaderView::Stretch);
  fields_->header()->setSectionResizeMode(BytesColumn, QHeaderView::ResizeToContents);
  fields_->header()->setStretchLastSection(false);
  bytes_ = new QPlainTextEdit(this);
  bytes_->setObjectName(QStringLiteral("packetDetailBytes"));
  bytes_->setReadOnly(true);
  bytes_->setLineWrapMode(QPlainTextEdit::NoWrap);
  bytes_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  bytes_->setToolTip(tr("The frame's bytes in hex, 16 a line after their offset; click a byte to pick its field"));
  // Wide enough for a whole line of bytes.
  bytes_->setMinimumWidth(bytes_->fontMetrics().horizontalAdvance(QLatin1Char('0')) * (kOffsetChars + 3 * kBytesPerLine + 2));
  auto *split = new QSplitter(Qt::Horizontal, this);
  split->addWidget(fields_);
  split->addWidget(bytes_);
  split->setStretchFactor(0, 1);
  split->setStretchFactor(1, 1);
  auto *layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(header_);
  layout->addWidget(split, 1);
  connect(fields_, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem *item) {
    const int row = item ? fields_->indexOfTopLevelItem(item) : -1;
    highlight(row >= 0 && row < rows_.size() ? rows_[row].runs : QList<QPair<int, int>>{});
  });
  connect(bytes_, &QPlainTextEdit::cursorPositionChanged, this, &PacketDetailWidget::pickFieldAtCursor);
}

int PacketDetailWidget::characterOf(int index) {
  // Each line: the offset, "XX " per byte (the last line without its last space), a newline.
  const int line = index / kBytesPerLine, column = index % kBytesPerLine;
  return line * (kOffsetChars + 3 * kBytesPerLine + 1) + kOffsetChars + 3 * column;
}

void PacketDetailWidget::clear() {
  rows_.clear();
  frame_.clear();
  highlighted_.clear();
  headerText_.clear();
  header_->setText(tr("choose a packet in the table or the tree"));
  fields_->clear();
  bytes_->clear();
}

void PacketDetailWidget::showEntry(const PacketLogEntry &e) {
  clear();
  headerText_ = QStringLiteral("%1  %2  %3  %4")
                    .arg(QDateTime::fromMSecsSinceEpoch(e.timeMs).toString(QStringLiteral("HH:mm:ss.zzz")), e.directionText(),
                         e.robot >= 0 ? tr("robot %1").arg(e.robot) : e.link, e.name);
  if (e.type >= 0) headerText_ += tr("  type 0x%1").arg(e.type, 2, 16, QLatin1Char('0'));
  header_->setText(headerText_);
  frame_ = QByteArray::fromHex(e.rawHex.toLatin1());
  const int n = int(frame_.size());
  const bool whole = n >= int(frame::kOverheadBytes);
  if (whole) {
    rows_ << Row{tr("header"), QString::fromLatin1(frame_.left(2).toHex(' ').toUpper()), {{0, 2}}};
    rows_ << Row{tr("dst"), QString::number(quint8(frame_[int(frame::kDstOffset)])), {{2, 3}}};
    rows_ << Row{tr("size"), tr("%1 (src, type and payload)").arg(quint8(frame_[int(frame::kSizeOffset)])), {{3, 4}}};
    rows_ << Row{tr("src"), QString::number(quint8(frame_[int(frame::kSrcOffset)])), {{4, 5}}};
    rows_ << Row{
        tr("type"), QStringLiteral("0x%1").arg(quint8(frame_[int(frame::kTypeOffset)]), 2, 16, QLatin1Char('0')), {{5, 6}}};
  }
  if (e.packetLayout && !e.payload.isEmpty()) {
    std::vector<FieldBytes> where;
    const auto *p = reinterpret_cast<const uint8_t *>(e.payload.constData());
    const DecodedPayload decoded =
        decodePayload(*e.packetLayout, std::span<const uint8_t>(p, std::size_t(e.payload.size())), &where);
    for (std::size_t i = 0; i < decoded.fields.size(); ++i) {
      Row row{QString::fromStdString(decoded.fields[i].name), fieldValueText(decoded.fields[i]), {}};
      for (const FieldBytes &b : where)
        if (b.field == i) row.runs << QPair<int, int>(kPayloadStart + int(b.begin), kPayloadStart + int(b.end));
      rows_ << row;
    }
  } else if (!e.fields.isEmpty()) {
    rows_ << Row{tr("payload"), e.fields, whole ? QList<QPair<int, int>>{{kPayloadStart, n - 1}} : QList<QPair<int, int>>{}};
  }
  if (whole)
    rows_ << Row{tr("checksum"), QStringLiteral("0x%1").arg(quint8(frame_[n - 1]), 2, 16, QLatin1Char('0')), {{n - 1, n}}};

  for (const Row &row : rows_) {
    auto *item = new QTreeWidgetItem(fields_, {row.field, row.value, runsText(row.runs)});
    item->setToolTip(ValueColumn, row.value);
  }
  QString text;
  for (int i = 0; i < n; i += kBytesPerLine) {
    if (i > 0) text += QLatin1Char('\n');
    text += QStringLiteral("%1  ").arg(i, 4, 16, QLatin1Char('0'));
    text += QString::fromLatin1(frame_.mid(i, kBytesPerLine).toHex(' ').toUpper());
    if (i + kBytesPerLine < n) text += QLatin1Char(' ');  // every line the same width, so characterOf holds
  }
  const QSignalBlocker block(bytes_);
  bytes_->setPlainText(text);
}

QString PacketDetailWidget::text() const {
  QString out = headerText_ + QLatin1Char('\n');
  for (const Row &row : rows_) out += QStringLiteral("  %1 = %2\n").arg(row.field, row.value);
  if (!frame_.isEmpty()) out += tr("raw: %1").arg(QString::fromLatin1(frame_.toHex(' ').toUpper()));
  return out;
}

bool PacketDetailWidget::selectField(const QString &field) {
  for (int i = 0; i < rows_.size(); ++i)
    if (rows_[i].field == field) {
      fields_->setCurrentItem(fields_->topLevelItem(i));
      return true;
    }
  return false;
}

void PacketDetailWidget::highlight(const QList<QPair<int, int>> &runs) {
  highlighted_ = runs;
  QList<QTextEdit::ExtraSelection> marks;
  const QColor colour = palette().color(QPalette::Highlight).lighter(150);
  for (const auto &[begin, end] : runs)
    for (int i = begin; i < end && i < frame_.size(); ++i) {
      // One mark per byte: a run may span lines, and the offsets between them stay plain.
      QTextEdit::ExtraSelection mark;
      mark.cursor = QTextCursor(bytes_->document());
      mark.cursor.setPosition(characterOf(i));
      mark.cursor.setPosition(characterOf(i) + 2, QTextCursor::KeepAnchor);
      mark.format.setBackground(colour);
      marks << mark;
    }
  bytes_->setExtraSelections(marks);
  if (!runs.isEmpty()) {
    // Bring the field's first byte into view without moving the operator's selection.
    QTextCursor c(bytes_->document());
    c.setPosition(characterOf(runs.front().first));
    const QSignalBlocker block(bytes_);
    const QTextCursor keep = bytes_->textCursor();
    bytes_->setTextCursor(c);
    bytes_->ensureCursorVisible();
    bytes_->setTextCursor(keep);
  }
}

void PacketDetailWidget::pickFieldAtCursor() {
  const QTextCursor c = bytes_->textCursor();
  const int line = c.blockNumber(), column = c.positionInBlock() - kOffsetChars;
  if (column < 0) return;
  const int index = line * kBytesPerLine + column / 3;
  if (index >= frame_.size()) return;
  for (int i = 0; i < rows_.size(); ++i)
    for (const auto &[begin, end] : rows_[i].runs)
      if (index >= begin && index < end) {
        fields_->setCurrentItem(fields_->topLevelItem(i));
        return;
      }
}

}  // namespace cairn::widgets
