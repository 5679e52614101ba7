#!/usr/bin/env bash
# Runs the whole test suite (ctest, as scripts/test.sh step 1 runs it) N times in a row on the
# current build and prints one line per run, then how many were clean. Nothing is retried: a
# run with any failure counts as failed, and its log is kept.
#   scripts/repeat_tests.sh [N=10] [log dir=build/repeat]
set -uo pipefail
cd "$(dirname "$0")/.."
runs=${1:-10}
logs=${2:-build/repeat}
mkdir -p "$logs"
echo "commit $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- || echo ' (uncommitted changes)'), $runs runs"
clean=0
for i in $(seq 1 "$runs"); do
  start=$(date +%s)
  ctest --test-dir build --output-on-failure -j"${JOBS:-2}" >"$logs/run$i.log" 2>&1
  rc=$?
  summary=$(grep -E 'tests passed' "$logs/run$i.log")
  echo "run $i: exit $rc in $(($(date +%s) - start)) s: $summary"
  [ "$rc" -eq 0 ] && clean=$((clean + 1))
done
echo "$clean of $runs runs clean (logs in $logs)"
[ "$clean" -eq "$runs" ]
