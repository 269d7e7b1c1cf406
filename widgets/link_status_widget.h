#pragma once
// The "Links" tab: one row per link with its URI, state and why, traffic and the
// rejected frames by reason. Rows are upserted by link name from the owner's timer.

#include "links/link.h"

#include <QWidget>

class QTableWidget;

namespace cairn::widgets {

class LinkStatusWidget : public QWidget {
  Q_OBJECT
 public:
  enum Column {
    NameColumn,
    UriColumn,
    StateColumn,
    ReasonColumn,
    BytesInColumn,
    BytesOutColumn,
    PacketsInColumn,
    PacketsOutColumn,
    RejectedColumn,
    RateColumn,
    ReconnectsColumn,
    ColumnCount
  };

  explicit LinkStatusWidget(QWidget *parent = nullptr);

  void showLink(const LinkSettings &settings, LinkState state, const QString &reason, const LinkStatistics &stats);
  void removeLink(const QString &name);
  int rowCount() const;
  QString cellText(int row, Column column) const;

  /// "bad_checksum 2, garbage 5 (31 B)"; "none" when nothing was rejected.
  static QString rejectionsText(const FramerStats &stats);

 private:
  int rowOf(const QString &name) const;
  void setCell(int row, Column column, const QString &text);

  QTableWidget *table_ = nullptr;
};

}  // namespace cairn::widgets
