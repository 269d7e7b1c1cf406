#pragma once
#include <QString>

namespace cairn::console {
/// Builds and runs the console window; returns the exit code. `commandLineHelp` leads the
/// text of --help (the subcommands, which the window does not know).
int runConsole(int argc, char **argv, const QString &commandLineHelp);
/// Window options for `cairn --help`.
QString windowOptionsHelp();
}  // namespace cairn::console
