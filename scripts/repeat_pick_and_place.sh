#!/usr/bin/env bash
# Runs clients/examples/pick_and_place.py N times, each against a fresh server (two_tables,
# --rtf max, no OctoMap, a 60 s task timeout: as tests/api/test_clients.py runs it), and prints
# each failure, then how many ran clean. LOAD=1 keeps one core busy meanwhile, as a loaded CI
# machine does. Nothing is retried: the figure is how often the whole task (drive, pick, drive,
# place) fails.
#   scripts/repeat_pick_and_place.sh [N=20] [port base=18100: run i listens on base + i]
set -uo pipefail
cd "$(dirname "$0")/.."
runs=${1:-20}
first_port=${2:-18100}
logs=build/repeat_pick_and_place
mkdir -p "$logs"
hog=""
server=""
if [ "${LOAD:-0}" = 1 ]; then
  yes >/dev/null &
  hog=$!
fi
trap 'kill $hog $server 2>/dev/null' EXIT
trap 'exit 130' INT TERM
echo "commit $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- || echo ' (uncommitted changes)'), $runs runs$([ -n "$hog" ] && echo ', one core busy')"
clean=0
for i in $(seq 1 "$runs"); do
  port=$((first_port + i))
  if curl -s "http://127.0.0.1:$port/v1/state" >/dev/null; then
    echo "port $port is in use: stop what listens there, or pass another port base" >&2
    exit 2
  fi
  build/bin/porthos-server --port "$port" --scene two_tables --rtf max --scene-dir tests/scenes \
    --no-octomap --log-level warn >"$logs/server$i.log" 2>&1 &
  server=$!
  for _ in $(seq 1 300); do  # up to 30 s for it to listen
    curl -sf "http://127.0.0.1:$port/v1/state" >/dev/null && break
    kill -0 "$server" 2>/dev/null || break
    sleep 0.1
  done
  # The test's task timeout (60 s of simulated time) and its 300 s limit on the whole example.
  timeout 300 /usr/bin/python3 clients/examples/pick_and_place.py \
    --url "http://127.0.0.1:$port" --timeout 60 >"$logs/run$i.log" 2>&1
  rc=$?
  kill "$server" 2>/dev/null
  wait "$server" 2>/dev/null
  server=""
  if [ "$rc" -eq 0 ]; then
    clean=$((clean + 1))
  else
    echo "run $i: exit $rc: $(grep -m1 -iE 'failed|refused|error' "$logs/run$i.log")"
  fi
done
echo "$clean of $runs runs clean (logs in $logs)"
[ "$clean" -eq "$runs" ]
