#!/usr/bin/env bash
# GET /v1/state under 16 polling clients (a thread each, 10 s per run): porthos-server in its
# default configuration (simulation running, OctoMap on) beside the floor, a minimal Asio server
# answering every request with the same document (bench/http_floor_server.cpp), in alternating
# runs so both see the same machine. Prints each run, then the medians and their ratios.
#
#   scripts/bench_state_api.sh [rounds=5] [server args...]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-5}
shift || true
scripts/build.sh >/dev/null

work=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$work"' EXIT

# Starts a command that prints "listening on HOST:PORT"; sets $pid and $port.
start() {
  local log
  log=$(mktemp "$work/log.XXXX")  # a fresh one: never the last run's port
  "$@" >"$log" 2>/dev/null &
  pid=$!
  pids+=("$pid")
  for _ in $(seq 100); do grep -q listening "$log" && break; sleep 0.1; done
  port=$(sed -n 's/.*:\([0-9]*\)$/\1/p' "$log")
  [ -n "$port" ] || { echo "no port from: $*" >&2; exit 1; }
}
stop() { kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; }
load() {  # appends "throughput p99" of one run to file $1, and prints the run
  local out
  out=$(build/bin/porthos-bench-http "$port" 16 10 /v1/state)
  echo "$out" | grep -E "throughput|p99" | tr '\n' ' '
  echo
  echo "$out" | grep -q "(0 failed clients)" || { echo "a client failed" >&2; exit 1; }
  echo "$out" | sed -n 's/.*throughput \([0-9.]*\) req\/s.*/\1/p' | tr '\n' ' ' >>"$1"
  echo "$out" | sed -n 's/.*p99 \([0-9.]*\).*/\1/p' >>"$1"
}

# The floor serves the document the server serves (same size, same fields).
start build/bin/porthos-server --port 0 "$@"
sleep 1
curl -sf "localhost:$port/v1/state" >"$work/state.json"
stop

for round in $(seq "$rounds"); do
  echo "-- round $round"
  printf 'porthos-server: '
  start build/bin/porthos-server --port 0 "$@"
  sleep 2  # past start-up (the first OctoMap frames, the planning scene)
  load "$work/server"
  stop
  printf 'floor:          '
  start build/bin/porthos-bench-http-floor "$work/state.json" 2
  load "$work/floor"
  stop
done

/usr/bin/python3 - "$work/server" "$work/floor" <<'EOF'
import statistics, sys
def read(path):
    rows = [line.split() for line in open(path) if line.strip()]
    return (statistics.median(float(r[0]) for r in rows),
            statistics.median(float(r[1]) for r in rows), len(rows))
server, floor = read(sys.argv[1]), read(sys.argv[2])
print(f"medians of {server[2]} runs each:")
print(f"  porthos-server: {server[0]:8.0f} req/s, p99 {server[1]:.3f} ms")
print(f"  floor:          {floor[0]:8.0f} req/s, p99 {floor[1]:.3f} ms")
print(f"  ratio (server / floor): throughput {server[0] / floor[0]:.2f}, p99 {server[1] / floor[1]:.2f}")
EOF
