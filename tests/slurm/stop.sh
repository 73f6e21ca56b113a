#!/usr/bin/env bash
# Stop the single-node Slurm of tests/slurm/start.sh: cancel its jobs, then
# stop slurmd and slurmctld by the pid files in $GSLRUN_SLURM_DIR; with
# --munge, munged too (pass it only when munged was not running before start.sh).
#
#   tests/slurm/stop.sh [--munge]
#
# Only processes named by those pid files are signalled, nothing by name.
set -uo pipefail

DIR=${GSLRUN_SLURM_DIR:-/var/tmp/gslrun-slurm}
export SLURM_CONF=$DIR/slurm.conf
MUNGE_PID=/run/munge/munged.pid

say() { echo "stop.sh: $*" >&2; }

stop_pid_file() {  # stop_pid_file <name> <file>: TERM, then KILL after 10 s
  local name=$1 file=$2 pid
  [ -f "$file" ] || return 0
  pid=$(cat "$file" 2>/dev/null) || return 0
  [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null || return 0
  kill "$pid" 2>/dev/null || true
  for _ in $(seq 1 20); do
    kill -0 "$pid" 2>/dev/null || { say "stopped $name ($pid)"; return 0; }
    sleep 0.5
  done
  kill -9 "$pid" 2>/dev/null || true
  say "killed $name ($pid): it did not stop on SIGTERM"
}

# the cluster's jobs first, so that no job step outlives its slurmd
if [ -f "$SLURM_CONF" ] && command -v squeue >/dev/null; then
  jobs=$(timeout 10 squeue -h -o %i 2>/dev/null || true)
  [ -n "$jobs" ] && timeout 10 scancel $jobs 2>/dev/null || true
fi
stop_pid_file slurmd "$DIR/slurmd.pid"
stop_pid_file slurmctld "$DIR/slurmctld.pid"
if [ "${1:-}" = "--munge" ]; then
  stop_pid_file munged "$MUNGE_PID"
fi
exit 0
