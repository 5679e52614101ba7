#!/usr/bin/env bash
# Quick start 1: install the Debian packages (as root), build, and start the server.
# Extra arguments go to porthos-server, e.g. scripts/serve.sh --scene table_can --port 9000
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
scripts/build.sh
exec build/bin/porthos-server "$@"
