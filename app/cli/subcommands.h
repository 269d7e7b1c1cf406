#pragma once
// The `cairn SUBCOMMAND …` table. Subcommands run without a display; `cairn` alone is
// the window. Each returns a process exit code: 0 ok, 1 failure, 2 bad usage.

#include <QStringList>

#include <vector>

namespace cairn::cli {

struct Subcommand {
  const char *name;
  const char *synopsis;                 ///< arguments, for --help
  const char *summary;                  ///< one line
  int (*run)(const QStringList &args);  ///< args after the subcommand name
};

const std::vector<Subcommand> &subcommands();
const Subcommand *findSubcommand(const QString &name);
/// Text of `cairn --help`.
QString usage();

int runDecodeCommand(const QStringList &args);
int runSlamCommand(const QStringList &args);
int runRunCommand(const QStringList &args);
int runSimCommand(const QStringList &args);
int runCenterCommand(const QStringList &args);
int runKeyCommand(const QStringList &args);
int runRelayCommand(const QStringList &args);

}  // namespace cairn::cli
