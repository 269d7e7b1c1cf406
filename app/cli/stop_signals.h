#pragma once
// SIGINT and SIGTERM end a long-running subcommand's event loop cleanly (the server closes its
// sockets, the center writes its report), instead of killing the process mid-write.

namespace cairn::cli {

/// From now on SIGINT and SIGTERM make QCoreApplication::exec() return. Needs a QCoreApplication.
void quitOnStopSignals();

}  // namespace cairn::cli
