#!/bin/sh
# With no ROS master at $ROS_MASTER_URI, adit-ros starts roscore there itself (its log in the
# run folder) and stops it when the run ends: nothing of it is left running. And a bad
# ADIT_ROS_* setting is refused before the run (exit 2), --ground-truth without a companion
# process too, and a launched stack that fails ends the run in error (exit 3).
#   own_master.sh ADIT SOURCE_DIR OUT
ADIT=$1 SRC=$2 OUT=$3
rm -rf "$OUT" && mkdir -p "$OUT/ros"
PY=/usr/bin/python3
PORT=$($PY -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$PORT" ROS_IP=127.0.0.1 ROS_HOME="$OUT/ros" ROS_LOG_DIR="$OUT/ros/log"
# No node flies: the autonomy step runs out of time, so the verdict is a failure (exit 1).
ADIT_ROS_TIME=fast "$ADIT" run "$SRC/tests/ros/no_node.lua" --ros --quiet --out "$OUT/run"
rc=$?
fail() { echo "$1"; echo "--- adit-ros"; cat "$OUT/run/client.stderr.log"; exit 1; }
[ $rc -eq 1 ] || fail "adit run --ros: exit $rc, expected 1 (the verdict: no node flew)"
grep -q "started roscore there" "$OUT/run/client.stderr.log" || fail "adit-ros did not say it started roscore"
grep -q "started roslaunch server" "$OUT/run/roscore.log" || fail "no roscore log in the run folder"
if $PY -c 'import rosgraph, sys; sys.exit(0 if rosgraph.is_master_online() else 1)' 2>/dev/null; then
  fail "roscore still answers at $ROS_MASTER_URI after the run"
fi
# A bad setting is bad input: refused before the run, naming the variable (exit 2).
msg=$(ADIT_ROS_TIME=slow "$ADIT" run "$SRC/tests/ros/no_node.lua" --ros --quiet --out "$OUT/bad" 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "ADIT_ROS_TIME=slow: exit $rc, expected 2"
case "$msg" in *"ADIT_ROS_TIME='slow': expected realtime, fast or lockstep"*) ;; *) fail "ADIT_ROS_TIME=slow: $msg" ;; esac
# A launched stack that fails ends the run in error (exit 3), saying so.
msg=$(ADIT_ROS_LAUNCH="exit 3" ADIT_ROS_TIME=fast "$ADIT" run "$SRC/tests/ros/no_node.lua" --ros --quiet --out "$OUT/bad3" 2>&1)
rc=$?
[ $rc -eq 3 ] || fail "a stack that exits 3: exit $rc, expected 3 ($msg)"
case "$msg" in *"the stack (ADIT_ROS_LAUNCH) exited with status 3"*) ;; *) fail "a stack that exits 3: $msg" ;; esac
msg=$("$ADIT" run "$SRC/tests/ros/no_node.lua" --ground-truth --quiet --out "$OUT/bad2" 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "--ground-truth without a companion process: exit $rc, expected 2"
case "$msg" in *"--ground-truth is for the companion process"*) ;; *) fail "--ground-truth alone: $msg" ;; esac
echo "adit-ros started roscore at $ROS_MASTER_URI and stopped it; a bad setting was refused"
