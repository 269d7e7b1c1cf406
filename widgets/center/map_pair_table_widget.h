#pragma once
// The fusion state of each pair of local maps the center tried to align: status, walls
// matched, the second hypothesis and the reason in plain words ("two hypotheses 3.0 m apart
// (20 vs 15 walls)"). Thread affinity: the GUI thread.

#include "widgets/center/status_table.h"

namespace cairn::widgets {

struct MapPairRow {
  QString pair;    ///< "2 → 1", "3 → placed maps"
  QString status;  ///< "aligned", "ambiguous", …
  int walls = 0;
  int secondWalls = 0;
  QString second;  ///< the second hypothesis' offset from the best ("3.0 m, 1.2°"), or empty
  QString reason;
};

class MapPairTableWidget : public StatusTable {
  Q_OBJECT
 public:
  explicit MapPairTableWidget(QWidget *parent = nullptr);
  void showPairs(const QList<MapPairRow> &pairs);
};

}  // namespace cairn::widgets
