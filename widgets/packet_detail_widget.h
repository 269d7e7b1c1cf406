#pragma once
// The packet debugger's detail pane, as Wireshark users expect: the chosen packet's fields
// (frame header, payload fields, checksum) in a table beside its raw bytes; picking a field
// highlights its bytes, clicking a byte picks its field. The payload is decoded again here
// (with decodePayload's byte runs), only for the packet shown.

#include "widgets/packet_log_entry.h"

#include <QList>
#include <QPair>
#include <QWidget>

class QLabel;
class QPlainTextEdit;
class QTreeWidget;

namespace cairn::widgets {

class PacketDetailWidget : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kBytesPerLine = 16;
  enum Column { FieldColumn, ValueColumn, BytesColumn, ColumnCount };

  explicit PacketDetailWidget(QWidget *parent = nullptr);

  void showEntry(const PacketLogEntry &entry);
  void clear();

  /// The pane as text: the header line, one field a line, "raw: 2A 2A …".
  QString text() const;
  /// Picks the row of `field` ("dst", "heading", "ranges", …); false when there is none.
  bool selectField(const QString &field);
  /// The frame's byte indices highlighted now, as [begin, end) runs.
  QList<QPair<int, int>> highlightedBytes() const { return highlighted_; }
  QTreeWidget *fieldTable() const { return fields_; }
  QPlainTextEdit *bytesView() const { return bytes_; }

 private:
  struct Row {
    QString field;
    QString value;
    QList<QPair<int, int>> runs;  ///< frame byte indices
  };
  void highlight(const QList<QPair<int, int>> &runs);
  void pickFieldAtCursor();
  /// The character where frame byte `index` starts in the bytes view.
  static int characterOf(int index);

  QLabel *header_ = nullptr;
  QTreeWidget *fields_ = nullptr;
  QPlainTextEdit *bytes_ = nullptr;
  QList<Row> rows_;
  QByteArray frame_;
  QString headerText_;
  QList<QPair<int, int>> highlighted_;
};

}  // namespace cairn::widgets
