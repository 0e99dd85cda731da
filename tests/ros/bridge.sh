#!/bin/sh
# A ROS node written for PX4 + MAVROS (offboard_node.py) flies a scenario through adit-ros:
# its own roscore on a free port (two CI jobs never share one), the node, then adit run --ros.
# A listener (check_topics.py) checks the topics' rates as `rostopic hz` measures them, the tf
# tree and the depth image. All three must succeed and the scenario's expectations hold.
#   bridge.sh ADIT SOURCE_DIR OUT PYTHONPATH_OF_THE_MESSAGES [VAR=VALUE ...]
# The VAR=VALUE are exported: adit-ros's settings (ADIT_ROS_*), the node's (OFFBOARD_*), and
# the test's: SCENARIO (a file in tests/ros, default offboard.lua), RUN_FLAGS (more flags of
# adit run, e.g. --ground-truth).
ADIT=$1 SRC=$2 OUT=$3
export PYTHONPATH="$4${PYTHONPATH:+:$PYTHONPATH}"
shift 4
for a in "$@"; do export "${a?}"; done
rm -rf "$OUT" && mkdir -p "$OUT/ros"
NODE= CHECK= CORE=
trap 'kill $NODE $CHECK $CORE 2>/dev/null; wait 2>/dev/null' EXIT
. "$SRC/tests/ros/roscore.sh"
$PY "$SRC/tests/ros/offboard_node.py" > "$OUT/node.log" 2>&1 &
NODE=$!
$PY -u "$SRC/tests/ros/check_topics.py" > "$OUT/check.log" 2>&1 &
CHECK=$!
# shellcheck disable=SC2086  # RUN_FLAGS is a list of flags
"$ADIT" run "$SRC/tests/ros/${SCENARIO:-offboard.lua}" --ros $RUN_FLAGS --quiet --out "$OUT/run"
rc=$?
# The node and the listener saw the landing and exit; simulated time no longer moves, so do
# not wait long.
finished() {  # PID: its exit status, or 124 if it is still running after 10 s
  i=0
  while kill -0 "$1" 2>/dev/null && [ $i -lt 100 ]; do i=$((i + 1)); sleep 0.1; done
  if kill -0 "$1" 2>/dev/null; then kill -9 "$1"; return 124; fi
  wait "$1"
}
finished $NODE; node_rc=$?
finished $CHECK; check_rc=$?
cat "$OUT/check.log"
if [ $rc -ne 0 ] || [ $node_rc -ne 0 ] || [ $check_rc -ne 0 ]; then
  echo "adit run --ros: exit $rc; the node: exit $node_rc; the listener: exit $check_rc"
  echo "--- node"; tail -20 "$OUT/node.log"
  echo "--- adit-ros"; tail -20 "$OUT/run/client.stderr.log" 2>/dev/null
  exit 1
fi
echo "the offboard node flew the scenario through adit-ros ($*)"
