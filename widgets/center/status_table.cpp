#include "widgets/center/status_table.h"

#include <QHeaderView>

namespace cairn::widgets {

StatusTable::StatusTable(const QStringList &headers, QWidget *parent) : QTableWidget(0, int(headers.size()), parent) {
  setHorizontalHeaderLabels(headers);
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  setSelectionBehavior(QAbstractItemView::SelectRows);
  verticalHeader()->setVisible(false);
  verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 6);
  horizontalHeader()->setStretchLastSection(true);
  // The last column (a reason, a status) takes the room; the others fit their text.
  for (int c = 0; c + 1 < columnCount(); ++c) horizontalHeader()->setSectionResizeMode(c, QHeaderView::ResizeToContents);
  setWordWrap(false);
}

void StatusTable::setRows(const QList<QStringList> &rows) {
  setRowCount(int(rows.size()));
  for (int r = 0; r < rows.size(); ++r)
    for (int c = 0; c < columnCount(); ++c) {
      const QString text = c < rows[r].size() ? rows[r][c] : QString();
      QTableWidgetItem *it = item(r, c);
      if (!it) setItem(r, c, it = new QTableWidgetItem);
      if (it->text() != text) {
        it->setText(text);
        it->setToolTip(text);  // reasons are long: the whole sentence on hover
      }
    }
}

QString StatusTable::cell(int row, int column) const {
  const QTableWidgetItem *it = item(row, column);
  return it ? it->text() : QString();
}

}  // namespace cairn::widgets
