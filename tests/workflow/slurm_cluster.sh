#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the workflow's test: munge,
# then slurmctld and slurmd from a slurm.conf generated into DIR, with no
# systemd and nothing outside DIR (non-default ports, state, spool, logs
# and pid files all in DIR). As root: slurmd must start jobs as their user.
#
#   tests/workflow/slurm_cluster.sh start DIR   # prints: export SLURM_CONF=DIR/slurm.conf
#   tests/workflow/slurm_cluster.sh stop DIR    # stops the daemons by their pids
#
# start exits non-zero, saying why, when the cluster does not come up.
set -euo pipefail

cmd=${1:-}
dir=${2:-}
if [[ -z "$cmd" || -z "$dir" ]]; then
  echo "usage: $0 start|stop DIR" >&2
  exit 1
fi
dir=$(realpath -m "$dir")

stop() {
  local name pid
  for name in slurmd slurmctld munged; do
    [[ -f "$dir/$name.pid" ]] || continue
    pid=$(cat "$dir/$name.pid")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$dir/$name.pid"
  done
}

fail() {
  echo "slurm_cluster: $*" >&2
  for log in munged slurmctld slurmd; do
    [[ -f "$dir/$log.log" ]] && { echo "--- $dir/$log.log (last lines)" >&2; tail -n 15 "$dir/$log.log" >&2; }
  done
  stop
  exit 1
}

if [[ "$cmd" == stop ]]; then
  stop
  exit 0
fi
[[ "$cmd" == start ]] || { echo "usage: $0 start|stop DIR" >&2; exit 1; }

[[ "$(id -u)" -eq 0 ]] || fail "needs root (slurmd starts each job as its user, and runs as root here)"
for b in munged munge slurmctld slurmd sbatch scontrol; do
  command -v "$b" >/dev/null || fail "$b not found: install munge and slurm-wlm (scripts/setup does)"
done

mkdir -p "$dir/state" "$dir/spool"
chmod 700 "$dir"
# munge: a fresh key and a socket of its own.
head -c 1024 /dev/urandom > "$dir/munge.key"
chmod 600 "$dir/munge.key"
munged --force --key-file="$dir/munge.key" --socket="$dir/munge.sock" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge.seed" \
  || fail "munged did not start"
munge -S "$dir/munge.sock" -n | unmunge -S "$dir/munge.sock" >/dev/null || fail "munge does not answer"

# Ports: two free ones from the ephemeral range, so two clusters never meet.
port=$((20000 + RANDOM % 20000))
node=$(hostname -s)
cpus=$(nproc)
mem_mb=$(( $(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) - 1024 ))
cat > "$dir/slurm.conf" <<EOF
ClusterName=fleetmaptest
SlurmctldHost=$node
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge.sock
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
# Finished jobs stay known to scontrol for an hour: without accounting, that
# is where the workflow's status script reads how a job ended.
MinJobAge=3600
SchedulerType=sched/backfill
NodeName=$node CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=batch Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 100); do
  state=$(sinfo -h -n "$node" -o %t 2>/dev/null || true)
  [[ "$state" == idle* ]] && break
  sleep 0.2
done
[[ "$state" == idle* ]] || fail "node $node is '${state:-unknown}', not idle, after 20 s"
echo "export SLURM_CONF=$SLURM_CONF"
