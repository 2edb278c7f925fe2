#!/bin/bash
# The moving-platform table of detector/README.md ("Moving platforms"), regenerated: the platform
# suite (scenarios/suites/platform.yaml, seeds 1-3) with today's detectors and with the three MOS
# rules of issue 21 turned off ("before"), printed side by side (about 6 minutes on 2 cores).
#
#   bash scripts/platform_table.sh          # after scripts/demo.sh or scripts/test.sh built storm
set -euo pipefail
cd "$(dirname "$0")/.."
STORM=${STORM:-build/cli/storm}
WORK=${WORK:-build/platform-table}
[[ -x $STORM ]] || { echo "platform_table: $STORM not built (run bash scripts/demo.sh first)" >&2; exit 2; }
mkdir -p "$WORK"
cat > "$WORK/before.yaml" <<'YAML'
# The MOS as it was before issue 21 (detector/README.md, "Moving platforms").
storm-ng: {mos: {observed_neighbours: false, blocked_keeps_occupied: false, edge_guard: 0}}
storm: {mos: {observed_neighbours: false, blocked_keeps_occupied: false, edge_guard: 0}}
YAML
# A failing criterion is a finding here, not an error: the table is printed either way.
"$STORM" suite scenarios/suites/platform.yaml --jobs 2 --quiet --resume --out "$WORK/after" > "$WORK/after.txt" || true
"$STORM" suite scenarios/suites/platform.yaml --jobs 2 --quiet --resume --detector-config "$WORK/before.yaml" \
  --out "$WORK/before" > "$WORK/before.txt" || true
grep "^suite " "$WORK/after.txt"
python3 reports/platform_table.py "$WORK/after" "$WORK/before"
