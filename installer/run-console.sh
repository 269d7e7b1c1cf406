#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine and starts the console on its embedded defaults
# (built-in simulated robots, local data folder):
#   ./installer/run-console.sh [cairn options…]
# It builds into the same folder, with the same configuration, as installer/test-all.sh.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
top="$(cd "$here/.." && pwd)"
build="${CAIRN_BUILD_DIR:-$top/build}"

"$here/install-deps.sh"
"$here/configure.sh" "$build"
export CCACHE_BASEDIR="$top"
cmake --build "$build" --parallel "$(nproc)" --target cairn cairn-robot
exec "$build/bin/cairn" "$@"
