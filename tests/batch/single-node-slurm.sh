#!/bin/bash
# A single-node Slurm cluster for the batch tests, from Debian's packages, in a folder of its own:
#   single-node-slurm.sh start DIR   munged, slurmctld and slurmd started; DIR/slurm.conf written
#   single-node-slurm.sh stop DIR    every job cancelled, then the daemons stopped
# Exits 77 (skipped) when not root or when the packages are not installed. No systemd, no cgroups:
# the daemons run in the foreground as children of this script's caller, their pids in DIR.
# SLURM_CONF=DIR/slurm.conf is what every Slurm command then needs.
set -euo pipefail
action=${1:?start or stop}
dir=$(realpath -m "${2:?the cluster folder}")
node=facecapnode

skip() { echo "single-node-slurm: $*" >&2; exit 77; }

# A TCP port nobody listens on, below the ephemeral range (Slurm binds 0.0.0.0, and a port the
# kernel hands out to a client could be taken between the pick and the bind).
free_port() {
  local port
  for _ in $(seq 200); do
    port=$((20000 + RANDOM % 10000))
    if ! (echo >/dev/tcp/127.0.0.1/$port) 2>/dev/null && ! grep -q ":$(printf '%04X' $port) " /proc/net/tcp /proc/net/tcp6 2>/dev/null; then
      echo $port; return
    fi
  done
  echo "single-node-slurm: no free port found" >&2; exit 1
}

wait_for() {  # wait_for SECONDS COMMAND...: until COMMAND succeeds
  local deadline=$((SECONDS + $1)); shift
  until "$@" >/dev/null 2>&1; do
    (( SECONDS < deadline )) || return 1
    sleep 0.2
  done
}

start() {
  [[ $(id -u) -eq 0 ]] || skip "not root: the daemons need it"
  for program in munged slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
    command -v "$program" >/dev/null || [[ -x /usr/sbin/$program ]] || skip "$program is not installed (slurmctld slurmd slurm-client munge)"
  done
  export PATH=$PATH:/usr/sbin
  mkdir -p "$dir"/{state,spool,munge}
  chmod 0700 "$dir/munge"
  head -c 1024 /dev/urandom > "$dir/munge/munge.key"
  chmod 0400 "$dir/munge/munge.key"
  munged --foreground --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" \
    --num-threads=2 </dev/null >"$dir/munged.out" 2>&1 &
  echo $! > "$dir/munged.pid"
  wait_for 10 test -S "$dir/munge/munge.socket" || { echo "single-node-slurm: munged did not start" >&2; exit 1; }
  local memory_mb
  memory_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 ))
  cat > "$dir/slurm.conf" <<CONF
ClusterName=facecaptest
SlurmctldHost=localhost
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pidfile
SlurmdPidFile=$dir/slurmd.pidfile
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmdTimeout=10
InactiveLimit=0
MinJobAge=600
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
DependencyParameters=kill_invalid_depend
SlurmdParameters=config_overrides
NodeName=$node NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=4 RealMemory=$memory_mb State=UNKNOWN
PartitionName=facecap Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -D -i -f "$SLURM_CONF" </dev/null >"$dir/slurmctld.out" 2>&1 &
  echo $! > "$dir/slurmctld.pid"
  slurmd -D -N $node -f "$SLURM_CONF" </dev/null >"$dir/slurmd.out" 2>&1 &
  echo $! > "$dir/slurmd.pid"
  wait_for 30 bash -c "sinfo -h -N -o %T | grep -qx idle" || {
    echo "single-node-slurm: the node did not come up; see $dir/slurmctld.log and $dir/slurmd.log" >&2; exit 1; }
}

stop_pid() {  # stop_pid FILE: SIGTERM, then SIGKILL after 5 s
  [[ -f $1 ]] || return 0
  local pid; pid=$(cat "$1")
  kill "$pid" 2>/dev/null || return 0
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null || true
}

stop() {
  export SLURM_CONF=$dir/slurm.conf PATH=$PATH:/usr/sbin
  # Job processes outlive the daemons: cancel every job and wait for the queue to empty first.
  if [[ -f $SLURM_CONF ]]; then
    scancel --quiet --user="$(id -un)" 2>/dev/null || true
    wait_for 15 bash -c '[[ -z $(squeue -h 2>/dev/null) ]]' || true
  fi
  stop_pid "$dir/slurmd.pid"
  stop_pid "$dir/slurmctld.pid"
  stop_pid "$dir/munged.pid"
}

"$action"
