#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine and starts the console on its embedded defaults
# (built-in simulated robots, local data folder):
#   ./installer/run-console.sh [cairn options…]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
top="$(cd "$here/.." && pwd)"
build="${CAIRN_BUILD_DIR:-$top/build}"

"$here/install-deps.sh"
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --parallel "$(nproc)"
exec "$build/bin/cairn" "$@"
