#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for tests and trials of campaign job arrays:
#
#   scripts/slurm/local-cluster.sh start|stop|status [STATE_DIR]
#
# start: writes a munge key, slurm.conf (this host's name and core count) and the state
# folders under STATE_DIR (default: $RTIGEN_SLURM_DIR or /tmp/rtigen-slurm), starts its own
# munged (on a socket of its own), slurmctld and slurmd (as root: CI runs as root on a fresh
# machine with no services started; nothing under /etc is touched), and waits until the
# node is idle. It prints the line to use the cluster:  export SLURM_CONF=STATE_DIR/slurm.conf
# stop: ends those daemons (by their pid files) and keeps STATE_DIR (the logs).
# Ports: RTIGEN_SLURM_PORT (default 16817) for slurmctld, the next one for slurmd.
set -euo pipefail
cmd=${1:-}
dir=${2:-${RTIGEN_SLURM_DIR:-/tmp/rtigen-slurm}}
port=${RTIGEN_SLURM_PORT:-16817}
conf=$dir/slurm.conf

die() { echo "local-cluster: $*" >&2; exit 1; }

stop_pid() {  # the daemon whose pid file is $1, if it still runs
  local f=$1 pid
  [ -f "$f" ] || return 0
  pid=$(cat "$f" 2>/dev/null || true)
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$f"
}

stop() {
  stop_pid "$dir/slurmd.pid"
  stop_pid "$dir/slurmctld.pid"
  stop_pid "$dir/munged.pid"
}

write_conf() {
  local host cpus
  host=$(hostname -s)
  cpus=$(nproc)
  cat > "$conf" <<CONF
# written by scripts/slurm/local-cluster.sh: one node, this host ($cpus cores)
ClusterName=rtigen-local
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/ctld
SlurmdSpoolDir=$dir/slurmd
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SlurmdTimeout=60
MaxArraySize=100001
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  [ "$(id -u)" -eq 0 ] || die "start needs root (slurmd runs jobs as their users)"
  for p in munged slurmctld slurmd sbatch; do
    command -v "$p" >/dev/null || die "$p not found (scripts/install-deps.sh installs munge and slurm-wlm)"
  done
  stop
  mkdir -p "$dir"/{munge,ctld,slurmd,log}
  chmod 700 "$dir/munge"
  # munged refuses a key that others can read
  [ -s "$dir/munge/munge.key" ] || dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  write_conf
  munged --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed" --force \
    || die "munged did not start (see $dir/log/munged.log)"
  slurmctld -f "$conf" || die "slurmctld did not start (see $dir/log/slurmctld.log)"
  slurmd -f "$conf" || die "slurmd did not start (see $dir/log/slurmd.log)"
  local state=""
  for _ in $(seq 100); do
    state=$(SLURM_CONF=$conf sinfo -h -N -o %t 2>/dev/null || true)
    case "$state" in idle*|mix*|alloc*) break ;; esac
    sleep 0.2
  done
  case "$state" in
    idle*|mix*|alloc*) echo "export SLURM_CONF=$conf" ;;
    *) die "the node did not come up (state '${state:-none}'; logs in $dir/log)" ;;
  esac
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  status) SLURM_CONF=$conf sinfo ;;
  *) die "usage: $0 start|stop|status [STATE_DIR]" ;;
esac
