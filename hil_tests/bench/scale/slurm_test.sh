#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# slurm_test.sh DOCK_BENCH SET N [campaign options]: a single-node Slurm on this machine, for
# this test only: a munge key, munged, slurmctld and slurmd on 127.0.0.1 with a slurm.conf in a
# temporary directory (own ports, own state, no accounting, no cgroups), the campaign submitted
# as the shipped job array (dock_bench.sbatch, array index = shard), then progress, merge and a
# byte-for-byte comparison with the unsharded run. Stops the daemons it started (by pid) on
# every exit. Skips (exit 77) only where a precondition fails, saying which: not root (slurmd
# must be root to run jobs as their user; munged's key), or a Slurm/munge binary not installed.
set -euo pipefail
DB=$1 SET=$2 N=$3
shift 3
HERE="$(cd "$(dirname "$0")" && pwd)"
skip() { echo "SKIP: $*"; exit 77; }
[[ $(id -u) -eq 0 ]] || skip "needs root: slurmd runs each job as its submitting user, munged guards the key"
for b in munged slurmctld slurmd sbatch sinfo squeue; do
  command -v "$b" > /dev/null || skip "$b not installed (Debian: munge slurmctld slurmd slurm-client)"
done
DB=$(readlink -f "$DB")
T=$(mktemp -d "${TMPDIR:-/tmp}/airdock-slurm.XXXXXX")
chmod 700 "$T"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2> /dev/null || true; done
  for p in "${PIDS[@]}"; do
    for ((i = 0; i < 50; i++)); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$p" 2> /dev/null || true
  done
  if [[ -n "${KEEP_LOGS:-}" ]]; then cp "$T"/*.log "$KEEP_LOGS"/ 2> /dev/null || true; fi
  rm -rf "$T"
}
trap cleanup EXIT
dump() { for f in "$T"/*.log; do echo "== $f"; tail -20 "$f"; done; }
free_port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

# munge: a key and a daemon of our own on our own socket.
dd if=/dev/urandom of="$T/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge.key"
mkdir -m 700 "$T/munge"
munged -F --force --key-file="$T/munge.key" --socket="$T/munge/munge.sock" \
  --pid-file="$T/munge/munged.pid" --seed-file="$T/munge/munge.seed" \
  --log-file="$T/munged.log" 2>> "$T/munged.log" &
PIDS+=($!)
for ((i = 0; i < 50; i++)); do [[ -S "$T/munge/munge.sock" ]] && break; sleep 0.1; done
[[ -S "$T/munge/munge.sock" ]] || { dump; echo "FAIL: munged did not start"; exit 1; }

CTLD_PORT=$(free_port)
SLURMD_PORT=$(free_port)
mkdir -p "$T/ctld" "$T/spool"
export SLURM_CONF="$T/slurm.conf"
cat > "$SLURM_CONF" << CONF
ClusterName=airdocktest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge/munge.sock
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/ctld
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SlurmdTimeout=60
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=airdock Nodes=localhost Default=YES MaxTime=60 State=UP
CONF
slurmctld -D -i -f "$SLURM_CONF" > "$T/slurmctld.out.log" 2>&1 &
PIDS+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" > "$T/slurmd.out.log" 2>&1 &
PIDS+=($!)
state=
for ((i = 0; i < 120; i++)); do
  state=$(sinfo -h -n localhost -o %T 2> /dev/null || true)
  [[ "$state" == idle* ]] && break
  sleep 0.5
done
[[ "$state" == idle* ]] || { dump; echo "FAIL: the Slurm node did not come up (state '$state')"; exit 1; }
echo "slurm: node localhost $state (slurmctld :$CTLD_PORT, slurmd :$SLURMD_PORT)"

"$DB" campaign "$SET" "$@" --jobs 2 --out "$T/whole" > "$T/whole.out.log"
tail -1 "$T/whole.out.log"

# The shipped job array; --wait returns when every task has ended (its status the worst one's).
export DOCK_BENCH="$DB"
timeout 1500 sbatch --wait --array=1-"$N" --output="$T/task-%a.out.log" \
  "$HERE/dock_bench.sbatch" "$N" "$T/shards" "$SET" "$@" || { dump; cat "$T"/task-*.log; echo "FAIL: sbatch"; exit 1; }
"$DB" progress "$T/shards"
"$DB" merge "$T/shards" --out "$T/merged" > "$T/merge.out.log"
"$HERE/compare_dirs.sh" "$T/whole" "$T/merged"

# Resubmit one lost task alone (the array index names the shard).
rm -rf "$T/shards/shard-2"
if "$DB" merge "$T/shards" --out "$T/m2" --no-plots 2> "$T/m2.out.log" > /dev/null; then
  echo "FAIL: merge without shard 2 succeeded"; exit 1
fi
grep "shard 2/$N: missing" "$T/m2.out.log"
timeout 900 sbatch --wait --array=2 --output="$T/task-%a.out.log" \
  "$HERE/dock_bench.sbatch" "$N" "$T/shards" "$SET" "$@" || { dump; echo "FAIL: sbatch (resubmit)"; exit 1; }
"$DB" merge "$T/shards" --out "$T/m2" > /dev/null
"$HERE/compare_dirs.sh" "$T/whole" "$T/m2"
echo "PASS: Slurm job array of $N shards == unsharded, byte for byte"
