#pragma once
// The database subcommands (issue 3):
//   cairn import mrclam DIR --db DB [--session NAME]
//   cairn import carmen FILE.log[.gz] --db DB [--session NAME]
//   cairn export DB --table NAME --csv FILE|-
//   cairn db check DB
// DB is an SQLite file or postgresql://USER@HOST[:PORT]/DATABASE. Exit codes as in
// subcommands.h: 0 ok, 1 failure, 2 bad usage.

#include <QStringList>

namespace cairn::cli {

int runImportCommand(const QStringList &args);
int runExportCommand(const QStringList &args);
int runDbCommand(const QStringList &args);

}  // namespace cairn::cli
