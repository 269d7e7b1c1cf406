#include "widgets/center/map_pair_table_widget.h"

namespace cairn::widgets {

MapPairTableWidget::MapPairTableWidget(QWidget *parent)
    : StatusTable({tr("Maps"), tr("Status"), tr("Walls"), tr("2nd walls"), tr("2nd hypothesis"), tr("Reason")}, parent) {}

void MapPairTableWidget::showPairs(const QList<MapPairRow> &pairs) {
  QList<QStringList> rows;
  for (const MapPairRow &p : pairs)
    rows << QStringList{p.pair, p.status, QString::number(p.walls), p.secondWalls ? QString::number(p.secondWalls) : QString(),
                        p.second, p.reason};
  setRows(rows);
}

}  // namespace cairn::widgets
