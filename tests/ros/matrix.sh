#!/bin/sh
# adit matrix --ros: two runs at once, each with its own roscore on a free port and its own
# offboard node (ADIT_ROS_LAUNCH), both judged by the scenario's expectations; afterwards no
# run's master still answers. Then adit sweep --ros: two runs, both pass, sweep.json records
# who flew them, and a resume without --ros is refused as another experiment.
#   matrix.sh ADIT SOURCE_DIR OUT PYTHONPATH_OF_THE_MESSAGES
ADIT=$1 SRC=$(cd "$2" && pwd) OUT=$3
export PYTHONPATH="$4${PYTHONPATH:+:$PYTHONPATH}"
rm -rf "$OUT" && mkdir -p "$OUT/ros"
PY=/usr/bin/python3
export ROS_HOME="$OUT/ros" ROS_LOG_DIR="$OUT/ros/log" ROS_IP=127.0.0.1
export ADIT_ROS_LAUNCH="exec $PY $SRC/tests/ros/offboard_node.py" ADIT_ROS_RTF=4
"$ADIT" matrix "$SRC/tests/ros/offboard_matrix.lua" --ros --jobs 2 --out "$OUT/matrix"
rc=$?
fail() { echo "$1"; for f in "$OUT"/matrix/*/*/client.stderr.log "$OUT"/matrix/*/*/ros_stack.log; do echo "--- $f"; tail -5 "$f"; done; exit 1; }
[ $rc -eq 0 ] || fail "adit matrix --ros: exit $rc"
n=$(grep -l "started the run's own roscore" "$OUT"/matrix/*/*/client.stderr.log | wc -l)
[ "$n" -eq 2 ] || fail "$n runs started their own roscore, expected 2"
n=$(grep -l "landed and disarmed" "$OUT"/matrix/*/*/ros_stack.log | wc -l)
[ "$n" -eq 2 ] || fail "$n offboard nodes landed, expected 2"
for port in $(sed -n "s/.*own roscore on port \([0-9]*\).*/\1/p" "$OUT"/matrix/*/*/client.stderr.log); do
  if ROS_MASTER_URI="http://127.0.0.1:$port" $PY -c 'import rosgraph, sys; sys.exit(0 if rosgraph.is_master_online() else 1)'; then
    fail "the roscore on port $port still answers"
  fi
done
"$ADIT" sweep "$SRC/tests/ros/offboard.lua" --ros --runs 2 --jobs 2 --out "$OUT/sweep" --no-plots > "$OUT/sweep.log" 2>&1
rc=$?
[ $rc -eq 0 ] || { cat "$OUT/sweep.log"; fail "adit sweep --ros: exit $rc"; }
grep -q '"flown_by": "ros ADIT_ROS_LAUNCH=' "$OUT/sweep/sweep.json" || fail "sweep.json: no flown_by"
n=$(grep -c '"status":"pass"' "$OUT/sweep/runs.jsonl")
[ "$n" -eq 2 ] || { cat "$OUT/sweep/runs.jsonl"; fail "$n of 2 sweep runs passed"; }
msg=$("$ADIT" sweep "$SRC/tests/ros/offboard.lua" --runs 2 --jobs 2 --out "$OUT/sweep" --no-plots 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "a resume without --ros: exit $rc, expected 2 ($msg)"
case "$msg" in *"flown by was ros"*) ;; *) fail "a resume without --ros: $msg" ;; esac
echo "two runs, two masters, two offboard nodes: both passed, in a matrix and in a sweep"
