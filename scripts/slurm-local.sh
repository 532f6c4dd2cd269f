#!/usr/bin/env bash
# A real one-node Slurm cluster on this machine, for trying and testing `tocsim sweep --backend slurm`.
#
#   scripts/slurm-local.sh start STATE_DIR   # prints `export SLURM_CONF=...`; eval it in your shell
#   scripts/slurm-local.sh stop STATE_DIR    # cancels jobs, stops the daemons (also after a failed start)
#   scripts/slurm-local.sh env STATE_DIR     # prints the client environment again
#
# Daemons: munged, slurmctld and slurmd from Debian's `munge` and `slurm-wlm` (scripts/install-deps.sh
# --slurm installs them). Config, keys, state, logs and pid files all live under STATE_DIR; no systemd,
# nothing in /etc is touched, and the daemons talk over 127.0.0.1 only. The daemons run as the calling
# user (root on CI); jobs run as that user too. Ports: TOCSIM_SLURM_PORT for slurmctld and the next
# one for slurmd (default: a free pair chosen from STATE_DIR's name, so clusters in different folders
# can run side by side). `start` on a running cluster only prints the environment again.
set -euo pipefail

usage() {
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
}

die() {
  echo "slurm-local.sh: error: $*" >&2
  exit 2
}

# the pid recorded for daemon $1, if that process is still the one we started
live_pid() {
  local pid_file="$state/run/$1.pid" pid
  [ -s "$pid_file" ] || return 1
  pid=$(cat "$pid_file")
  [ -r "/proc/$pid/cmdline" ] || return 1
  tr '\0' ' ' <"/proc/$pid/cmdline" | grep -q -- "$state" || return 1
  echo "$pid"
}

# starts daemon $1 in the foreground mode of its own session, remembering its pid at once, so `stop`
# finds it even when it dies during start-up
launch() {
  local name=$1
  shift
  setsid "$@" >>"$state/log/$name.out" 2>&1 </dev/null &
  echo $! >"$state/run/$name.pid"
}

need_tools() {
  local tool
  for tool in munged mungekey slurmctld slurmd scontrol sinfo; do
    command -v "$tool" >/dev/null || PATH="$PATH:/usr/sbin" command -v "$tool" >/dev/null ||
      die "$tool not found; install the packages with: scripts/install-deps.sh --slurm"
  done
  export PATH="$PATH:/usr/sbin"
}

write_munge_key() {
  mkdir -p "$state/munge"
  chmod 0700 "$state/munge"
  if [ ! -s "$state/munge/munge.key" ]; then
    mungekey --create --keyfile="$state/munge/munge.key" --force
  fi
  chmod 0600 "$state/munge/munge.key"
}

# true when something on this machine listens on TCP port $1
port_in_use() {
  (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
}

# two free neighbouring ports, starting from a place that depends on STATE_DIR, so clusters of
# different folders (several checkouts testing at once) do not fight over one port
free_port_pair() {
  local port
  port=$((20000 + ($(cksum <<<"$state" | cut -d' ' -f1) % 10000) * 2))
  for _ in $(seq 1 100); do
    if ! port_in_use "$port" && ! port_in_use $((port + 1)); then
      echo "$port"
      return 0
    fi
    port=$((port + 2))
  done
  die "no two free neighbouring TCP ports found from $port; set TOCSIM_SLURM_PORT"
}

# slurm.conf for this machine: its real hostname, CPUs and memory, as slurmd itself detects them
write_slurm_conf() {
  local node_line user host port
  node_line=$(slurmd -C | grep '^NodeName=')
  host=$(sed 's/^NodeName=\([^ ]*\).*/\1/' <<<"$node_line")
  user=$(id -un)
  port=${TOCSIM_SLURM_PORT:-$(free_port_pair)}
  : >"$state/plugstack.conf"
  cat >"$state/slurm.conf" <<EOF
# written by scripts/slurm-local.sh: a one-node cluster on 127.0.0.1
ClusterName=tocsim-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$state/munge-socket/munge.socket
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/run/slurmctld.daemon.pid
SlurmdPidFile=$state/run/slurmd.daemon.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
PlugStackConfig=$state/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
# start queued array tasks within ~1 s of a free CPU instead of the default ~3 s cadence
SchedulerParameters=sched_min_interval=100000,batch_sched_delay=0
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
MailProg=/bin/true
MinJobAge=60
SlurmdTimeout=30
$(sed 's/ UpTime=.*//' <<<"$node_line") NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

print_env() {
  echo "export SLURM_CONF=$state/slurm.conf"
}

# true when slurmctld answers and the node takes jobs
cluster_ready() {
  SLURM_CONF="$state/slurm.conf" scontrol ping 2>/dev/null | grep -q 'is UP' || return 1
  SLURM_CONF="$state/slurm.conf" sinfo -h -o '%T' 2>/dev/null | grep -Eq '^(idle|mixed|allocated)'
}

wait_ready() {
  local tries
  for tries in $(seq 1 60); do
    cluster_ready && return 0
    for name in munged slurmctld slurmd; do
      live_pid "$name" >/dev/null || {
        echo "slurm-local.sh: $name died during start-up; its log:" >&2
        tail -n 20 "$state/log/$name.out" >&2 2>/dev/null || true
        return 1
      }
    done
    sleep 0.5
  done
  echo "slurm-local.sh: the cluster did not come up within 30 s; slurmctld's log:" >&2
  tail -n 20 "$state/log/slurmctld.log" >&2 2>/dev/null || true
  return 1
}

start() {
  need_tools
  if live_pid slurmctld >/dev/null && live_pid slurmd >/dev/null && cluster_ready; then
    echo "slurm-local.sh: the cluster in $state is already running" >&2
    print_env
    return 0
  fi
  stop_daemons
  mkdir -p "$state"/{ctld,spool,run,log,munge-socket}
  rm -f "$state"/log/*
  write_munge_key
  write_slurm_conf
  export SLURM_CONF="$state/slurm.conf"
  launch munged munged --foreground --force --key-file="$state/munge/munge.key" \
    --socket="$state/munge-socket/munge.socket" --pid-file="$state/run/munged.daemon.pid" \
    --seed-file="$state/munge/munged.seed" --log-file="$state/log/munged.log"
  for _ in $(seq 1 20); do
    [ -S "$state/munge-socket/munge.socket" ] && break
    sleep 0.25
  done
  # -c: a fresh controller state each start (no jobs left from an earlier cluster in this folder)
  launch slurmctld slurmctld -D -c -f "$state/slurm.conf"
  launch slurmd slurmd -D -f "$state/slurm.conf"
  if ! wait_ready; then
    stop_daemons
    exit 1
  fi
  echo "slurm-local.sh: cluster up in $state (partition 'local')" >&2
  print_env
}

# stops the daemons $@ of this folder together, politely first; their whole sessions go with them
stop_group() {
  local name pid pids=()
  for name in "$@"; do
    pid=$(live_pid "$name") && pids+=("$pid")
    rm -f "$state/run/$name.pid"
  done
  [ ${#pids[@]} -gt 0 ] || return 0
  for pid in "${pids[@]}"; do kill -TERM -- "-$pid" 2>/dev/null || kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -KILL -- "-$pid" 2>/dev/null || kill -KILL "$pid" 2>/dev/null || true
  done
}

# stops every daemon this folder started: the Slurm daemons, then munge, which they talk through
stop_daemons() {
  [ -d "$state/run" ] || return 0
  stop_group slurmd slurmctld
  stop_group munged
  rm -f "$state"/run/*.daemon.pid
}

stop() {
  if [ -f "$state/slurm.conf" ] && live_pid slurmctld >/dev/null; then
    SLURM_CONF="$state/slurm.conf" PATH="$PATH:/usr/sbin" scancel --user="$(id -un)" 2>/dev/null || true
  fi
  stop_daemons
  echo "slurm-local.sh: cluster in $state stopped" >&2
}

case "${1:-}" in
  -h | --help | help)
    usage
    exit 0
    ;;
  start | stop | env) ;;
  *)
    usage >&2
    exit 2
    ;;
esac
[ $# -eq 2 ] || die "$1 needs exactly one STATE_DIR"
if [ "$1" != start ] && [ ! -d "$2" ]; then
  echo "slurm-local.sh: $2 does not exist: no cluster to $1" >&2
  [ "$1" = stop ] && exit 0
  exit 2
fi
mkdir -p "$2"
state=$(cd "$2" && pwd -P)
case "$1" in
  start) start ;;
  stop) stop ;;
  env) print_env ;;
esac
