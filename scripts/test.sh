#!/usr/bin/env bash
# Quick start 2: install the Debian packages (as root), build, and run every check CI runs:
#   1. the test suite (GoogleTest unit tests, pytest API / end-to-end tests against the real
#      server) on the release build;
#   2. static checks: clang-format, clang-tidy, the OpenAPI linter (scripts/lint.sh);
#   3. the unit tests again under ASan + UBSan (scripts/sanitize.sh, a clang build; the API and
#      sweep tests under ASan are `scripts/sanitize.sh address -L 'api|sweep'`: some of their
#      wall-clock bounds do not hold yet at the sanitizer's speed);
#   4. every fuzz target for FUZZ_SECONDS each (default 10; scripts/fuzz.sh runs them longer).
# Exits non-zero on any failure. `scripts/test.sh --quick` runs step 1 only. Extra arguments
# go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=false
if [ "${1:-}" = --quick ]; then
  quick=true
  shift
fi
step() { echo "== $* ($(date +%H:%M:%S))" >&2; }
step deps
scripts/deps.sh
step build
scripts/build.sh
step tests
ctest --test-dir build --output-on-failure -j"${JOBS:-2}" "$@"
$quick && exit 0
step lint
scripts/lint.sh
step sanitizers
scripts/sanitize.sh address -L unit "$@"
step fuzz
scripts/fuzz.sh "${FUZZ_SECONDS:-10}"
step done
