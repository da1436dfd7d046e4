#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, from Debian's slurm-wlm and munge, for tests and for
# trying scripts/slurm/submit.sh:
#   scripts/slurm/local-cluster.sh start   # starts munged, slurmctld and slurmd; prints the
#                                          # 'export SLURM_CONF=...' line clients need
#   scripts/slurm/local-cluster.sh stop    # ends only the daemons 'start' began
#   scripts/slurm/local-cluster.sh env     # prints the export line again
# Everything (slurm.conf, the munge key and socket, state, spool, logs, pid files) lives in
# $MOCAPTOPO_SLURM_DIR (default /tmp/mocaptopo-slurm); nothing under /etc is touched. The node is
# this machine as `slurmd -C` sees it (its cores and memory), in one partition 'local'. The ports
# are $MOCAPTOPO_SLURM_PORT and the next one (default 6917, 6918: not Slurm's own, so a real
# installation on the machine is left alone).
set -euo pipefail

dir=${MOCAPTOPO_SLURM_DIR:-/tmp/mocaptopo-slurm}
port=${MOCAPTOPO_SLURM_PORT:-6917}
conf=$dir/slurm.conf

die() { echo "local-cluster: $*" >&2; exit 1; }
say() { echo "local-cluster: $*" >&2; }

need() {
  for c in "$@"; do
    command -v "$c" >/dev/null || die "$c not found: install Debian's slurm-wlm and munge (scripts/install-deps.sh)"
  done
}

running() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

start() {
  need munged mungekey slurmctld slurmd sinfo
  if running "$dir/slurmctld.pid"; then
    say "already running ($dir)"
    echo "export SLURM_CONF=$conf"
    return
  fi
  mkdir -p "$dir"/{log,state,spool,munge}
  chmod 700 "$dir/munge"
  local user node hw
  user=$(id -un)
  [ -f "$dir/munge/munge.key" ] || mungekey --create --keyfile="$dir/munge/munge.key"
  chmod 400 "$dir/munge/munge.key"
  munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"
  # The node as slurmd sees this machine: its cores and memory.
  hw=$(slurmd -C | head -1)
  node=$(sed -n 's/^NodeName=\([^ ]*\).*/\1/p' <<<"$hw")
  [ -n "$node" ] || die "slurmd -C printed no node: $hw"
  cat >"$conf" <<CONF
# Written by scripts/slurm/local-cluster.sh: a one-node cluster on $(hostname) for tests.
ClusterName=mocaptopo-local
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
KillWait=30
$hw NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
  sed -i 's/ UpTime=[^ ]*//' "$conf"
  export SLURM_CONF=$conf
  slurmctld -f "$conf"
  slurmd -f "$conf" -N "$node"
  # Ready once the node takes jobs.
  for _ in $(seq 1 60); do
    if sinfo -h -N -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
      say "running: node $node, $(sinfo -h -N -o '%c') CPUs, in $dir"
      echo "export SLURM_CONF=$conf"
      return
    fi
    sleep 1
  done
  die "the node did not come up; see $dir/log/slurmctld.log and $dir/log/slurmd.log"
}

stop() {
  local stopped=0
  for daemon in slurmd slurmctld munged; do
    local pid_file=$dir/$daemon.pid
    if running "$pid_file"; then
      local pid
      pid=$(cat "$pid_file")
      kill "$pid"
      for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
      stopped=$((stopped + 1))
    fi
    rm -f "$pid_file"
  done
  say "stopped $stopped daemons ($dir)"
}

case ${1:-} in
  start) start ;;
  stop) stop ;;
  env) echo "export SLURM_CONF=$conf" ;;
  *) echo "usage: $0 start|stop|env" >&2; exit 2 ;;
esac
