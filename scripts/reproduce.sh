#!/usr/bin/env bash
# Regenerates docs/REPRODUCTION.md and docs/figures/ from live runs: the thesis's experiment 2
# (base around the cylinder, both controllers), table 4.1 (base planners, narrow passage),
# table 4.2 (arm planners, OctoMap only, with and without the orientation constraint),
# figures 4.1-4.8 (arm tracking in both arm modes), fig 4.11 (narrow-passage paths), the
# pick-and-place cycle (bench/bench_pick_place.py in two_tables and table_pick) and headless
# snapshots of every scene. Every number in the report comes from this run.
#
# Needs a built tree (scripts/build.sh; this script does not build) and Debian's python3 with
# python3-matplotlib (scripts/deps.sh). Bounded time: about 15 minutes on 2 cores for the full
# run (11 minutes measured on a loaded machine: table 4.2 about 7, table 4.1 about 3, the rest
# about 1.5). Each benchmark is stopped after 10 minutes, so a run never exceeds about 22; a step
# that fails or overruns is reported in the page while the others still run. --quick (3 runs
# per planner instead of 20, 2 seeds for experiment 2) takes under 2 minutes, for checking.
#
#   scripts/reproduce.sh [--quick] [--note TEXT] [--figures DIR] [--report FILE] [--raw DIR]
#
# Raw outputs (bench tables, OMPL benchmark logs) go to build/reproduce/. Exit status 1 when a
# step failed (the report says which).
set -euo pipefail
cd "$(dirname "$0")/.."

for binary in porthos-server porthos-snapshot porthos-bench-arm-planning porthos-bench-base-planning; do
  if [ ! -x "build/bin/$binary" ]; then
    echo "reproduce: build/bin/$binary is missing: build first (scripts/build.sh)" >&2
    exit 2
  fi
done
# Debian's interpreter: the python3 first on PATH may lack Debian's packages (docs: PITFALLS).
PYTHON=/usr/bin/python3
if ! "$PYTHON" -c 'import matplotlib, numpy' 2>/dev/null; then
  echo "reproduce: $PYTHON lacks matplotlib; run scripts/deps.sh as root" >&2
  exit 2
fi

started=$(date +%s)
status=0
"$PYTHON" scripts/reproduce/main.py "$@" || status=$?
echo "reproduce: $(( $(date +%s) - started )) s wall clock" >&2
exit "$status"
