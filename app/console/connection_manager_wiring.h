#pragma once
// The Links tab's connection manager wired to the window: Add opens the link through
// MainWindow::addLink (the same path as --link), Remove closes it, choosing a replay
// database lists its recorded sessions (ReplayReader), and the replay controls reach the
// replay links. A quarter-second timer hands the widget the open links and each replay's
// progress, so links opened elsewhere (--link replay:…, the robot wizard) show up too.
// Thread affinity: the GUI thread.

#include <QObject>
#include <QTimer>

namespace cairn {
class Link;
struct LinkSettings;
}  // namespace cairn

namespace cairn::widgets {
class ConnectionManagerWidget;
class LinkStatusWidget;
}  // namespace cairn::widgets

namespace cairn::console {

class MainWindow;

class ConnectionManagerWiring : public QObject {
  Q_OBJECT
 public:
  /// Builds the manager around `status` (the window's statistics table).
  ConnectionManagerWiring(MainWindow *window, widgets::LinkStatusWidget *status);

  widgets::ConnectionManagerWidget *widget() const { return widget_; }
  /// Lists the sessions of a replay database in the widget; returns the error, if any.
  QString listSessions(const QString &database);
  /// Hands the widget the open links and the replays' progress (the timer calls it).
  void refresh();

 private:
  Link *findLink(const QString &name) const;
  void add(const cairn::LinkSettings &settings);

  MainWindow *window_;
  widgets::ConnectionManagerWidget *widget_;
  QTimer timer_;
};

}  // namespace cairn::console
