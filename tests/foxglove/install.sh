#!/usr/bin/env bash
# Installs the Foxglove client check's npm packages (tests/foxglove/node_modules) from the
# committed package-lock.json, only when node_modules is missing or older than the lock file.
# Works from any directory. Needs node and npm on PATH (Node.js 20).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

if [[ ! -d node_modules || package-lock.json -nt node_modules ]]; then
  echo "tests/foxglove: npm ci" >&2
  npm ci --no-audit --no-fund
  # npm ci may leave node_modules' own mtime older than the lock file (it reuses the folder):
  # mark it up to date so the next run skips the install.
  touch node_modules
fi
