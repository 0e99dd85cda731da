#!/usr/bin/env bash
# A sweep as a real Slurm job array: a one-node cluster on localhost (munged, slurmctld,
# slurmd started here, as root), `sbatch --wait --array=0-3` of `adit sweep`, `adit merge`,
# and the merged summary compared with a local sweep of the same seeds.
#   usage: sweep_job_array.sh ADIT SCENARIO WORKDIR
set -euo pipefail
ADIT=$(readlink -f "$1"); SCENARIO=$(readlink -f "$2"); WORK=$3
RUNS=12; SEED=9
fail() { echo "slurm test: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || fail "must run as root (it starts munged, slurmctld and slurmd)"
for c in munged mungekey slurmctld slurmd sbatch sinfo scontrol; do command -v "$c" > /dev/null || fail "$c missing (tools/install-deps.sh installs slurm-wlm and munge)"; done

rm -rf "$WORK"; mkdir -p "$WORK"/{state,spool,log,munge}
WORK=$(readlink -f "$WORK")
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2> /dev/null || true; done
  sleep 1
  for p in "${PIDS[@]}"; do kill -9 "$p" 2> /dev/null || true; done
}
trap cleanup EXIT

# munge: a key of our own and a daemon on our own socket
mungekey --create --keyfile "$WORK/munge/munge.key" --force > /dev/null
chmod 600 "$WORK/munge/munge.key"
munged --force --key-file "$WORK/munge/munge.key" --socket "$WORK/munge/munge.socket" \
       --pid-file "$WORK/munge/munged.pid" --log-file "$WORK/log/munged.log" --seed-file "$WORK/munge/seed"
PIDS+=("$(cat "$WORK/munge/munged.pid")")

CPUS=$(nproc)
cat > "$WORK/slurm.conf" <<CONF
ClusterName=adit
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$((20000 + RANDOM % 5000))
SlurmdPort=$((25000 + RANDOM % 5000))
AuthType=auth/munge
AuthInfo=socket=$WORK/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
NodeName=localhost CPUs=$CPUS State=UNKNOWN
PartitionName=adit Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$WORK/slurm.conf
slurmctld -f "$SLURM_CONF"; sleep 1; PIDS+=("$(cat "$WORK/slurmctld.pid")")
slurmd -f "$SLURM_CONF" -N localhost; sleep 1; PIDS+=("$(cat "$WORK/slurmd.pid")")
for i in $(seq 60); do
  sinfo -h -o %t 2> /dev/null | grep -qE '^(idle|mix|alloc)' && break
  [ "$i" -eq 60 ] && { cat "$WORK"/log/*.log >&2; fail "the node did not come up"; }
  sleep 1
done

cat > "$WORK/sweep.sbatch" <<JOB
#!/bin/bash
#SBATCH --job-name=adit-sweep
#SBATCH --output=$WORK/shard-%a.out
#SBATCH --cpus-per-task=1
# each array task runs its shard of the sweep: adit reads SLURM_ARRAY_TASK_ID/COUNT
exec "$ADIT" sweep "$SCENARIO" --runs $RUNS --seed $SEED --jobs 1 --no-plots --out "$WORK/shard-\$SLURM_ARRAY_TASK_ID"
JOB
sbatch --wait --array=0-3 "$WORK/sweep.sbatch" || { cat "$WORK"/shard-*.out "$WORK"/log/slurm*.log >&2; fail "the job array failed"; }
"$ADIT" merge "$WORK"/shard-{0,1,2,3} --no-plots --out "$WORK/merged"
"$ADIT" sweep "$SCENARIO" --runs $RUNS --seed $SEED --jobs 2 --no-plots --out "$WORK/local" > /dev/null
# the same summary: both come from the same runs (the files are written the same way)
if ! cmp -s "$WORK/merged/summary.json" "$WORK/local/summary.json"; then
  diff "$WORK/merged/summary.json" "$WORK/local/summary.json" >&2 || true
  fail "the merged summary differs from the local sweep"
fi
echo "slurm test: the merged summary of the 4 array tasks equals the local sweep"
