#!/usr/bin/env bash
# CTest ros.python_bags: bags written by python3-rosbag (tests/ros/write_bags.py), not by storm, in
# each per-point time convention (livox_ros_driver2's timestamp, offset_time, Ouster's t with a /tf
# chain, Velodyne's time against a header at the scan's end, no time field, Livox CustomMsg from
# its definition alone) replay and score: storm-ng and storm must track the box moving at 1 m/s
# (recall 1.00 and precision 1.00 at 0.5 m, recall >= 0.7 at 0.25 m, each convention the same
# scores as the others: the same scene, timed differently).
#   python_bags.sh STORM_BINARY SOURCE_DIR
set -euo pipefail
STORM=$1 SRC=$2
work=$(mktemp -d /tmp/storm-python-bags.XXXXXX)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 "$SRC/tests/ros/write_bags.py" "$SRC/ros/msg" "$work"
reference=""
for layout in livox offset_time ouster velodyne untimed custom; do
  flags=""
  [ "$layout" = ouster ] && flags="--frames world,os_sensor"
  "$STORM" replay "$work/$layout.bag" $flags --detector storm-ng,storm > "$work/$layout.txt" 2>&1 ||
    { cat "$work/$layout.txt"; echo "python_bags: $layout: storm replay failed" >&2; exit 1; }
  head -1 "$work/$layout.txt"
  for det in storm-ng storm; do
    line=$(grep "^$det " "$work/$layout.txt" | tr -d '*')
    echo "  $line"
    # Fields after the name: P R F1 err at 0.75, at 0.5, at 0.25.
    read -r -a f <<< "$(echo "$line" | cut -d'|' -f2- | tr '|' ' ')"
    awk -v p="${f[4]}" -v r="${f[5]}" -v r25="${f[9]}" 'BEGIN { exit !(p == 1.00 && r == 1.00 && r25 >= 0.70) }' ||
      { echo "python_bags: $layout: $det does not track the box (P, R at 0.5 m: ${f[4]}, ${f[5]}; R at 0.25 m: ${f[9]})" >&2; exit 1; }
  done
  rows=$(grep -E "^storm(-ng)? " "$work/$layout.txt" | tr -d '*' | tr -s ' ')
  if [ "$layout" != untimed ]; then  # one instant per scan de-skews differently, by design
    [ -z "$reference" ] && reference=$rows
    [ "$rows" == "$reference" ] || { echo "python_bags: $layout scores differently from livox:"; echo "$rows"; echo "$reference"; exit 1; } >&2
  fi
done
grep -q "time field 'timestamp' (float64, absolute ns)" "$work/livox.txt"
grep -q "time field 't' (uint32, ns since the header stamp)" "$work/ouster.txt"
grep -q "time field 'time' (float32, s since the header stamp)" "$work/velodyne.txt"
grep -q "no per-point time field" "$work/untimed.txt"
grep -q "poses: /tf world -> os_sensor" "$work/ouster.txt"
echo "python_bags: every convention replays and tracks the moving box"
