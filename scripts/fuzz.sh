#!/usr/bin/env bash
# Runs every libFuzzer target for SECONDS each (default 60), from the seed corpus in
# tests/fuzz/corpus (copied: the repository's corpus is not changed). Builds build-asan first
# (scripts/sanitize.sh's tree: ASan + UBSan + fuzzer coverage). A finding stops with the input
# that triggered it saved as build-asan/fuzz/<target>/crash-*.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
[ $# -gt 0 ] && shift
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(json_bodies plan_requests routes targets_and_queries http scene_text urdf)
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DPORTHOS_SANITIZE="address,undefined" -DPORTHOS_FUZZ=ON >/dev/null
cmake --build build-asan -j"${JOBS:-2}" --target "${targets[@]/#/porthos-fuzz-}"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=1"
supp="$PWD/tests/sanitizers"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp"
for target in "${targets[@]}"; do
  work="build-asan/fuzz/$target"
  rm -rf "$work/corpus"
  mkdir -p "$work/corpus"
  cp tests/fuzz/corpus/"$target"/* "$work/corpus/"
  echo "fuzz: $target for ${seconds} s" >&2
  (cd "$work" && "../../bin/porthos-fuzz-$target" -max_total_time="$seconds" -timeout=10 \
     -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 corpus 2>&1 | tail -12)
  if ls "$work"/crash-* "$work"/timeout-* "$work"/oom-* >/dev/null 2>&1; then
    echo "fuzz: $target found a failing input: $(ls "$work"/crash-* "$work"/timeout-* "$work"/oom-* 2>/dev/null)" >&2
    exit 1
  fi
done
echo "fuzz: no findings" >&2
