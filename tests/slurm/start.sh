#!/usr/bin/env bash
# A single-node Slurm on this machine for the `slurm` tests: munged,
# slurmctld and slurmd from Debian's packages (`make apt` installs them),
# configured for this host with 2 CPUs. Everything lives in one folder,
# $GSLRUN_SLURM_DIR (default /var/tmp/gslrun-slurm), nothing in /etc/slurm:
# clients find the cluster through SLURM_CONF, which the last line prints.
#
#   eval "$(tests/slurm/start.sh)"     # then sinfo, sbatch, gslrun sweep --executor slurm
#
# Idempotent: when the cluster answers and its node is up, it only prints.
# Needs root (the daemons run as root, munged as the munge user).
set -euo pipefail

DIR=${GSLRUN_SLURM_DIR:-/var/tmp/gslrun-slurm}
CONF=$DIR/slurm.conf
HOST=$(hostname -s)
export SLURM_CONF=$CONF

say() { echo "start.sh: $*" >&2; }

for bin in munged munge slurmctld slurmd sinfo; do
  command -v "$bin" >/dev/null || { say "$bin not found: run 'make apt' (Debian slurmctld slurmd slurm-client munge)"; exit 1; }
done

node_up() {
  local state
  state=$(sinfo -h -n "$HOST" -o %T 2>/dev/null | head -1) || return 1
  case "$state" in idle|mixed|allocated|completing) return 0;; *) return 1;; esac
}

if [ -f "$CONF" ] && node_up; then
  echo "export SLURM_CONF=$CONF"
  exit 0
fi

mkdir -p "$DIR/state" "$DIR/spool"
cat > "$CONF" <<CONF
# Written by tests/slurm/start.sh: one node, this host, for gslrun's tests.
ClusterName=gslrun-test
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/slurmctld.log
SlurmdLogFile=$DIR/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
# no cgroups in a container: processes tracked by parent pid, no binding
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
# jobs share the node by CPU (memory is not a consumable here)
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
# no accounting database: sacct is not available, squeue/scontrol are
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
# a cancelled job gets SIGTERM, then SIGKILL after this many seconds
KillWait=5
MinJobAge=300
SlurmdParameters=config_overrides
NodeName=$HOST CPUs=2 RealMemory=4096 State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF

# munge: Debian's package made the key; the daemon runs as its own user
if ! munge -n >/dev/null 2>&1; then
  install -d -o munge -g munge -m 0755 /run/munge
  install -d -o munge -g munge -m 0700 /var/lib/munge /var/log/munge
  [ -s /etc/munge/munge.key ] || { say "no /etc/munge/munge.key (reinstall munge)"; exit 1; }
  runuser -u munge -- /usr/sbin/munged
fi

# (re)start the Slurm daemons on this configuration; -c: a test cluster
# starts with an empty queue, not with the jobs of an earlier machine's run
for daemon in slurmctld slurmd; do
  if [ -f "$DIR/$daemon.pid" ] && kill -0 "$(cat "$DIR/$daemon.pid")" 2>/dev/null; then
    kill "$(cat "$DIR/$daemon.pid")" || true
    sleep 1
  fi
done
slurmctld -c -f "$CONF"
slurmd -f "$CONF"

for _ in $(seq 1 60); do
  if node_up; then
    echo "export SLURM_CONF=$CONF"
    exit 0
  fi
  scontrol update nodename="$HOST" state=resume >/dev/null 2>&1 || true
  sleep 1
done
say "the node did not come up; see $DIR/slurmctld.log and $DIR/slurmd.log"
sinfo -N -l >&2 || true
exit 1
