#!/usr/bin/env bash
# A real one-node Slurm cluster on localhost, for the tests of `granshear sweep --submit slurm`
# (docs/sweep.md).  Debian's slurm-wlm and munge (scripts/install-deps.sh installs them), run
# as root.
#
#   scripts/slurm-local.sh start [DIR]   start munged, slurmctld and slurmd of DIR on free ports;
#                                        wait until the node is idle; print `export SLURM_CONF=...`
#   scripts/slurm-local.sh stop [DIR]    stop the daemons this script started (by their pid files)
#   scripts/slurm-local.sh status [DIR]  sinfo of the cluster
#
# DIR (default $GRANSHEAR_SLURM_DIR or /tmp/granshear-slurm) holds slurm.conf, the state, the
# spool, the logs and the pid files; /etc/slurm is not touched (clients find the cluster through
# SLURM_CONF=DIR/slurm.conf).  The node gets the CPUs and memory that `slurmd -C` reports.
set -euo pipefail
cmd=${1:-}
dir=${2:-${GRANSHEAR_SLURM_DIR:-/tmp/granshear-slurm}}
conf=$dir/slurm.conf
export SLURM_CONF=$conf

die() { echo "slurm-local: $*" >&2; exit 1; }
alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

stop_pidfile() {
  local f=$1 pid
  [ -f "$f" ] || return 0
  pid=$(cat "$f")
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid"
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$f"
}

case "$cmd" in
start)
  [ "$(id -u)" -eq 0 ] || die "needs root (SlurmUser=root, munged as the munge user)"
  for b in munged slurmctld slurmd sinfo sbatch; do
    command -v "$b" >/dev/null || die "$b not found: run scripts/install-deps.sh (slurm-wlm, munge)"
  done
  mkdir -p "$dir/state" "$dir/spool" "$dir/log"
  if alive "$dir/slurmctld.pid" && alive "$dir/slurmd.pid"; then
    echo "slurm-local: already running ($conf)" >&2
    echo "export SLURM_CONF=$conf"
    exit 0
  fi
  # munge, the credentials between the clients and the daemons: a munged of this cluster's own
  # (its socket in DIR/munge), so that clusters of other worktrees neither share nor stop it
  [ -f /etc/munge/munge.key ] || { mungekey --create --keyfile=/etc/munge/munge.key &&
                                   chown munge:munge /etc/munge/munge.key &&
                                   chmod 0400 /etc/munge/munge.key; }
  mkdir -p "$dir/munge"
  chown munge:munge "$dir/munge"
  chmod 0755 "$dir/munge"
  socket=$dir/munge/munge.socket
  if ! alive "$dir/munge/munged.pid"; then
    runuser -u munge -- munged --socket="$socket" --pid-file="$dir/munge/munged.pid" \
      --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"
  fi
  for _ in $(seq 50); do
    munge -S "$socket" -n </dev/null 2>/dev/null | unmunge -S "$socket" >/dev/null 2>&1 && break
    sleep 0.1
  done
  # free ports unless given: two worktrees may each run a cluster
  free_port() {
    local p
    for p in $(seq "$1" $(($1 + 200))); do
      (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null || { echo "$p"; return; }
    done
    die "no free port from $1"
  }
  ctld_port=${GRANSHEAR_SLURMCTLD_PORT:-$(free_port $((20000 + RANDOM % 20000)))}
  slurmd_port=${GRANSHEAR_SLURMD_PORT:-$(free_port $((ctld_port + 1)))}
  node=$(slurmd -C | head -n 1 | sed -E 's/^NodeName=[^ ]+/NodeName=localhost/')
  cat >"$conf" <<EOF
# written by scripts/slurm-local.sh: a one-node cluster on localhost
ClusterName=granshear-test
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
# keep finished jobs' records briefly: sbatch --wait then polls every 2 s (it backs off to
# 32 s when MinJobAge allows).  2 s is the least slurmctld accepts (22.05 raises 0, "never
# purge", to 2 and logs an error); the collect job is submitted right after the array job,
# so its dependency still finds it.
MinJobAge=2
MailProg=/bin/true
$node State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  slurmctld -f "$conf"
  slurmd -f "$conf" -N localhost
  for _ in $(seq 150); do
    state=$(sinfo -h -o %T 2>/dev/null | head -n 1 || true)
    [ "$state" = idle ] && break
    sleep 0.2
  done
  [ "${state:-}" = idle ] || die "the node did not become idle (state '${state:-}'); logs in $dir/log"
  echo "slurm-local: one-node cluster up ($conf)" >&2
  echo "export SLURM_CONF=$conf"
  ;;
stop)
  stop_pidfile "$dir/slurmd.pid"
  stop_pidfile "$dir/slurmctld.pid"
  stop_pidfile "$dir/munge/munged.pid"
  echo "slurm-local: stopped" >&2
  ;;
status)
  sinfo
  ;;
*)
  sed -n '2,16p' "$0" >&2
  exit 2
  ;;
esac
