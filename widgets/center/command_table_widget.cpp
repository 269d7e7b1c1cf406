#include "widgets/center/command_table_widget.h"

namespace cairn::widgets {

CommandTableWidget::CommandTableWidget(QWidget *parent)
    : StatusTable({tr("#"), tr("Coordinator"), tr("Robot"), tr("Command"), tr("Tries"), tr("Status")}, parent) {}

void CommandTableWidget::showCommands(const QList<CommandRow> &commands) {
  QList<QStringList> rows;
  // Newest first: the one just sent is the one the operator watches.
  for (auto it = commands.rbegin(); it != commands.rend(); ++it)
    rows << QStringList{QString::number(it->id), QString::number(it->coordinator), it->robot, it->what, QString::number(it->tries),
                        it->status};
  setRows(rows);
}

}  // namespace cairn::widgets
