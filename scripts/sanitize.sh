#!/usr/bin/env bash
# Builds Porthos with sanitizers (clang 14) and runs the test suite under them.
#   scripts/sanitize.sh            ASan + UBSan (and libFuzzer coverage, for scripts/fuzz.sh)
#                                  into build-asan; every test (unit and API) must pass.
#   scripts/sanitize.sh thread     TSan into build-tsan; the concurrency tests (the simulation
#                                  loop, the job manager, the executors, the server's life cycle).
# Extra arguments go to ctest. Findings fail the run (-fno-sanitize-recover, halt_on_error).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-address}
[ $# -gt 0 ] && shift
case "$mode" in
  address) dir=build-asan; sanitize="address,undefined"; fuzz=ON ;;
  thread) dir=build-tsan; sanitize="thread"; fuzz=OFF ;;
  *) echo "usage: $0 [address|thread] [ctest args]" >&2; exit 2 ;;
esac
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DPORTHOS_SANITIZE="$sanitize" -DPORTHOS_FUZZ="$fuzz" >/dev/null
cmake --build "$dir" -j"${JOBS:-2}"
supp="$PWD/tests/sanitizers"
export PORTHOS_SANITIZE="$sanitize"  # the tests that cannot run under a sanitizer skip
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp"
# Sanitized code runs several times slower: planners and waits get more wall time.
export PORTHOS_TEST_SLOWDOWN=${PORTHOS_TEST_SLOWDOWN:-4}
if [ "$mode" = thread ]; then
  ctest --test-dir "$dir" --output-on-failure -j1 \
    -R 'SimLoop|JobManager|ArmExecution|BaseExecution|api_contract' "$@"
else
  ctest --test-dir "$dir" --output-on-failure -j"${JOBS:-2}" "$@"
fi
