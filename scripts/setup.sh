#!/usr/bin/env bash
# Installs the Debian 12 packages eacik needs, only those that are missing. Idempotent.
# Usage: scripts/setup.sh [extra packages...]   (scripts/memcheck.sh adds valgrind)
set -euo pipefail

# clang-14 and libclang-rt-14-dev (libFuzzer) are for the fuzzer that scripts/test.sh runs.
packages=(
  build-essential cmake pkg-config
  libeigen3-dev liburdfdom-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  liborocos-kdl-dev
  libmujoco-dev
  python3-matplotlib
  clang-14 libclang-rt-14-dev
  "$@"
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "setup: missing packages and not root (no sudo): install ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
