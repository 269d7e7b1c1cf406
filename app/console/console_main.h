#pragma once
#include <QString>

namespace cairn::console {
/// Builds and runs the console window; returns the exit code.
int runConsole(int argc, char **argv);
/// Window options for `cairn --help`.
QString windowOptionsHelp();
}  // namespace cairn::console
