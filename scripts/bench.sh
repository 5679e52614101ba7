#!/usr/bin/env bash
# Runs the benchmarks and prints their figures (see docs/BENCHMARKS.md). Not part of the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null

# Starts a server (extra args), waits for its port; sets $port and $server. Every server started
# is stopped on exit (stop_server stops the current one).
servers=()
start_server() {
  log=$(mktemp)
  build/bin/porthos-server --port 0 "$@" >"$log" 2>/dev/null &
  server=$!
  servers+=("$server")
  for _ in $(seq 100); do grep -q listening "$log" && break; sleep 0.1; done
  port=$(sed -n 's/.*:\([0-9]*\)$/\1/p' "$log")
  rm -f "$log"
}
stop_server() { kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; }
trap 'for s in "${servers[@]}"; do kill "$s" 2>/dev/null || true; done' EXIT

echo "== simulation loop (issue 2)"
build/bin/porthos-bench-sim empty 3

echo "== /v1/state under load, server at rtf 1, default configuration (OctoMap on)"
start_server
build/bin/porthos-bench-http "$port" 16 10 /v1/state
build/bin/porthos-bench-http "$port" 1 5 /v1/state
build/bin/porthos-bench-http "$port" 16 10 /v1/state events
stop_server
echo "== /v1/state under load with --no-octomap (for comparison)"
start_server --no-octomap
build/bin/porthos-bench-http "$port" 16 10 /v1/state
stop_server
echo "== /v1/state under load beside the floor, a minimal Asio server, alternating (issue 18)"
scripts/bench_state_api.sh 5

echo "== perception in the render thread (issue 3)"
build/bin/porthos-bench-perception

echo "== perception through the server: table_can, OctoMap at its default rate (issue 3)"
start_server --scene table_can
curl -s -X POST "localhost:$port/v1/arm/joints" \
  --json '{"positions":{"shoulder_base":-1.2,"shoulder_pitch":0.9,"elbow_pitch":0.9}}' >/dev/null
build/bin/porthos-bench-http "$port" 0 20
curl -s "localhost:$port/v1/octomap/stats"; echo
build/bin/porthos-bench-http "$port" 1 10 "/v1/render?kind=depth&width=320&height=240"
build/bin/porthos-bench-http "$port" 4 10 "/v1/render?kind=depth&width=320&height=240"
build/bin/porthos-bench-http "$port" 4 10 "/v1/render?kind=rgb&width=640&height=480"
stop_server

echo "== the live OctoMap at Kinect rate: table_can, --octomap-rate 30 (issue 18)"
# Frames integrated per second of wall time and their mean integration time, idle and under the
# 16-client /v1/state load, with the real-time factor of each run.
octomap_window() {  # prints frames/s and mean ms over the bench-http run given as arguments
  before=$(curl -s "localhost:$port/v1/octomap/stats")
  t0=$(date +%s.%N)
  build/bin/porthos-bench-http "$@"
  t1=$(date +%s.%N)
  after=$(curl -s "localhost:$port/v1/octomap/stats")
  /usr/bin/python3 -c 'import json,sys; a=json.loads(sys.argv[1]); b=json.loads(sys.argv[2]); t=float(sys.argv[4])-float(sys.argv[3]); n=b["frames_integrated"]-a["frames_integrated"]; m=(b["mean_integration_ms"]*b["frames_integrated"]-a["mean_integration_ms"]*a["frames_integrated"])/n; print(f"octomap: {n} frames in {t:.1f} s = {n/t:.1f} frames/s, integration mean {m:.2f} ms")' "$before" "$after" "$t0" "$t1"
}
start_server --scene table_can --octomap-rate 30
curl -s -X POST "localhost:$port/v1/arm/joints" \
  --json '{"positions":{"shoulder_base":-1.2,"shoulder_pitch":0.9,"elbow_pitch":0.9}}' >/dev/null
sleep 2
octomap_window "$port" 0 10
octomap_window "$port" 16 10 /v1/state
stop_server

echo "== arm planning, thesis table 4.2 (issue 4)"
build/bin/porthos-bench-arm-planning 20 build/arm_benchmark

echo "== real-time factor while the planning worker is busy: table_can at rtf 1 (issue 4)"
start_server --scene table_can
# PRMstar plans for its whole 2 s budget: twelve back to back keep the worker busy throughout.
( for _ in $(seq 12); do
    curl -s -X POST "localhost:$port/v1/plan" --json '{"goal":{"joints":{"elbow_pitch":0.8}},
      "planner":"PRMstar","timeout":2,"wait":true}' | grep -o '"planning_time":[0-9.]*'
  done ) > build/planning_busy.log &
planning=$!
sleep 1
build/bin/porthos-bench-http "$port" 0 20
wait $planning || true
echo "planning times of the twelve plans (s; the worker was busy for their sum):"
tr '\n' ' ' < build/planning_busy.log; echo
# The claim is a worker busy for the whole 20 s window that began 1 s after the first plan.
sed 's/.*://' build/planning_busy.log | /usr/bin/python3 -c 'import sys; t=[float(x) for x in sys.stdin if x.strip()]; s=sum(t); print(f"{len(t)} plans, busy {s:.1f} s of the 21 s from the first plan to the window end: " + ("covers the window" if len(t) == 12 and s >= 21 else "DOES NOT cover the window"))'
stop_server

echo "== base planning, thesis table 4.1 in narrow_passage (issue 5)"
build/bin/porthos-bench-base-planning 20 build/base_benchmark

echo "== whole-body plans against drive-then-reach, two_tables (issue 14)"
build/bin/porthos-bench-whole-body 20
