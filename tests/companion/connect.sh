#!/usr/bin/env bash
# adit run --connect: adit waits for a client started by hand (here: the waypoint example,
# given the address adit printed); the run is the same as when adit starts the client.
#   connect.sh ADIT SOURCE_DIR WORK HASH
set -euo pipefail
adit=$1 src=$2 work=$3 hash=$4
rm -rf "$work" && mkdir -p "$work"
"$adit" run "$src/scenarios/examples/08_python_client.lua" --connect --quiet --out "$work/run" 2> "$work/adit.err" &
pid=$!
for _ in $(seq 1 600); do
  address=$(sed -n 's/.*start it with ADIT_COMPANION=\([^ ]*\).*/\1/p' "$work/adit.err")
  [ -n "$address" ] && break
  sleep 0.1
done
[ -n "$address" ] || { echo "adit printed no address"; cat "$work/adit.err"; kill $pid; exit 1; }
ADIT_COMPANION="$address" python3 "$src/python/examples/waypoints.py" > "$work/client.log" 2>&1
rc=0; wait $pid || rc=$?
got=$(python3 -c "import json,sys;print(json.load(open(sys.argv[1]))['state_hash'])" "$work/run/report.json")
[ "$rc" -eq 0 ] || { echo "adit exited $rc"; cat "$work/adit.err"; exit 1; }
[ "$got" = "$hash" ] || { echo "state_hash $got, expected $hash"; exit 1; }
echo "connect ok: $got"
