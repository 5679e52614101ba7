#!/usr/bin/env bash
# Installs the Debian 12 packages Porthos needs to build, run and test (idempotent; run as root).
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config
  libmujoco-dev libompl-dev libfcl-dev liboctomap-dev liburdfdom-dev libtinyxml2-dev
  libeigen3-dev nlohmann-json3-dev libboost-dev libosmesa6-dev libpng-dev
  libspdlog-dev libcli11-dev libgtest-dev
  python3-pytest python3-pytest-timeout python3-hypothesis python3-jsonschema python3-yaml python3-numpy
  python3-matplotlib python3-websocket chromium
  octomap-tools ompl-demos liburdfdom-tools curl
  munge slurmctld slurmd slurm-client
  clang-14 libclang-rt-14-dev llvm-14 clang-format-14 clang-tidy-14 wrk
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "deps: missing packages ${missing[*]}; run as root (or install them) first" >&2
  exit 1
fi
echo "deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
