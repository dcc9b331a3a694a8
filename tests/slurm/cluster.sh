#!/usr/bin/env bash
# A private single-node Slurm for the slurm suite and benchmark (issue 14), all state
# under one directory: munged with its own key and socket, slurmctld and slurmd from a
# generated slurm.conf (no accounting, unprivileged ports, no cgroups).
#   cluster.sh up DIR     start it (exit 77 with the reason if it cannot run here)
#   cluster.sh down DIR   stop it by its pid files
# Clients use it with SLURM_CONF=DIR/slurm.conf.
set -uo pipefail
cmd=${1:?usage: cluster.sh up|down DIR}
dir=${2:?usage: cluster.sh up|down DIR}

skip() { echo "slurm cluster: skipped: $*" >&2; exit 77; }

stop_pid() {
  local f=$1 pid
  [ -s "$f" ] || return 0
  pid=$(cat "$f")
  kill "$pid" 2>/dev/null || return 0
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null
}

down() {
  stop_pid "$dir/slurmd.pid"
  stop_pid "$dir/slurmctld.pid"
  stop_pid "$dir/munged.pid"
}

up() {
  [ "$(id -u)" -eq 0 ] || skip "needs root (slurmd runs jobs as any user)"
  for p in munged slurmctld slurmd sbatch squeue scancel; do
    command -v "$p" > /dev/null || skip "$p not installed (apt-get install slurm-wlm munge)"
  done
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
  chmod 700 "$dir/munge"
  local host ncpu port
  host=$(hostname -s)
  ncpu=$(nproc)
  # ports from the directory's name, so two clusters on one host do not collide
  port=$(( 20000 + $(printf '%s' "$dir" | cksum | cut -d' ' -f1) % 20000 ))
  dd if=/dev/urandom of="$dir/munge/key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/key"
  munged --force --socket="$dir/munge/socket" --key-file="$dir/munge/key" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/seed" \
    || skip "munged does not start: $(tail -n 3 "$dir/munged.log" 2>/dev/null)"
  cat > "$dir/slurm.conf" <<CONF
ClusterName=rubbletest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge/socket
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
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
KillWait=3
MinJobAge=30
MaxArraySize=100001
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
NodeName=$host NodeAddr=127.0.0.1 CPUs=$ncpu State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -f "$dir/slurm.conf" -i || { down; skip "slurmctld does not start: $(tail -n 3 "$dir/slurmctld.log")"; }
  slurmd -f "$dir/slurm.conf" -N "$host" || { down; skip "slurmd does not start: $(tail -n 3 "$dir/slurmd.log")"; }
  local idle=0
  for _ in $(seq 100); do
    if sinfo -h -o %t 2>/dev/null | grep -qx idle; then idle=1; break; fi
    sleep 0.2
  done
  [ "$idle" = 1 ] || { down; skip "the node never became idle: $(tail -n 3 "$dir/slurmd.log")"; }
  # a job must really run here (a container may forbid what slurmstepd needs)
  printf '#!/bin/sh\ntouch "%s/probe.ok"\n' "$dir" > "$dir/probe.sh"
  chmod +x "$dir/probe.sh"
  sbatch --quiet --output=/dev/null "$dir/probe.sh" ||
    { down; skip "sbatch fails: $(tail -n 3 "$dir/slurmctld.log")"; }
  for _ in $(seq 150); do
    [ -f "$dir/probe.ok" ] && return 0
    sleep 0.2
  done
  down
  skip "a probe job did not run in 30 s: $(tail -n 3 "$dir/slurmd.log")"
}

case $cmd in
  up) up ;;
  down) down ;;
  *) echo "usage: cluster.sh up|down DIR" >&2; exit 2 ;;
esac
