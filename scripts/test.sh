#!/usr/bin/env bash
# Quick start 2: install the Debian packages (as root), build, and run every test
# (GoogleTest unit tests and the pytest API / end-to-end tests against the real server).
# Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
scripts/build.sh
ctest --test-dir build --output-on-failure -j"${JOBS:-2}" "$@"
