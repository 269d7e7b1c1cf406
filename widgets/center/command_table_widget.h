#pragma once
// The commands the center sent (tours and stops) with their state: sent, acknowledged,
// refused, given up, and how many times each went out. Thread affinity: the GUI thread.

#include "widgets/center/status_table.h"

namespace cairn::widgets {

struct CommandRow {
  int id = 0;
  int coordinator = 0;
  QString robot;   ///< "3", or "all"
  QString what;    ///< "tour of 4 waypoints", "stop"
  QString status;  ///< "sent", "accepted", "done", "refused: unknown robot", "no answer"
  int tries = 0;
};

class CommandTableWidget : public StatusTable {
  Q_OBJECT
 public:
  explicit CommandTableWidget(QWidget *parent = nullptr);
  void showCommands(const QList<CommandRow> &commands);
};

}  // namespace cairn::widgets
