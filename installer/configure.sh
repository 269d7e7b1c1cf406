#!/usr/bin/env bash
# Configures a build folder the one way both README commands use, so running the console
# after the tests (or the other way round) builds nothing twice:
#   ./installer/configure.sh BUILD_DIR [more cmake options…]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
top="$(cd "$here/.." && pwd)"
build="$1"
shift
# ccache keys on paths relative to the source tree, so two build folders share the cache.
export CCACHE_BASEDIR="$top"
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCAIRN_WERROR=ON "$@" >/dev/null
