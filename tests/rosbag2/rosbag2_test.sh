#!/usr/bin/env bash
# CTest rosbag2.replay: storm replay on ROS 2 recordings that no code of ours wrote.
#   1. The files: generate.mjs (npm packages @mcap/core, @foxglove/rosmsg2-serialization, ...,
#      pinned in package-lock.json; installed once into the build folder with `npm ci`) writes a box
#      room with a box walking at 1 m/s in five MCAP conventions (PointCloud2 with livox `timestamp`,
#      Ouster `t`, no time field; CustomMsg; odometry or /tf only; zstd, lz4, uncompressed chunks,
#      unindexed and unchunked) and the CDR rows of a SQLite bag (make_db3.py writes the .db3, in
#      Humble's layout and in Jazzy's, with its message_definitions).
#   2. storm-ng and storm track the box in each: recall and precision at 0.5 m >= 0.95, the position
#      error within the box's half width (0.3 m, the visible face) + one voxel.
#   3. storm's MCAP out (storm simulate --format mcap --camera, storm run --out's detections.mcap)
#      read by @mcap/core's indexed reader (summary, chunk indexes, CRCs) and every message decoded
#      by @foxglove/rosmsg2-serialization through the schema it carries: what Foxglove does.
#   4. Bad input exits 2 naming the file (and topic): not MCAP, a cut-short file (read to its last
#      whole chunk, with a warning), a CRC mismatch, an unknown compression, a JSON topic, a
#      topic of a type storm does not know, one with no schema, --topic of another type. (A
#      known type without a definition in the file is read through ours: the Humble SQLite bag.)
#   rosbag2_test.sh STORM_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
STORM=$(realpath "$1") SRC=$(cd "$2" && pwd) WORK=$3
command -v node >/dev/null && command -v npm >/dev/null ||
  { echo "rosbag2_test: node and npm are needed (scripts/setup.sh installs them)"; exit 1; }
mkdir -p "$WORK/gen"
gen=$WORK/gen files=$WORK/files
# npm ci only when the lockfile changed: the packages stay in the build folder between runs.
if ! cmp -s "$SRC/tests/rosbag2/package-lock.json" "$gen/package-lock.json" || [[ ! -d $gen/node_modules ]]; then
  cp "$SRC/tests/rosbag2/package.json" "$SRC/tests/rosbag2/package-lock.json" "$gen/"
  (cd "$gen" && npm ci --no-audit --no-fund --loglevel=error)
fi
cp "$SRC/tests/rosbag2/generate.mjs" "$SRC/tests/rosbag2/check.mjs" "$gen/"
rm -rf "$files"
node "$gen/generate.mjs" "$files" "$SRC"
python3 "$SRC/tests/rosbag2/make_db3.py" "$files/sqlite_rows.bin" "$files/sqlite_bag"
python3 "$SRC/tests/rosbag2/make_db3.py" "$files/sqlite_rows.bin" "$files/jazzy_bag" --jazzy

fail() { echo "rosbag2_test: $*" >&2; exit 1; }
# replay NAME ARGS...: both detectors, the box tracked.
replay() {
  local name=$1
  shift
  "$STORM" replay "$@" --detector storm-ng,storm --out "$WORK/out/$name" --quiet >"$WORK/$name.log" 2>&1 ||
    { cat "$WORK/$name.log"; fail "$name: storm replay $* exited $?"; }
  python3 - "$WORK/out/$name/results.json" "$name" <<'EOF' || fail "$name: the box was not tracked"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["scored_frames"] == 20, r["scored_frames"]
for d in r["detectors"]:
    m = d["metrics"]["0.50"]
    print(f'{sys.argv[2]}: {d["name"]}: P {m["precision"]:.2f} R {m["recall"]:.2f} pos err {m["pos_err"]:.3f} m')
    assert m["recall"] >= 0.95 and m["precision"] >= 0.95 and m["pos_err"] <= 0.35, m
EOF
}
cd "$files"
replay livox livox_zstd.mcap
replay ouster ouster_tf_lz4.mcap --frames odom,os_lidar
replay notime notime_plain_unindexed.mcap
replay custom custom_zstd.mcap --odom-topic /odom
replay unchunked livox_unchunked.mcap
replay sqlite sqlite_bag
replay sqlite_file sqlite_bag/sqlite_bag_0.db3
replay jazzy jazzy_bag
replay split split_bag
replay split_files split_bag/split_bag_0.mcap split_bag/split_bag_1.mcap

# storm's own MCAP, opened as Foxglove opens it.
"$STORM" simulate "$SRC/scenarios/ci/human_04_short.yaml" --seconds 1 --camera --format mcap --out "$WORK/sim" --quiet >/dev/null
"$STORM" run "$SRC/scenarios/ci/human_04_short.yaml" --seconds 2 --burn-in 1 --detector storm-ng,storm --out "$WORK/run" --quiet >/dev/null
node "$gen/check.mjs" "$WORK/sim/human_04_short.mcap" >"$WORK/sim.json" || fail "@mcap/core does not read storm's MCAP"
node "$gen/check.mjs" "$WORK/run/detections.mcap" >"$WORK/run.json" || fail "@mcap/core does not read detections.mcap"
python3 - "$WORK/sim.json" "$WORK/run.json" <<'EOF' || fail "storm's MCAP out does not hold what it should"
import json, sys
sim, run = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
counts = {t: (v["type"], v["count"]) for t, v in sim.items()}
print("storm simulate --format mcap, as @mcap/core reads it:", counts)
assert counts["/livox/lidar"] == ("sensor_msgs/msg/PointCloud2", 10)
assert sim["/livox/lidar"]["first"]["width"] == 20000 and sim["/livox/lidar"]["first"]["point_step"] == 26
assert counts["/storm/truth"] == ("storm_sil/msg/Truth", 10) and counts["/tf_static"][1] == 1
assert counts["/camera/depth/image_rect_raw"] == ("sensor_msgs/msg/Image", 30)
assert sim["/camera/depth/camera_info"]["first"]["k"][0] > 0
assert len(sim["/storm/truth_markers"]["first"]["markers"]) >= 3
assert run["/storm/storm_ng/detections"]["count"] == 20 and run["/storm/storm/markers"]["count"] == 20
EOF

# expect_error NAME 'TEXT' ARGS...: exit 2 and TEXT in the message.
expect_error() {
  local name=$1 text=$2
  shift 2
  set +e
  "$STORM" replay "$@" --detector storm-ng --quiet >"$WORK/$name.log" 2>&1
  local rc=$?
  set -e
  [[ $rc == 2 ]] || { cat "$WORK/$name.log"; fail "$name: exit $rc, not 2"; }
  grep -qF -- "$text" "$WORK/$name.log" || { cat "$WORK/$name.log"; fail "$name: the message does not say '$text'"; }
  echo "$name: exit 2: $(head -c 300 "$WORK/$name.log")"
}
head -c 5000 /dev/urandom >random.mcap
expect_error not_mcap "random.mcap: not an MCAP file" random.mcap
# Cut short: the first 60 % of the uncompressed file, read up to its last whole chunk.
size=$(stat -c %s notime_plain_unindexed.mcap)
head -c $((size * 6 / 10)) notime_plain_unindexed.mcap >cut.mcap
"$STORM" replay cut.mcap --detector storm-ng --quiet >"$WORK/cut.log" 2>&1 || { cat "$WORK/cut.log"; fail "cut.mcap did not replay"; }
grep -q "cut.mcap: cut short at byte" "$WORK/cut.log" || { cat "$WORK/cut.log"; fail "no cut-short warning"; }
# A CRC mismatch: one byte of an uncompressed chunk's records changed (a point's coordinate).
python3 - <<'EOF'
import struct
data = bytearray(open("notime_plain_unindexed.mcap", "rb").read())
at = 8
while data[at] != 6:                            # to the first chunk record
    at += 9 + struct.unpack_from("<Q", data, at + 1)[0]
data[at + 9 + 8 + 8 + 8 + 4 + 4 + 8 + 5000] ^= 0xFF  # its records: after times, size, CRC, "" and length
open("crc.mcap", "wb").write(data)
# An unknown compression: the first chunk's "zstd" renamed "zstx".
data = bytearray(open("livox_zstd.mcap", "rb").read())
at = data.index(b"\x04\x00\x00\x00zstd")
data[at + 7] = ord("x")
open("zstx.mcap", "wb").write(data)
EOF
expect_error crc "CRC mismatch" crc.mcap
expect_error compression "unknown compression (allowed: none, zstd, lz4)" zstx.mcap
expect_error json "topic /notes: message encoding 'json' (allowed: cdr)" custom_zstd.mcap --odom-topic /notes
expect_error wrong_type "topic /odom is nav_msgs/Odometry, not point-cloud" livox_zstd.mcap --topic /odom
expect_error unknown_type "topic /mystery is foo_msgs/Bar, not point-cloud" custom_zstd.mcap --topic /mystery
expect_error no_schema "topic /raw is (no schema), not point-cloud" custom_zstd.mcap --topic /raw
echo "rosbag2_test: all passed"
