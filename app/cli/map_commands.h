#pragma once
// Map subcommands (issue #7, SPEC §6, §9), all in metres/centimetres as documented in
// their --help:
//   cairn grid-from-plan PLAN --cell WxH --free P --unknown P [--cm-per-px S] --out FILE.xml|FILE.yaml|FILE.png
//   cairn lines-from-plan PLAN [--cm-per-px S] --out FILE.xml
//   cairn plan-path MAP --from X,Y --to X,Y[;X,Y…] [--algorithm …] [--heuristic …] --out FILE.json
// Each takes the arguments after its name and returns the exit code: 0 done, 1 the work
// failed (unreadable file, no path), 2 bad arguments. Link: cairn_maps, Qt6::Core.

#include <QStringList>

namespace cairn::cli {

int runGridFromPlanCommand(const QStringList &args);
int runLinesFromPlanCommand(const QStringList &args);
int runPlanPathCommand(const QStringList &args);

}  // namespace cairn::cli
