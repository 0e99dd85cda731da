#!/bin/sh
# rviz opens adit's configuration (ros/rviz/adit.rviz) on a bag of a run (the bag test's)
# under Xvfb and draws it: a tenth of the central region of the screen must change from what
# rviz shows before the bag plays (its grid on the background) to what it shows after (the
# tunnel, the map, the people, the cloud). The screenshot is kept as OUT/rviz.png.
#   rviz.sh SOURCE_DIR OUT BAG PYTHONPATH_OF_THE_MESSAGES
SRC=$1 OUT=$2 BAG=$3
export PYTHONPATH="$4${PYTHONPATH:+:$PYTHONPATH}"
rm -rf "$OUT" && mkdir -p "$OUT/ros"
PY=/usr/bin/python3
[ -f "$BAG" ] || { echo "no bag at $BAG (ros.bag_records_the_run_without_changing_it makes it)"; exit 1; }
PORT=$($PY -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$PORT" ROS_IP=127.0.0.1 ROS_HOME="$OUT/ros" ROS_LOG_DIR="$OUT/ros/log"
# A free display: the lowest :N from 90 with no X lock file.
N=90
while [ -e /tmp/.X$N-lock ] || [ -e /tmp/.X11-unix/X$N ]; do N=$((N + 1)); done
export DISPLAY=:$N LIBGL_ALWAYS_SOFTWARE=1 QT_X11_NO_MITSHM=1
Xvfb :$N -screen 0 1280x720x24 -nolisten tcp > "$OUT/xvfb.log" 2>&1 &
XVFB=$!
roscore -p "$PORT" > "$OUT/roscore.log" 2>&1 &
CORE=$!
PLAY= RVIZ=
trap 'kill $RVIZ $PLAY $CORE $XVFB 2>/dev/null; wait 2>/dev/null' EXIT
i=0
until $PY -c 'import rosgraph, sys; sys.exit(0 if rosgraph.is_master_online() else 1)' 2>/dev/null; do
  i=$((i + 1))
  if [ $i -gt 300 ]; then echo "roscore did not start:"; cat "$OUT/roscore.log"; exit 1; fi
  sleep 0.1
done
$PY -c 'import rosgraph; rosgraph.Master("/rviz_test").setParam("/use_sim_time", True)'
rviz -d "$SRC/ros/rviz/adit.rviz" > "$OUT/rviz.log" 2>&1 &
RVIZ=$!
sleep 5  # rviz subscribes before the bag plays, so the world markers (sent once) reach it
xwd -root -silent -display :$N > "$OUT/before.xwd" || { echo "xwd failed"; exit 1; }
rosbag play --clock --quiet -r 2 "$BAG" > "$OUT/play.log" 2>&1 &
PLAY=$!
sleep 12
kill -0 $RVIZ 2>/dev/null || { echo "rviz exited:"; tail -20 "$OUT/rviz.log"; exit 1; }
xwd -root -silent -display :$N > "$OUT/rviz.xwd" || { echo "xwd failed"; exit 1; }
$PY "$SRC/tests/ros/screenshot.py" "$OUT/rviz.xwd" "$OUT/rviz.png" "$OUT/before.xwd" 0.1 || {
  echo "rviz drew little of the bag; its log:"; tail -20 "$OUT/rviz.log"; exit 1; }
