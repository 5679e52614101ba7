#!/usr/bin/env bash
# Installs the live page's npm packages (viewer/node_modules: three.js) from the committed
# package-lock.json, only when node_modules is missing or older than the lock file. The build
# (CMake) runs it, and compiles three.js into the server so the page needs no network.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
if [[ ! -d node_modules/three || package-lock.json -nt node_modules ]]; then
  echo "viewer: npm ci" >&2
  npm ci --no-audit --no-fund --loglevel=error
  touch node_modules
fi
