#!/usr/bin/env bash
# CTest ros.node: storm_node live with the real ROS 1 parts, on the loopback interface only.
#   roscore on a free port of 127.0.0.1 -> roslaunch storm_sil storm_node.launch (storm-ng) ->
#   rosbag record of its detections -> rosbag play of a simulated bag's /livox/lidar and /odom.
# Then the recorded detections are scored against the bag's truth (storm score) beside storm-ng
# replayed from the same bag (storm replay's matching): every scan must have been processed, and
# the two rows must print the same (precision, recall, F1 and error at the three thresholds, to the
# table's two decimals; the node sees the same scans and odometry in the same order, and takes its
# stamps from the points where the replay takes the truth's exact ones, microseconds apart).
# Every process it starts, it ends (trap), and it leaves nothing behind but its temporary folder,
# which it removes.
#   node_test.sh STORM_BINARY BUILD_ROS_DIR SCENARIO [SECONDS] [SIMULATE_FLAGS]
# (SIMULATE_FLAGS --livox-custom: the scans as livox_ros_driver2/CustomMsg, which the node tells
# apart from PointCloud2 at run time.)
set -euo pipefail
STORM=$1 ROS_PKGS=$2 SCENARIO=$3 SECONDS_=${4:-6} SIM_FLAGS=${5:-}
work=$(mktemp -d /tmp/storm-node-test.XXXXXX)
pids=()
stop() {  # SIGINT first (rosbag record closes its bag on it), then SIGTERM, then SIGKILL
  local pid=$1
  kill -0 "$pid" 2>/dev/null || return 0
  kill -INT "$pid" 2>/dev/null || true
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  kill -TERM "$pid" 2>/dev/null || true
  sleep 1
  kill -KILL "$pid" 2>/dev/null || true
}
cleanup() {
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do stop "${pids[i]}"; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "node_test: $*" >&2; for f in "$work"/*.log; do echo "--- $f"; tail -20 "$f"; done >&2; exit 1; }

port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1 ROS_MASTER_URI=http://127.0.0.1:$port
export ROS_HOME=$work/ros_home ROS_LOG_DIR=$work/ros_log ROS_PACKAGE_PATH=$ROS_PKGS
# Python's ROS tools are Debian's, for /usr/bin/python3 (not a pyenv or venv python3 on PATH).
export PATH=/usr/bin:$PATH

"$STORM" simulate "$SCENARIO" --seconds "$SECONDS_" --format rosbag $SIM_FLAGS --out "$work/sim" --quiet > "$work/simulate.log"
bag=$(ls "$work"/sim/*.bag)
scans=$(/usr/bin/python3 -c "import rosbag,sys; print(rosbag.Bag(sys.argv[1]).get_message_count('/livox/lidar'))" "$bag")

roscore -p "$port" > "$work/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 150); do rostopic list > /dev/null 2>&1 && break; sleep 0.2; done
rostopic list > /dev/null 2>&1 || fail "roscore did not come up on port $port"

roslaunch storm_sil storm_node.launch detector:=storm-ng output:=screen > "$work/node.log" 2>&1 &
pids+=($!)
launch=$!
# rosbag's C++ recorder itself: the python wrapper's SIGINT handler fails on Python 3.11.
/usr/lib/rosbag/record -O "$work/out.bag" /storm_node/detections __name:=storm_test_recorder > "$work/record.log" 2>&1 &
pids+=($!)
recorder=$!
# Both ends subscribed before a scan is played.
subscribed() {
  local topic node
  topic=$(rostopic info /storm_node/detections 2>/dev/null || true)
  node=$(rosnode info /storm_node 2>/dev/null || true)
  [[ $topic == *storm_test_recorder* && $node == *"/livox/lidar"* && $node == *"/odom"* ]]
}
for _ in $(seq 60); do subscribed && break; sleep 0.5; done
subscribed || fail "storm_node or the recorder did not come up in 60 s"

# -d 2: two seconds after advertising, so that the subscribers have connected before the first scan.
rosbag play -q -d 2 "$bag" --topics /livox/lidar /odom > "$work/play.log" 2>&1 || fail "rosbag play failed"
# The node publishes each scan within milliseconds; give the last ones time to reach the recorder.
sleep 3
stop "$recorder"
[ -f "$work/out.bag" ] || fail "rosbag record left no out.bag"
recorded=$(/usr/bin/python3 -c "import rosbag,sys; print(rosbag.Bag(sys.argv[1]).get_message_count('/storm_node/detections'))" "$work/out.bag")
echo "node_test: $scans scans played, $recorded detection messages recorded"
[ "$recorded" -eq "$scans" ] || fail "storm_node published $recorded of $scans scans"

"$STORM" score "$bag" --detections "$work/out.bag" --name storm_node --detector storm-ng --quiet > "$work/score.log" 2>&1 ||
  fail "storm score failed"
cat "$work/score.log"
row() { grep "^$1 " "$work/score.log" | cut -d'|' -f2- | tr -d '*' | tr -s ' ' | sed 's/ *$//'; }
node_row=$(row storm_node)
replay_row=$(row storm-ng)
[ -n "$node_row" ] || fail "no storm_node row in the table"
[ "$node_row" == "$replay_row" ] || fail "storm_node scores differ from storm-ng replayed: '$node_row' vs '$replay_row'"
echo "node_test: storm_node live scores exactly as storm-ng replayed from the bag"

# Ctrl-C (SIGINT through roslaunch): the node reports what it did, every scan processed.
stop "$launch"
grep -Eq "storm_node: $scans scans processed \([0-9.]+ ms each\), 0 dropped without odometry, 0 did not decode, 0 waiting" \
  "$work/node.log" || fail "storm_node's report on SIGINT is missing or wrong: $(grep 'scans processed' "$work/node.log")"
echo "node_test: on SIGINT, storm_node reported $scans scans processed"
