#include "console/connection_manager_wiring.h"

#include "console/main_window.h"

#include "widgets/connection_manager_widget.h"

#include "store/replay_reader.h"
#include "store/store_settings.h"

namespace cairn::console {

ConnectionManagerWiring::ConnectionManagerWiring(MainWindow *window, widgets::LinkStatusWidget *status)
    : QObject(window), window_(window), widget_(new widgets::ConnectionManagerWidget(status, window)) {
  connect(widget_, &widgets::ConnectionManagerWidget::addLinkRequested, this, &ConnectionManagerWiring::add);
  connect(widget_, &widgets::ConnectionManagerWidget::removeLinkRequested, this, [this](const QString &name) {
    widget_->showMessage(window_->removeLink(name) ? tr("closed link %1").arg(name) : tr("no open link named %1").arg(name),
                         true);
    refresh();
  });
  connect(widget_, &widgets::ConnectionManagerWidget::replayDatabaseChosen, this, &ConnectionManagerWiring::listSessions);
  connect(widget_, &widgets::ConnectionManagerWidget::replayPauseRequested, this, [this](const QString &name, bool paused) {
    if (Link *link = findLink(name)) link->setReplayPaused(paused);
  });
  connect(widget_, &widgets::ConnectionManagerWidget::replaySeekRequested, this, [this](const QString &name, double at) {
    if (Link *link = findLink(name)) link->seekReplay(at);
  });
  connect(widget_, &widgets::ConnectionManagerWidget::replaySpeedRequested, this, [this](const QString &name, double speed) {
    if (Link *link = findLink(name)) link->setReplaySpeed(speed);
  });
  timer_.setInterval(250);
  connect(&timer_, &QTimer::timeout, this, &ConnectionManagerWiring::refresh);
  timer_.start();
}

Link *ConnectionManagerWiring::findLink(const QString &name) const {
  for (Link *link : window_->links())
    if (link->settings().name == name) return link;
  return nullptr;
}

void ConnectionManagerWiring::add(const LinkSettings &settings) {
  if (findLink(settings.name)) {
    widget_->showMessage(tr("a link named %1 is already open; give this one another name").arg(settings.name), false);
    return;
  }
  Link *link = window_->addLink(settings);
  widget_->showMessage(tr("opened %1 (%2)").arg(link->settings().name, link->settings().uri()), true);
  refresh();
}

QString ConnectionManagerWiring::listSessions(const QString &database) {
  QString error;
  std::vector<RecordedSession> sessions;
  if (const auto store = StoreSettings::fromUri(database, &error)) error = ReplayReader::listSessions(*store, &sessions);
  widget_->setReplaySessions(database, sessions, error);
  return error;
}

void ConnectionManagerWiring::refresh() {
  QStringList names, replays;
  for (const Link *link : window_->links()) {
    names << link->settings().name;
    if (link->settings().kind == LinkKind::Replay) {
      replays << link->settings().name;
      widget_->showReplayProgress(link->settings().name, link->replayProgress());
    }
  }
  widget_->setLinks(names, replays);
}

}  // namespace cairn::console
