#!/usr/bin/env bash
# Static checks, as CI runs them: the checked-in .clang-format (no diff), .clang-tidy on every
# source of the libraries and the server (needs build/compile_commands.json: scripts/build.sh),
# and the OpenAPI spec with a real validator (scripts/lint_spec.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t sources < <(git ls-files '*.cpp' '*.hpp')
if ! clang-format-14 --dry-run -Werror "${sources[@]}" 2>/tmp/porthos-format.log; then
  head -40 /tmp/porthos-format.log >&2
  echo "lint: clang-format: run clang-format-14 -i on the files above" >&2
  exit 1
fi
[ -f build/compile_commands.json ] || { echo "lint: build first (scripts/build.sh)" >&2; exit 1; }
if ! run-clang-tidy-14 -p build -quiet -j"${JOBS:-2}" \
    'server/.*\.cpp$|api/src/.*\.cpp$|common/src/.*\.cpp$|planning/src/.*\.cpp$' \
    >/tmp/porthos-tidy.log 2>&1; then
  grep -E "(warning|error):" /tmp/porthos-tidy.log | sed 's/\x1b\[[0-9;]*m//g' | sort -u | head -60 >&2
  echo "lint: clang-tidy found the problems above" >&2
  exit 1
fi
scripts/lint_spec.sh
echo "lint: clean" >&2
