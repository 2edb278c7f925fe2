#!/usr/bin/env bash
# The hardening run (CI calls it after the tests): a clang build with AddressSanitizer +
# UndefinedBehaviorSanitizer (and libFuzzer's coverage) of everything; the unit tests in it; then
# every libFuzzer target (tests/fuzz) on its seed corpus and its saved crash inputs, briefly.
#   FUZZ_SECONDS=8 (per target)   STORM_ASAN_DIR=build-asan   SANITIZE_TESTS=<ctest -R regex>
set -euo pipefail
cd "$(dirname "$0")/.."
need=()
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if ((${#need[@]})); then
  echo "sanitize: installing ${need[*]}"
  if [[ $(id -u) -ne 0 ]]; then echo "sanitize: run as root to install packages" >&2; exit 2; fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${need[@]}" >/dev/null
fi
BUILD=${STORM_ASAN_DIR:-build-asan}
FUZZ_SECONDS=${FUZZ_SECONDS:-8}
CC=clang CXX=clang++ cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSTORM_FUZZ=ON -DSTORM_WITH_ROS=OFF >/dev/null
cmake --build "$BUILD" -j2
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Unit tests under the sanitizers (ASan makes them 3-10x slower): all but the long integration
# tests, which run whole scenarios through every detector (the Release run has them; every parser
# they exercise is fuzzed below), the training ones and the timed SIGKILL ones. About 3 minutes.
slow="a sharded suite merged|procedural placement|storm report writes every file|replay: a recorded sequence"
slow+="|storm report rejects|storm run writes results|recorded detections written by a run|STORM NG: a person"
slow+="|storm demo prints|frames.csv sums|storm, the full detector|the baselines: Dynablox|every file under scenarios"
slow+="|example client wrapping|the shipped GridNet sees|NaN points, empty scans|replay and run: bad input"
slow+="|people never walk into|an unwritable output folder|lvdot-nc: a static room|storm scenario check and show"
slow+="|moving box is tracked|MOS: a static room stays|a recording without scans|an unreadable replay folder"
slow+="|the Python example client|MOS: a hovering sensor|scans out of order|NaN points in a recording"
slow+="|storm dataset writes|killed|the same suite and seeds|storm fidelity --reference|lab layout: a room"
slow+="|a simulated MCAP replays|storm replay of a simulated MCAP|MCAP out holds"
slow+="|every detector survives every fault|after an odometry step|faults in suites|faults in recordings"
slow+="|faults on a moving platform|a person walking below a sensor mounted|storm slurm: the merge job"
slow+="|MOS: a static room with a pillar seen from a flying|storm-oracle: storm-ng with every|docs.static"
slow+="|lvdot without a camera frame|criteria against another job|criteria versus another detector"
slow+="|storm evaluate --peaks|storm slurm sweep: the array script|storm merge checks criteria"
slow+="|storm fidelity --detector-config"
(cd "$BUILD" && ctest --output-on-failure -j2 ${SANITIZE_TESTS:+-R "$SANITIZE_TESTS"} -E "$slow")
# Fuzzing: each target on a scratch copy of its corpus (new inputs stay out of the tree), then its
# saved crash inputs (tests/fuzz/regressions/<target>/) as regression tests.
for t in scenario detector_config recording detections model ros_messages rosbag2; do
  work=$(mktemp -d)
  cp -r "tests/fuzz/corpus/$t/." "$work/"
  if [[ $t == model ]]; then  # a tiny valid model, written by the target itself
    STORM_FUZZ_SEED_OUT="$work/tiny.pt" "$BUILD/tests/fuzz/fuzz_model" -runs=0 >/dev/null 2>&1
  fi
  echo "fuzz_$t: ${FUZZ_SECONDS} s"
  rc=0
  "$BUILD/tests/fuzz/fuzz_$t" "$work" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=3000 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$work/" >"$work.log" 2>&1 || rc=$?
  grep -E "^stat::(number_of_executed_units|peak_rss_mb)" "$work.log" | tr '\n' ' '; echo
  if ((rc != 0)); then
    tail -40 "$work.log" >&2
    echo "fuzz_$t failed (exit $rc); the input is saved as $work/crash-* (keep it in tests/fuzz/regressions/$t/)" >&2
    exit 1
  fi
  rm -rf "$work" "$work.log"
  if compgen -G "tests/fuzz/regressions/$t/*" >/dev/null; then
    "$BUILD/tests/fuzz/fuzz_$t" tests/fuzz/regressions/$t/* >"$work.log" 2>&1 ||
      { tail -40 "$work.log" >&2; echo "fuzz_$t: a saved regression input fails again" >&2; exit 1; }
    echo "fuzz_$t: $(ls tests/fuzz/regressions/$t | wc -l) saved regression inputs replayed clean"
    rm -f "$work.log"
  fi
done
echo "sanitize: ASan + UBSan unit tests and fuzz targets clean"
