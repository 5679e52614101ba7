#!/usr/bin/env bash
# Installs the browser check's npm packages (tests/viewer/node_modules) from the committed
# package-lock.json, only when node_modules is missing or older than the lock file. The browser
# is Debian's chromium (scripts/deps.sh), never one downloaded by Playwright.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
export PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1
if [[ ! -d node_modules || package-lock.json -nt node_modules ]]; then
  echo "tests/viewer: npm ci" >&2
  npm ci --no-audit --no-fund
  touch node_modules
fi
