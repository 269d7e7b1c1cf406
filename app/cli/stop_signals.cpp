#include "cli/stop_signals.h"

#include <QCoreApplication>
#include <QTimer>

#include <csignal>

namespace cairn::cli {

namespace {

// Only a flag in the handler (nothing else is async-signal-safe); a timer polls it.
volatile std::sig_atomic_t stopRequested = 0;
void requestStop(int) { stopRequested = 1; }

}  // namespace

void quitOnStopSignals() {
  std::signal(SIGINT, requestStop);
  std::signal(SIGTERM, requestStop);
  auto *poll = new QTimer(qApp);
  QObject::connect(poll, &QTimer::timeout, qApp, [] {
    if (stopRequested) QCoreApplication::quit();
  });
  poll->start(200);
}

}  // namespace cairn::cli
