#pragma once
// What the center's read-only tables share: a QTableWidget of text rows, refilled in place
// (items kept, so a refresh every quarter second neither flickers nor loses the selection).
// Thread affinity: the GUI thread.

#include <QStringList>
#include <QTableWidget>

namespace cairn::widgets {

class StatusTable : public QTableWidget {
  Q_OBJECT
 public:
  StatusTable(const QStringList &headers, QWidget *parent = nullptr);
  /// One row per entry, one cell per header; a shorter row leaves the rest empty.
  void setRows(const QList<QStringList> &rows);
  /// The text of a cell ("" outside the table).
  QString cell(int row, int column) const;
};

}  // namespace cairn::widgets
