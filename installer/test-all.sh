#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine and runs the whole test suite headless:
# installs the packages, configures with warnings as errors, builds, runs every CTest
# test (GL tests under xvfb-run), builds and tests the GUI-less tree (no Widgets, OpenGL,
# VTK or SDL) and checks that its `cairn` links none of them, then prints the benchmark
# figures.
#   ./installer/test-all.sh [BUILD_DIR]     (default: build; the GUI-less tree: BUILD_DIR-nogui)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
top="$(cd "$here/.." && pwd)"
build="${1:-$top/build}"
export CCACHE_BASEDIR="$top"

"$here/install-deps.sh"
"$here/configure.sh" "$build"
cmake --build "$build" --parallel "$(nproc)"

export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)" --timeout 600

# The server build: every subcommand without display libraries, and its tests.
nogui="$build-nogui"
"$here/configure.sh" "$nogui" -DCAIRN_GUI=OFF -DCAIRN_BUILD_BENCHMARKS=OFF
cmake --build "$nogui" --parallel "$(nproc)"
"$here/check-no-display-libs.sh" "$nogui/bin/cairn"
ctest --test-dir "$nogui" --output-on-failure --parallel "$(nproc)" --timeout 600 -LE slow

# Speed is measured, not asserted: print the benchmark figures. A benchmark that fails
# or runs too long is reported, not fatal; GL benchmarks run under xvfb-run.
if [ "${CAIRN_SKIP_BENCHMARKS:-0}" != 1 ]; then
  for bench in "$build"/bin/bench_*; do
    [ -x "$bench" ] || continue
    echo "== $(basename "$bench")"
    runner=()
    args=(--benchmark_min_time=0.2)
    case "$(basename "$bench")" in
      bench_view3d|bench_console_latency) command -v xvfb-run >/dev/null && runner=(xvfb-run -a -s "-screen 0 1280x800x24 -noreset") ;;
      # Not a Google Benchmark: its own options; one seed fits the time given here (its
      # README figures come from `bench_explore` with its default five seeds).
      bench_explore) args=(--seeds 1) ;;
      # One seed each way (real time takes the scenario's 120 s); the README's figures are
      # its default ten seeds.
      bench_run_speed) args=(--seeds 1) ;;
    esac
    timeout 300 "${runner[@]}" "$bench" "${args[@]}" 2>&1 | grep -v '^\*\*\*WARNING' \
      || echo "($(basename "$bench") did not finish cleanly)"
  done
fi
