#!/bin/sh
# adit run --bag records the run, and recording changes nothing of it: the same state_hash
# without --bag; the bag read back with rosbag's Python API matches the report
# (check_bag.py); no FILE.bag.part is left. And a full disk stops the recording, not the run.
#   bag.sh ADIT SOURCE_DIR OUT PYTHONPATH_OF_THE_MESSAGES
ADIT=$1 SRC=$2 OUT=$3
export PYTHONPATH="$4${PYTHONPATH:+:$PYTHONPATH}"
rm -rf "$OUT" && mkdir -p "$OUT"
PY=/usr/bin/python3
hash() { $PY -c 'import json, sys; print(json.load(open(sys.argv[1]))["state_hash"])' "$1"; }
# The inspection does not finish in 30 s: the verdict is a failure (exit 1), the bag is judged.
"$ADIT" run "$SRC/tests/ros/bag.lua" --bag "$OUT/run.bag" --quiet --out "$OUT/with"
rc=$?
[ $rc -le 1 ] || { echo "adit run --bag: exit $rc"; exit 1; }
"$ADIT" run "$SRC/tests/ros/bag.lua" --quiet --out "$OUT/without"
[ -f "$OUT/run.bag" ] && [ ! -e "$OUT/run.bag.part" ] || { echo "no run.bag, or a run.bag.part left"; exit 1; }
a=$(hash "$OUT/with/report.json") b=$(hash "$OUT/without/report.json")
[ "$a" = "$b" ] || { echo "state_hash $a with --bag, $b without"; exit 1; }
echo "state_hash $a with and without --bag"
$PY "$SRC/tests/ros/check_bag.py" "$OUT/run.bag" "$OUT/with/report.json" || exit 1
# A full disk (a file size limit: writes past it fail as ENOSPC would) stops the recording,
# never the run: exit 4 saying so, the run's report written, no bag under the final name.
msg=$( (ulimit -f 8192; "$ADIT" run "$SRC/tests/ros/bag.lua" --bag "$OUT/full.bag" --quiet --out "$OUT/full") 2>&1)
rc=$?
[ $rc -eq 4 ] || { echo "--bag on a full disk: exit $rc, expected 4: $msg"; exit 1; }
case "$msg" in *"the recording stopped there"*) ;; *) echo "--bag on a full disk: $msg"; exit 1 ;; esac
[ -s "$OUT/full/report.json" ] && [ ! -e "$OUT/full.bag" ] || { echo "--bag on a full disk: no report, or a bag"; exit 1; }
echo "a full disk stopped the recording, not the run"
