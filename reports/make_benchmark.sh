#!/bin/bash
# Regenerates the committed benchmark report, reports/benchmark/: every detector on the paper suite
# (scenarios/suites/paper.yaml, its three seeds, 60 s per job) and on the CI suite, each as a
# storm report (tables, figures, runtime table), plus single-thread per-scan benchmarks, with the
# date, revision and machine they came from.
#
#   bash reports/make_benchmark.sh        # about 15 minutes on 2 cores, after scripts/demo.sh built it
set -euo pipefail
cd "$(dirname "$0")/.."
STORM=${STORM:-build/cli/storm}
WORK=${WORK:-build/benchmark}
OUT=reports/benchmark
[[ -x $STORM ]] || { echo "make_benchmark: $STORM not built (run bash scripts/demo.sh first)" >&2; exit 2; }
rm -rf "$WORK"
mkdir -p "$WORK"
rev=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . ':!reports/benchmark' || echo "-dirty")
date=$(date -u +%Y-%m-%d)
cpu=$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')
machine="$(nproc) cores ($cpu), $(($(grep MemTotal /proc/meminfo | awk '{print $2}') / 1048576)) GiB"

echo "== paper suite (storm sweep, 3 seeds, --jobs 2)"
$STORM sweep scenarios/suites/paper.yaml --jobs 2 --quiet --views 3 --out "$WORK/paper" | tee "$WORK/sweep.txt"
echo "== the sensitive STORM NG beside the lab's (storm fidelity, detector/configs/storm-ng-sensitive.yaml)"
# Its bounds fail by design (exit 1: it is not the paper's STORM NG); anything else is an error.
rc=0
$STORM fidelity --jobs 2 --quiet --detector storm-ng,storm --detector-config detector/configs/storm-ng-sensitive.yaml \
  --out "$WORK/fidelity-sensitive" > "$WORK/fidelity_sensitive.txt" || rc=$?
((rc <= 1)) || { cat "$WORK/fidelity_sensitive.txt" >&2; exit "$rc"; }
echo "== CI suite"
$STORM suite scenarios/suites/ci.yaml --jobs 2 --quiet --out "$WORK/ci" | tee "$WORK/ci.txt" || true
echo "== single-thread benchmarks"
$STORM bench detector --cpu 1 | tee "$WORK/bench_detector.txt"
$STORM bench detector --detector dynablox --cpu 1 | tee "$WORK/bench_dynablox.txt"
$STORM bench gridnet --model models/gridnet.pt --threads 1 --cpu 1 | tee "$WORK/bench_gridnet.txt"  # the shipped model, not a fresh default network
# On a moving sensor: the platform suite's flying room (1 m/s), GridNet alone and the full storm fed at 10 Hz.
$STORM bench gridnet --model models/gridnet.pt --scenario scenarios/platform/fast.yaml --threads 1 --cpu 1 \
  --scans 100 --steps 0 | tee "$WORK/bench_gridnet_fast.txt"
$STORM bench detector --detector storm --scenario scenarios/platform/fast.yaml --scans 200 --rate 10 \
  | tee "$WORK/bench_storm_fast.txt"
# The same with its two threads on their own cores (the OGM pipeline on 0, GridNet on 1: gridnet.cpu).
$STORM bench detector --detector storm --scenario scenarios/platform/fast.yaml --scans 200 --rate 10 \
  --cpu 0 --gridnet-cpu 1 | tee "$WORK/bench_storm_fast_pinned.txt"

for suite in paper ci; do
  cat > "$WORK/preamble-$suite.md" <<MD
Generated on $date from revision \`$rev\` by \`bash reports/make_benchmark.sh\` on $machine.
Jobs ran two at a time (\`--jobs 2\`), so the runtime table's figures include the contention of
two jobs on two cores; the single-thread benchmarks are in [the index](../README.md).
MD
  title="STORM-SIL benchmark: the $suite suite"
  $STORM report "$WORK/$suite" --out "$WORK/report-$suite" --title "$title" --preamble "$WORK/preamble-$suite.md"
done

# Swap the new report in whole (never half a report under reports/benchmark).
stage="$WORK/stage"
mkdir -p "$stage"
mv "$WORK/report-paper" "$stage/paper"
mv "$WORK/report-ci" "$stage/ci"
{
  echo "# STORM-SIL benchmark report"
  echo
  echo "Generated on $date from revision \`$rev\` with \`bash reports/make_benchmark.sh\` on $machine."
  echo
  echo "- [The paper suite](paper/README.md) ([HTML](paper/index.html)): people among 4-31 obstacles and"
  echo "  a quadcopter among 0-26 (scenarios/suites/paper.yaml), seeds 1-3, 60 s each: Tables I and II,"
  echo "  curves, the fidelity page (every cell beside the paper's), recall against clutter, breakdowns,"
  echo "  the causes of misses and false positives with the three worst episodes drawn, Table III."
  echo "- [The CI suite](ci/README.md) ([HTML](ci/index.html)): the short regression scenarios that"
  echo "  \`bash .ci/run\` gates on (scenarios/suites/ci.yaml)."
  echo
  echo "## Single-thread per-scan benchmarks"
  echo
  echo '```'
  echo "\$ storm bench detector --cpu 1"
  cat "$WORK/bench_detector.txt"
  echo
  echo "\$ storm bench detector --detector dynablox --cpu 1"
  cat "$WORK/bench_dynablox.txt"
  echo
  echo "\$ storm bench gridnet --model models/gridnet.pt --threads 1 --cpu 1"
  cat "$WORK/bench_gridnet.txt"
  echo
  echo "\$ storm bench gridnet --model models/gridnet.pt --scenario scenarios/platform/fast.yaml --threads 1 --cpu 1 --scans 100 --steps 0"
  cat "$WORK/bench_gridnet_fast.txt"
  echo
  echo "\$ storm bench detector --detector storm --scenario scenarios/platform/fast.yaml --scans 200 --rate 10"
  cat "$WORK/bench_storm_fast.txt"
  echo
  echo "\$ storm bench detector --detector storm --scenario scenarios/platform/fast.yaml --scans 200 --rate 10 --cpu 0 --gridnet-cpu 1"
  cat "$WORK/bench_storm_fast_pinned.txt"
  echo '```'
  echo
  echo "## The sensitive STORM NG beside the lab's"
  echo
  echo "What this project recommends for a robot that must see small fast drones"
  echo "(\`detector/configs/storm-ng-sensitive.yaml\`: clusters of 3 points, in storm-ng and in storm) on"
  echo "the paper suite, seeds 1-3, beside the paper's STORM NG and STORM rows. It is not the paper's"
  echo "STORM NG, so the bounds fail by design; the fitted rows are in the sweep below."
  echo
  echo '```'
  echo "\$ storm fidelity --jobs 2 --detector storm-ng,storm --detector-config detector/configs/storm-ng-sensitive.yaml"
  sed '1{/^$/d}; /^written:/d' "$WORK/fidelity_sensitive.txt"  # its output less the leading blank and the file names
  echo '```'
  echo
  echo "## storm sweep output (the paper suite)"
  echo
  echo '```'
  cat "$WORK/sweep.txt"
  echo '```'
} > "$stage/README.md"
rm -rf "$OUT.old"
[[ -d $OUT ]] && mv "$OUT" "$OUT.old"
mv "$stage" "$OUT"
rm -rf "$OUT.old"
echo "written: $OUT/README.md, $OUT/paper/, $OUT/ci/"
