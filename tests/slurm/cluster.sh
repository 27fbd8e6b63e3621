#!/usr/bin/env bash
# A one-node Slurm cluster for tests, in a directory of its own.
#
#   bash tests/slurm/cluster.sh start DIR   # write DIR/slurm.conf, start munged, slurmctld, slurmd
#   bash tests/slurm/cluster.sh stop DIR    # stop exactly the daemons that `start DIR` started
#
# Installs nothing (CI installs slurmctld slurmd slurm-client munge with apt). Run as root.
# After `start`, clients need the configuration: export SLURM_CONF=DIR/slurm.conf
#
# The cluster is private to DIR: configuration, state, spool, logs and pid files live there,
# and it has its own munged on its own socket (DIR/munge/munge.socket, AuthInfo=socket=...),
# so it neither needs nor touches a system munged or Slurm. What it shares with the machine:
# the munge key (/etc/munge/munge.key, created if missing) and the TCP ports
# (SLURMCTLD_PORT, default 6817, and SLURMD_PORT, default 6818).
#
# Quirks found on the machine where this was written (Debian 12, Slurm 22.05.8, munge 0.5.15,
# a Firecracker VM without systemd, as root):
#  - no cgroups to speak of: ProctrackType=proctrack/linuxproc, TaskPlugin=task/none,
#    JobAcctGatherType=jobacct_gather/none; nothing here loads a cgroup plugin;
#  - no accounting daemon: AccountingStorageType=accounting_storage/none (so no sacct; ask
#    scontrol show job for a job's state, kept MinJobAge seconds after it ends);
#  - munged refuses to run as root unless given --force; the apt postinst already creates
#    /etc/munge/munge.key (owner munge, 0400/0600), which munged as root accepts;
#  - "error: ... mpi/pmix_v4 ... can not load PMIx library" in the daemon logs is harmless:
#    22.05 loads every MPI plugin at start even with MpiDefault=none;
#  - the node and the controller are addressed as 127.0.0.1 (NodeAddr, SlurmctldHost=name(addr)),
#    so nothing depends on the host name resolving;
#  - SlurmdParameters=config_overrides: CPUs come from nproc and RealMemory from /proc/meminfo
#    (less a margin), and the node is not drained if slurmd counts the hardware differently.
set -euo pipefail
export PATH="$PATH:/usr/sbin:/sbin"  # the daemons live in /usr/sbin

die() { echo "cluster.sh: $*" >&2; exit 1; }

usage() { echo "usage: $0 start DIR | stop DIR" >&2; exit 2; }

[ $# -eq 2 ] || usage
cmd=$1
mkdir -p "$2"
DIR=$(cd "$2" && pwd)
CONF=$DIR/slurm.conf
MUNGE_SOCKET=$DIR/munge/munge.socket
export SLURM_CONF=$CONF

# Print the last lines of every log in DIR (after a failure).
show_logs() {
  local f
  for f in "$DIR"/log/*.log; do
    [ -f "$f" ] || continue
    echo "---- $f (last 40 lines)" >&2
    tail -n 40 "$f" >&2 || true
  done
}

# The pid in pid file $1 if that process is alive, is named $2 and has DIR in its command
# line (so it is one of ours, not a pid reused by another process); nothing otherwise.
our_pid() {
  local pidfile=$1 name=$2 pid
  [ -f "$pidfile" ] || return 0
  pid=$(tr -dc '0-9' <"$pidfile")
  [ -n "$pid" ] && [ -d "/proc/$pid" ] || return 0
  [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ] || return 0
  tr '\0' ' ' <"/proc/$pid/cmdline" 2>/dev/null | grep -qF -- "$DIR" || return 0
  echo "$pid"
}

# Stop the daemon in pid file $1 (named $2): TERM, up to 20 s, then KILL.
stop_daemon() {
  local pidfile=$1 name=$2 pid i
  pid=$(our_pid "$pidfile" "$name")
  if [ -z "$pid" ]; then
    echo "cluster.sh: no $name of ours running"
    return 0
  fi
  echo "cluster.sh: stopping $name (pid $pid)"
  kill -TERM "$pid" 2>/dev/null || true
  for i in $(seq 1 40); do
    [ -d "/proc/$pid" ] || { rm -f "$pidfile"; return 0; }
    sleep 0.5
  done
  echo "cluster.sh: $name (pid $pid) ignored TERM for 20 s; KILL" >&2
  kill -KILL "$pid" 2>/dev/null || true
  rm -f "$pidfile"
}

write_conf() {
  local host cpus mem_kb mem_mb real_mb
  host=$(hostname -s)
  cpus=$(nproc)
  mem_kb=$(awk '/^MemTotal:/ {print $2}' /proc/meminfo)
  mem_mb=$((mem_kb / 1024))
  # Margin: 10 % or 512 MB, whichever is larger (slurmd drains a node with less memory than configured).
  real_mb=$((mem_mb - (mem_mb / 10 > 512 ? mem_mb / 10 : 512)))
  [ "$real_mb" -ge 256 ] || real_mb=256
  cat >"$CONF" <<CONF
# One-node test cluster written by tests/slurm/cluster.sh for $host ($(date -u +%FT%TZ)).
ClusterName=webdyn
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=${SLURMCTLD_PORT:-6817}
SlurmdPort=${SLURMD_PORT:-6818}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
MpiDefault=none
# No cgroups in containers and VMs without systemd.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
# Consumable cores: two single-CPU array tasks run side by side on two CPUs.
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SlurmdParameters=config_overrides
# A job whose afterok dependency fails is cancelled, not left pending for ever.
DependencyParameters=kill_invalid_depend
ReturnToService=2
# Ended jobs stay visible to scontrol show job for ten minutes (there is no sacct).
MinJobAge=600
InactiveLimit=0
KillWait=10
MailProg=/bin/true
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$real_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
}

ensure_munge_key() {
  local key=/etc/munge/munge.key
  [ -s "$key" ] && return 0
  echo "cluster.sh: no munge key; creating $key"
  mkdir -p /etc/munge
  if [ -x /usr/sbin/mungekey ]; then
    /usr/sbin/mungekey --create --keyfile="$key"
  elif command -v create-munge-key >/dev/null; then
    create-munge-key -f
  else
    dd if=/dev/urandom of="$key" bs=1 count=1024 status=none
  fi
  if id munge >/dev/null 2>&1; then
    chown munge:munge /etc/munge "$key"
  fi
  chmod 0700 /etc/munge
  chmod 0400 "$key"
}

start() {
  local t pid state
  [ "$(id -u)" = 0 ] || die "must run as root (SlurmUser=root)"
  for t in munged slurmctld slurmd sinfo; do
    command -v "$t" >/dev/null || die "$t not found (apt-get install slurmctld slurmd slurm-client munge)"
  done
  if [ -n "$(our_pid "$DIR/slurmctld.pid" slurmctld)" ]; then
    die "a cluster is already running in $DIR (cluster.sh stop $DIR first)"
  fi
  mkdir -p "$DIR/state" "$DIR/spool" "$DIR/log" "$DIR/munge"
  # munged wants its socket directory searchable by all (else it warns).
  chmod 0755 "$DIR/munge"
  write_conf
  echo "cluster.sh: wrote $CONF:"
  sed 's/^/  /' "$CONF"

  ensure_munge_key
  # As root munged needs --force. Its socket, pid, seed and log are all in DIR.
  munged --force --socket="$MUNGE_SOCKET" --pid-file="$DIR/munge/munged.pid" \
    --seed-file="$DIR/munge/munged.seed" --log-file="$DIR/log/munged.log" \
    || { show_logs; die "munged did not start"; }
  for t in $(seq 1 20); do [ -S "$MUNGE_SOCKET" ] && break; sleep 0.5; done
  if ! munge -n -S "$MUNGE_SOCKET" | unmunge -S "$MUNGE_SOCKET" >/dev/null; then
    show_logs; die "munge does not round-trip on $MUNGE_SOCKET"
  fi
  echo "cluster.sh: munged up (pid $(cat "$DIR/munge/munged.pid"), socket $MUNGE_SOCKET)"

  # Both daemons fork into the background and write their pid files (in DIR).
  slurmctld -f "$CONF" || { show_logs; die "slurmctld did not start"; }
  slurmd -f "$CONF" || { show_logs; die "slurmd did not start"; }

  # Wait (60 s) until the node is idle.
  for t in $(seq 1 120); do
    state=$(sinfo -h -N -o '%t' 2>/dev/null | head -n 1 || true)
    if [ "$state" = idle ]; then
      echo "cluster.sh: up after $((t / 2)) s: slurmctld pid $(cat "$DIR/slurmctld.pid"), slurmd pid $(cat "$DIR/slurmd.pid")"
      sinfo
      return 0
    fi
    sleep 0.5
  done
  echo "cluster.sh: the node is not idle after 60 s (state: '${state:-no answer}')" >&2
  sinfo -N -l >&2 || true
  scontrol show node >&2 || true
  show_logs
  die "the cluster did not come up"
}

stop() {
  local ids
  # Cancel whatever is left in our queue, so no slurmstepd of ours outlives slurmd.
  if [ -f "$CONF" ] && [ -n "$(our_pid "$DIR/slurmctld.pid" slurmctld)" ]; then
    ids=$(squeue -h -o '%A' 2>/dev/null || true)
    if [ -n "$ids" ]; then
      echo "cluster.sh: cancelling jobs still queued: $(echo $ids)"
      # shellcheck disable=SC2086
      scancel $ids 2>/dev/null || true
      sleep 2
    fi
  fi
  stop_daemon "$DIR/slurmd.pid" slurmd
  stop_daemon "$DIR/slurmctld.pid" slurmctld
  stop_daemon "$DIR/munge/munged.pid" munged
}

case $cmd in
  start) start ;;
  stop) stop ;;
  *) usage ;;
esac
