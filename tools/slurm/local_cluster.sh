#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, from Debian's packages (munge, slurmctld, slurmd,
# slurm-client), with every file in one state directory: a fresh munge key, munged on its own
# socket, slurmctld and slurmd on free ports, slurm.conf filled from tools/slurm/slurm.conf.in.
# Nothing system-wide is touched (no /etc/slurm, no systemd), so it runs in containers and CI
# and beside a real Slurm installation.
#
#   tools/slurm/local_cluster.sh start DIR   # then: export SLURM_CONF=DIR/slurm.conf
#   tools/slurm/local_cluster.sh stop DIR    # cancels this cluster's jobs, stops the daemons
#
# Exit status 77 when this machine cannot run it (not root: slurmd must be; or the packages are
# missing), with the reason on stderr; 1 when a daemon fails (its log is shown).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cmd=${1:-}
dir=${2:-}
if [ -z "$cmd" ] || [ -z "$dir" ]; then
  echo "usage: $0 start|stop DIR" >&2
  exit 2
fi
CPUS=${SLURM_LOCAL_CPUS:-$(nproc)}
export PATH="$PATH:/usr/sbin:/sbin"  # the daemons, for shells without sbin in PATH

say() { echo "local_cluster: $*" >&2; }

daemon_pid() {  # the pid in a pid file, if that process is alive
  local f=$1
  [ -s "$f" ] || return 1
  local pid
  pid=$(cat "$f")
  kill -0 "$pid" 2>/dev/null || return 1
  echo "$pid"
}

stop_pidfile() {  # SIGTERM, then SIGKILL after 10 s
  local f=$1 pid
  pid=$(daemon_pid "$f") || return 0
  kill "$pid" 2>/dev/null || true
  for _ in $(seq 100); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  say "$(basename "$f" .pid) did not stop; killing it"
  kill -9 "$pid" 2>/dev/null || true
}

show_logs() {
  for f in "$dir"/munged.log "$dir"/slurmctld.log "$dir"/slurmd.log; do
    [ -f "$f" ] && { echo "---- $f (tail)" >&2; tail -n 25 "$f" >&2; }
  done
  return 0
}

stop() {
  if [ -f "$dir/slurm.conf" ] && daemon_pid "$dir/slurmctld.pid" >/dev/null; then
    export SLURM_CONF=$dir/slurm.conf
    scancel --user="$(id -un)" 2>/dev/null || true
    for _ in $(seq 150); do  # at most 15 s for the jobs to end
      [ -z "$(squeue -h 2>/dev/null)" ] && break
      sleep 0.1
    done
  fi
  stop_pidfile "$dir/slurmd.pid"
  stop_pidfile "$dir/slurmctld.pid"
  stop_pidfile "$dir/munged.pid"
}

case "$cmd" in
  stop) stop; exit 0 ;;
  start) ;;
  *) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac

if [ "$(id -u)" -ne 0 ]; then
  say "skipped: slurmd must run as root (to start jobs as their user); this is uid $(id -u)"
  exit 77
fi
for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$tool" >/dev/null || {
    say "skipped: $tool not found (apt-get install munge slurmctld slurmd slurm-client)"
    exit 77
  }
done

mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
# munged wants the socket's directory searchable by all and the key's not writable by others.
chmod 755 "$dir"
mkdir -p "$dir/ctld" "$dir/slurmd"
trap 'say "start failed"; show_logs; stop' ERR

rm -f "$dir/munge.key"
mungekey --create --keyfile="$dir/munge.key" >/dev/null
chmod 600 "$dir/munge.key"
munged --key-file="$dir/munge.key" --socket="$dir/munge.sock" --pid-file="$dir/munged.pid" \
  --log-file="$dir/munged.log" --seed-file="$dir/munged.seed"

read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')
host=$(uname -n | cut -d. -f1)
sed -e "s|@STATE@|$dir|g" -e "s|@CTLD_PORT@|$ctld_port|g" -e "s|@SLURMD_PORT@|$slurmd_port|g" \
  -e "s|@USER@|$(id -un)|g" -e "s|@CPUS@|$CPUS|g" -e "s|@HOST@|$host|g" \
  "$here/slurm.conf.in" > "$dir/slurm.conf"
export SLURM_CONF=$dir/slurm.conf
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF" -N localhost
for _ in $(seq 300); do  # at most 30 s until the node takes jobs
  state=$(sinfo -h -N -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.1
done
if [ "$state" != idle ]; then
  say "the node is '${state:-not reported}', not idle, after 30 s"
  false
fi
trap - ERR
say "up: ${CPUS} CPUs, slurmctld on port $ctld_port, state in $dir"
echo "export SLURM_CONF=$dir/slurm.conf"
