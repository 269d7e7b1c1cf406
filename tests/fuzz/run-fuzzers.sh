#!/usr/bin/env bash
# Builds every libFuzzer target with clang, AddressSanitizer and UBSan (-DCAIRN_FUZZ=ON),
# runs each for SECONDS (default 600) on a copy of its seed corpus, prints a table.
#   tests/fuzz/run-fuzzers.sh [SECONDS]
# Environment: CAIRN_FUZZ_BUILD (build folder, default build-fuzz), CAIRN_FUZZ_JOBS
# (ninja -j, default 2), CAIRN_FUZZ_TARGETS (names without fuzz_, default all),
# CAIRN_FUZZ_OUT (logs, corpora, crash inputs; default a new folder under /tmp).
set -euo pipefail
seconds="${1:-600}"
top="$(cd "$(dirname "$0")/../.." && pwd)"
build="${CAIRN_FUZZ_BUILD:-$top/build-fuzz}"
jobs="${CAIRN_FUZZ_JOBS:-2}"
out="${CAIRN_FUZZ_OUT:-$(mktemp -d /tmp/cairn-fuzz.XXXXXX)}"
targets=(${CAIRN_FUZZ_TARGETS:-framer_decoder gamebots_message layout_loader mapinfo map_server scenario mrclam_import carmen_import})

# Longest input per target: the importers write files and run an SQLite transaction per
# input, so they get short inputs (a FLASER line of 180 ranges is about 1.2 kB).
max_len() {
  case "$1" in
    mrclam_import) echo 2048 ;;
    carmen_import) echo 4096 ;;
    *) echo 0 ;;  # libFuzzer's default: the longest seed, at least 4096
  esac
}

export CCACHE_BASEDIR="$top"
# -O2 with assertions kept: the libraries' asserts are properties too.
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -g" \
  -DCAIRN_FUZZ=ON -DCAIRN_GUI=OFF -DCAIRN_BUILD_BENCHMARKS=OFF >/dev/null
ninja -C "$build" -j "$jobs" "${targets[@]/#/fuzz_}"

export QT_QPA_PLATFORM=offscreen
# UBSan findings are crashes, not log lines.
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:abort_on_error=1:print_stacktrace=1}"
rows=()
for t in "${targets[@]}"; do
  corpus="$out/corpus-$t"
  mkdir -p "$corpus" "$out/artifacts-$t"
  if [ -d "$top/tests/fuzz/corpus/$t" ]; then cp "$top/tests/fuzz/corpus/$t"/* "$corpus"/; fi
  args=(-max_total_time="$seconds" -timeout=25 -print_final_stats=1 -artifact_prefix="$out/artifacts-$t/")
  [ "$(max_len "$t")" != 0 ] && args+=(-max_len="$(max_len "$t")")
  echo "== fuzz_$t: $seconds s (log: $out/fuzz_$t.log)"
  start=$(date +%s)
  set +e
  "$build/bin/fuzz_$t" "${args[@]}" "$corpus" >"$out/fuzz_$t.log" 2>&1
  rc=$?
  set -e
  took=$(( $(date +%s) - start ))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/fuzz_$t.log" | tail -1)
  crashes=$(find "$out/artifacts-$t" -type f | wc -l)
  rows+=("$(printf '%-18s %12s %8s %8s %s' "$t" "${runs:-?}" "$took" "$crashes" "$([ "$rc" = 0 ] || echo "exit $rc")")")
done

echo
printf '%-18s %12s %8s %8s\n' target runs seconds crashes
for r in "${rows[@]}"; do echo "$r"; done
echo "(crash inputs and logs in $out; libFuzzer stops a target at its first crash)"
