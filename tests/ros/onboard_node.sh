#!/bin/sh
# adit's onboard stack as a ROS node (adit-onboard-ros) flies the reference mission
# (scenarios/experiments/tunnel_inspection.lua) through adit-ros, as it would fly the drone
# through MAVROS and the RealSense driver: every expectation of the scenario must hold, the
# planner's states reach the report through /adit/mission_state, and the node's map is the
# run's map.bt, readable by OctoMap's own tools.
#   onboard_node.sh ADIT SOURCE_DIR OUT ADIT_ONBOARD_ROS
ADIT=$1 SRC=$(cd "$2" && pwd) OUT=$3 NODE=$4
rm -rf "$OUT" && mkdir -p "$OUT/ros"
export ROS_HOME="$OUT/ros" ROS_LOG_DIR="$OUT/ros/log" ROS_IP=127.0.0.1
# Lockstep: each of the node's 100 Hz setpoints buys 20 ms, so the run goes as fast as the
# node keeps up, and never faster than twice its pace.
export ADIT_ROS_LAUNCH="exec $NODE" ADIT_ROS_TIME=lockstep ADIT_ROS_SETPOINT_HZ=50
"$ADIT" run "$SRC/scenarios/experiments/tunnel_inspection.lua" --ros --out "$OUT/run" > "$OUT/run.log" 2>&1
rc=$?
cat "$OUT/run.log" | grep -v '^\[adit\] sim'
fail() { echo "$1"; echo "--- adit-ros"; tail -5 "$OUT/run/client.stderr.log"; echo "--- the node"; tail -10 "$OUT/run/ros_stack.log"; exit 1; }
[ $rc -eq 0 ] || fail "adit run --ros with adit-onboard-ros: exit $rc"
grep -q "states_in_order" "$OUT/run.log" || fail "no states_in_order judged"
[ -s "$OUT/run/map.bt" ] || fail "the node wrote no map.bt"
# OctoMap's own tools read it (octomap-tools' convert_octree: read, then write a copy).
convert_octree "$OUT/run/map.bt" "$OUT/map_copy.bt" > "$OUT/octomap.log" 2>&1 || fail "OctoMap cannot read map.bt"
grep -q "Writing .* nodes" "$OUT/octomap.log" || fail "convert_octree read no nodes: $(cat "$OUT/octomap.log")"
echo "adit-onboard-ros flew the reference mission through adit-ros; every expectation held"
