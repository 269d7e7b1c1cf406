#!/usr/bin/env bash
# Builds every libFuzzer target with clang, AddressSanitizer and UBSan (-DCAIRN_FUZZ=ON),
# runs each for SECONDS (default 600) on a copy of its seed corpus, prints a table.
#   tests/fuzz/run-fuzzers.sh [SECONDS]
# Environment: CAIRN_FUZZ_BUILD (build folder, default build-fuzz), CAIRN_FUZZ_JOBS
# (ninja -j, default 2), CAIRN_FUZZ_TARGETS (names without fuzz_, default all),
# CAIRN_FUZZ_OUT (logs, corpora, crash inputs; default a new folder under /tmp),
# CAIRN_FUZZ_RUNS (stop a target after this many runs, e.g. 10000000, or at SECONDS),
# CAIRN_FUZZ_LANES (targets run at once, default 1; each is one process on one core).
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
lanes="${CAIRN_FUZZ_LANES:-1}"
# One target: its row of the table goes to $out/row-$t.
fuzz_one() {
  local t=$1 corpus="$out/corpus-$t" start rc took runs crashes
  mkdir -p "$corpus" "$out/artifacts-$t"
  if [ -d "$top/tests/fuzz/corpus/$t" ]; then cp "$top/tests/fuzz/corpus/$t"/* "$corpus"/; fi
  local args=(-max_total_time="$seconds" -timeout=25 -print_final_stats=1 -artifact_prefix="$out/artifacts-$t/")
  [ "$(max_len "$t")" != 0 ] && args+=(-max_len="$(max_len "$t")")
  [ -n "${CAIRN_FUZZ_RUNS:-}" ] && args+=(-runs="$CAIRN_FUZZ_RUNS")
  echo "== fuzz_$t: $seconds s${CAIRN_FUZZ_RUNS:+ or $CAIRN_FUZZ_RUNS runs} (log: $out/fuzz_$t.log)"
  start=$(date +%s)
  set +e
  "$build/bin/fuzz_$t" "${args[@]}" "$corpus" >"$out/fuzz_$t.log" 2>&1
  rc=$?
  set -e
  took=$(( $(date +%s) - start ))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/fuzz_$t.log" | tail -1)
  # crash-, leak-, timeout- and oom- inputs; libFuzzer's slow-unit- notes are none of these.
  crashes=$(find "$out/artifacts-$t" -type f ! -name 'slow-unit-*' | wc -l)
  printf '%-18s %12s %8s %8s %s\n' "$t" "${runs:-?}" "$took" "$crashes" "$([ "$rc" = 0 ] || echo "exit $rc")" >"$out/row-$t"
}
running=0
for t in "${targets[@]}"; do
  if [ "$running" -ge "$lanes" ]; then wait -n || true; running=$((running - 1)); fi
  fuzz_one "$t" &
  running=$((running + 1))
done
wait

echo
printf '%-18s %12s %8s %8s\n' target runs seconds crashes
for t in "${targets[@]}"; do cat "$out/row-$t" 2>/dev/null || echo "$t: no result"; done
echo "(crash inputs and logs in $out; libFuzzer stops a target at its first crash)"
