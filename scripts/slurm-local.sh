#!/usr/bin/env bash
# A one-node Slurm cluster on localhost (2 CPUs), for running the batch recipes of docs/batch.md
# for real. Everything lives in one temporary folder: a fresh munge key, munged, slurm.conf,
# state, spool, logs and pid files; nothing under /etc or /var is touched. Needs root (slurmd
# runs jobs as their submitter) and the Debian packages slurm-wlm and munge.
#
#   eval "$(scripts/slurm-local.sh start)"   # prints export SLURM_CONF=... SLURM_LOCAL_DIR=...
#   sbatch ...; squeue; ...
#   scripts/slurm-local.sh stop              # stops the daemons, removes the folder
#
# start [DIR]: uses DIR (created; default: a new mktemp -d folder) and waits until the node
# accepts jobs (at most SLURM_LOCAL_WAIT seconds, default 30). On any failure it prints why and
# the daemons' logs to stderr, stops what it started and exits non-zero: never a silent half
# cluster. stop [DIR]: DIR defaults to $SLURM_LOCAL_DIR; safe to call twice.
# Environment: SLURM_LOCAL_PORT (slurmctld port; slurmd uses the next one). Default: a free pair
# picked at random, so several local clusters (parallel test runs) do not collide.
set -euo pipefail

die() {
  echo "slurm-local: $*" >&2
  exit 1
}

# Sends SIGTERM to the daemons whose pid files are given (those running), waits for all of them
# together (each takes 1-2 s to shut down), SIGKILL after 5 s.
stop_pidfiles() {
  local file pids=() pid
  for file in "$@"; do
    [[ -s "$file" ]] || continue
    pid=$(<"$file")
    kill -TERM "$pid" 2>/dev/null && pids+=("$pid")
  done
  for _ in $(seq 50); do
    local alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    ((alive)) || return 0
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
}

stop() {
  local dir=${1:-${SLURM_LOCAL_DIR:-}}
  [[ -n "$dir" ]] || die "stop: no folder (give it, or set SLURM_LOCAL_DIR)"
  [[ -d "$dir" ]] || return 0
  [[ -f "$dir/slurm.conf" || -f "$dir/munge.key" ]] || die "stop: $dir is not a slurm-local folder"
  # Jobs first (their steps are children of slurmd's slurmstepd), then the daemons.
  if [[ -f "$dir/slurm.conf" && -s "$dir/slurmctld.pid" ]]; then
    SLURM_CONF="$dir/slurm.conf" timeout 10 scancel --full --quiet --user=root 2>/dev/null || true
  fi
  stop_pidfiles "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munged.pid"
  rm -rf "$dir"
}

# True when something listens on 127.0.0.1:$1.
port_in_use() {
  (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
}

dump_logs() {
  local dir=$1 f
  for f in munged.log slurmctld.log slurmd.log; do
    [[ -s "$dir/$f" ]] || continue
    echo "---- $dir/$f (last 30 lines) ----" >&2
    tail -n 30 "$dir/$f" >&2
  done
}

start() {
  [[ $(id -u) -eq 0 ]] || die "start: must run as root (slurmd runs jobs as their submitter)"
  local b
  for b in munged mungekey slurmctld slurmd sbatch sinfo scontrol; do
    command -v "$b" >/dev/null || [[ -x "/usr/sbin/$b" ]] ||
      die "start: '$b' not found (install slurm-wlm and munge: scripts/setup.sh)"
  done
  export PATH="$PATH:/usr/sbin"
  local dir=${1:-}
  if [[ -z "$dir" ]]; then
    dir=$(mktemp -d "${TMPDIR:-/tmp}/sightline-slurm.XXXXXX")
  else
    mkdir -p "$dir"
    dir=$(cd "$dir" && pwd)
  fi
  # munged refuses world-writable parents of its socket and key: keep everything 0700.
  chmod 0700 "$dir"
  # From here on, a failure tears down what was started.
  trap 'echo "slurm-local: start failed; see the logs below" >&2; dump_logs "$dir"; stop "$dir"' ERR

  local port=${SLURM_LOCAL_PORT:-}
  if [[ -z "$port" ]]; then
    for _ in $(seq 20); do
      port=$((20000 + RANDOM % 20000 * 2))
      port_in_use "$port" || port_in_use $((port + 1)) || break
      port=""
    done
    [[ -n "$port" ]] || false
  fi
  mungekey --create --keyfile="$dir/munge.key" --force >/dev/null
  chmod 0400 "$dir/munge.key"
  munged --force --key-file="$dir/munge.key" --socket="$dir/munge.socket" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munged.seed"
  # The socket appears once munged is ready.
  for _ in $(seq 50); do
    [[ -S "$dir/munge.socket" ]] && break
    sleep 0.1
  done
  [[ -S "$dir/munge.socket" ]] || false

  mkdir -p "$dir/state" "$dir/spool"
  # linuxproc/none plugins: no cgroups, so it runs in containers and on CI machines alike.
  # Short timeouts so a cancelled job ends within seconds (KillWait) and ends quickly.
  cat >"$dir/slurm.conf" <<EOF
ClusterName=sightline-local
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
KillWait=2
MinJobAge=300
SlurmdTimeout=60
MessageTimeout=10
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$dir/slurm.conf"
  # -i: ignore state from an earlier cluster (there is none: the folder is new).
  slurmctld -i
  slurmd -N localhost
  local wait=${SLURM_LOCAL_WAIT:-30} state=""
  for _ in $(seq $((wait * 10))); do
    state=$(sinfo -h -N -n localhost -o %T 2>/dev/null || true)
    [[ "$state" == idle* ]] && break
    sleep 0.1
  done
  if [[ "$state" != idle* ]]; then
    echo "slurm-local: the node is '${state:-unknown}' after ${wait}s, not idle" >&2
    false
  fi
  trap - ERR
  echo "export SLURM_CONF=$dir/slurm.conf SLURM_LOCAL_DIR=$dir"
}

case "${1:-}" in
  start) start "${2:-}" ;;
  stop) stop "${2:-}" ;;
  *) die "usage: $0 start [DIR] | stop [DIR]" ;;
esac
