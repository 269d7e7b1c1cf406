#pragma once
// The wizard's protocol layout editor: the packets (type, direction, name) on the left,
// the selected packet's fields as a table on the right, the layout's name and version
// above. Every edit goes into a LayoutTable and is checked by the layout parser; the
// message, with the packet and field named, shows under the tables.

#include "fleet/layout_table.h"

#include <QWidget>

class QLabel;
class QLineEdit;
class QSpinBox;
class QTableWidget;

namespace cairn::widgets {

class LayoutEditorWidget : public QWidget {
  Q_OBJECT
 public:
  enum FieldColumn { NameCol, TypeCol, ScaleCol, UnitCol, MinCol, MaxCol, CountCol, EnumCol, DescriptionCol, FieldColumnCount };

  explicit LayoutEditorWidget(QWidget *parent = nullptr);

  /// Shows a layout file; returns the parser's message when it does not parse (nothing changes then).
  QString setLayoutJson(const QByteArray &json);
  QByteArray layoutJson() const { return table_.toJson(); }
  const LayoutTable &table() const { return table_; }
  /// The last check: the parsed layout or the message.
  const LayoutLoadResult &result() const { return result_; }
  QString problemText() const;

  /// Shows a packet's fields by its name; false when there is none.
  bool selectPacket(const QString &name);
  QTableWidget *packetTable() const { return packets_; }
  QTableWidget *fieldTable() const { return fields_; }

 signals:
  void changed();

 private:
  void showPackets();
  void showFields();
  void fieldEdited(int row, int column);
  void packetEdited(int row, int column);
  void check();

  LayoutTable table_;
  LayoutLoadResult result_;
  int current_ = -1;
  bool filling_ = false;
  QLineEdit *name_ = nullptr;
  QSpinBox *version_ = nullptr;
  QTableWidget *packets_ = nullptr;
  QTableWidget *fields_ = nullptr;
  QLabel *problem_ = nullptr;
};

}  // namespace cairn::widgets
