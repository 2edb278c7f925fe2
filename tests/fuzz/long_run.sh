#!/usr/bin/env bash
# The long local fuzz runs (issue 8: >= 10^6 executions per target), one target after another, on
# the ASan + UBSan build of scripts/sanitize.sh. Each target starts from a scratch copy of its seed
# corpus; a crash input is left as $LOG/<target>-crash-<sha1>.
#   bash tests/fuzz/long_run.sh [target...]      (default: all six)
#   RUNS=1000000  STORM_ASAN_DIR=build-asan  LOG=/tmp/storm-fuzz-long
# Prints one line per target: executions, seconds, exit status (0: clean). Measured on one core of
# the 2-core CI machine: 6 min (detections) to 40-140 min (recording, model, detector_config, scenario).
set -uo pipefail
cd "$(dirname "$0")/../.."
BUILD=${STORM_ASAN_DIR:-build-asan}
RUNS=${RUNS:-1000000}
LOG=${LOG:-/tmp/storm-fuzz-long}
mkdir -p "$LOG"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
targets=("$@")
((${#targets[@]})) || targets=(scenario detector_config recording detections model rosbag2)
status=0
for t in "${targets[@]}"; do
  bin="$BUILD/tests/fuzz/fuzz_$t"
  [[ -x $bin ]] || { echo "$bin: not built (bash scripts/sanitize.sh builds it)" >&2; exit 2; }
  work="$LOG/corpus-$t"
  rm -rf "$work" && mkdir -p "$work" && cp -r "tests/fuzz/corpus/$t/." "$work/"
  [[ $t == model ]] && STORM_FUZZ_SEED_OUT="$work/tiny.pt" "$bin" -runs=0 >/dev/null 2>&1
  start=$(date +%s)
  "$bin" "$work" -runs="$RUNS" -timeout=10 -rss_limit_mb=3000 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$LOG/$t-" >"$LOG/$t.log" 2>&1
  rc=$?
  runs=$(grep -E "^stat::number_of_executed_units" "$LOG/$t.log" | awk '{print $2}')
  echo "fuzz_$t: ${runs:-?} executions in $(($(date +%s) - start)) s, exit $rc (log: $LOG/$t.log)"
  ((rc == 0)) || status=1
done
exit $status
