#!/usr/bin/env bash
# Runs the benchmarks and prints their figures (see docs/BENCHMARKS.md). Not part of the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
echo "== simulation loop"
build/bin/porthos-bench-sim empty 3
echo "== /v1/state under load (server at rtf 1)"
log=$(mktemp)
build/bin/porthos-server --port 0 >"$log" 2>/dev/null &
server=$!
trap 'kill $server 2>/dev/null || true; rm -f "$log"' EXIT
for _ in $(seq 50); do grep -q listening "$log" && break; sleep 0.1; done
port=$(sed -n 's/.*:\([0-9]*\)$/\1/p' "$log")
build/bin/porthos-bench-http "$port" 16 10 /v1/state
build/bin/porthos-bench-http "$port" 1 5 /v1/state
