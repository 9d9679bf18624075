#!/usr/bin/env bash
# stop-cluster.sh DIR — stops what start-cluster.sh DIR started: jobs, slurmstepd,
# slurmd, slurmctld, munged. Only processes found through DIR's pid files and
# DIR's spool sockets are signalled. Safe to run when nothing is running.
set -uo pipefail

if [ $# -ne 1 ]; then echo "usage: $0 DIR" >&2; exit 2; fi
[ -d "$1" ] || { echo "$0: $1: no such directory (nothing to stop)"; exit 0; }
DIR=$(cd "$1" && pwd -P)
export SLURM_CONF=$DIR/etc/slurm.conf

# pid_of PIDFILE COMM: the pid in PIDFILE if that process is alive and named COMM
pid_of() {
  local p
  p=$(cat "$1" 2>/dev/null) || return 0
  [ -n "$p" ] && [ "$(cat /proc/"$p"/comm 2>/dev/null)" = "$2" ] && echo "$p"
  return 0
}
alive() { [ -n "${1:-}" ] && kill -0 "$1" 2>/dev/null; }
# stop_pid NAME PID: SIGTERM, wait up to 15 s, then SIGKILL.
stop_pid() {
  local name=$1 pid=${2:-}
  alive "$pid" || return 0
  kill -TERM "$pid" 2>/dev/null
  for _ in $(seq 150); do alive "$pid" || { echo "stopped $name ($pid)"; return 0; }; sleep 0.1; done
  echo "$name ($pid) did not stop on SIGTERM; sending SIGKILL" >&2
  kill -KILL "$pid" 2>/dev/null
  for _ in $(seq 50); do alive "$pid" || return 0; sleep 0.1; done
  echo "$name ($pid) still alive" >&2; return 1
}
# slurmstepd processes of this cluster: those listening on a socket in DIR/spool.
stepd_pids() {
  ss -xlpH 2>/dev/null | awk -v d="$DIR/spool/" 'index($0, d) { while (match($0, /pid=[0-9]+/)) { print substr($0, RSTART+4, RLENGTH-4); $0 = substr($0, RSTART+RLENGTH) } }' | sort -u
}

CTLD=$(pid_of "$DIR/run/slurmctld.pid" slurmctld)
SLURMD=$(pid_of "$DIR/run/slurmd.pid" slurmd)
MUNGED=$(pid_of "$DIR/munge/munged.pid" munged)

# 1. cancel jobs while the controller is up, and give the steps a moment to end
if alive "$CTLD" && [ -f "$SLURM_CONF" ]; then
  scancel --quiet --full --user=root 2>/dev/null || true
  scancel --quiet --full --state=PENDING 2>/dev/null || true
  for _ in $(seq 100); do
    [ -z "$(squeue -h -o %i 2>/dev/null)" ] && [ -z "$(stepd_pids)" ] && break
    sleep 0.1
  done
fi

# 2. daemons, slurmd first, then slurmctld
stop_pid slurmd "$SLURMD"
stop_pid slurmctld "$CTLD"

# 3. any slurmstepd left over (and its tasks: linuxproc kept no cgroup)
for p in $(stepd_pids); do
  kids=$(ps -o pid= --ppid "$p" 2>/dev/null)
  stop_pid slurmstepd "$p"
  for k in $kids; do stop_pid "step task" "$k"; done
done

# 4. munged
stop_pid munged "$MUNGED"

rm -f "$DIR/run/slurmctld.pid" "$DIR/run/slurmd.pid" "$DIR/munge/munged.pid"
echo "slurm cluster in $DIR stopped"
