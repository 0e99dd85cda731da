#!/bin/sh
# rviz opens adit's configuration (ros/rviz/adit.rviz) on a bag of a run (the bag test's)
# under Xvfb and draws it: a tenth of the central region of the screen must change from what
# rviz shows before the bag plays (its grid on the background) to what it shows after (the
# tunnel, the map, the people, the cloud). The screenshot is kept as OUT/rviz.png.
#   rviz.sh SOURCE_DIR OUT BAG PYTHONPATH_OF_THE_MESSAGES
SRC=$1 OUT=$2 BAG=$3
export PYTHONPATH="$4${PYTHONPATH:+:$PYTHONPATH}"
rm -rf "$OUT" && mkdir -p "$OUT/ros"
[ -f "$BAG" ] || { echo "no bag at $BAG (ros.bag_records_the_run_without_changing_it makes it)"; exit 1; }
# A free display: the lowest :N from 90 with no X lock file.
N=90
while [ -e /tmp/.X$N-lock ] || [ -e /tmp/.X11-unix/X$N ]; do N=$((N + 1)); done
export DISPLAY=:$N LIBGL_ALWAYS_SOFTWARE=1 QT_X11_NO_MITSHM=1
Xvfb :$N -screen 0 1280x720x24 -nolisten tcp > "$OUT/xvfb.log" 2>&1 &
XVFB=$!
PLAY= RVIZ= CORE=
trap 'kill $RVIZ $PLAY $CORE $XVFB 2>/dev/null; wait 2>/dev/null' EXIT
. "$SRC/tests/ros/roscore.sh"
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
