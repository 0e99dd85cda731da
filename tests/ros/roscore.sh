# Sourced by the ROS tests: a roscore of the test's own on a free port (two CI jobs never
# share one), logs under OUT, /use_sim_time set as on the real drone's nodes. Sets PY,
# ROS_MASTER_URI, ROS_HOME, ROS_LOG_DIR and CORE (the roscore's pid: set the trap that kills
# it before sourcing this).
#   OUT=... . tests/ros/roscore.sh
PY=/usr/bin/python3
PORT=$($PY -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$PORT" ROS_IP=127.0.0.1 ROS_HOME="$OUT/ros" ROS_LOG_DIR="$OUT/ros/log"
roscore -p "$PORT" > "$OUT/roscore.log" 2>&1 &
CORE=$!
i=0
until $PY -c 'import rosgraph, sys; sys.exit(0 if rosgraph.is_master_online() else 1)' 2>/dev/null; do
  i=$((i + 1))
  if [ $i -gt 300 ]; then echo "roscore did not start:"; cat "$OUT/roscore.log"; exit 1; fi
  sleep 0.1
done
$PY -c 'import rosgraph; rosgraph.Master("/adit_test").setParam("/use_sim_time", True)'
