#!/usr/bin/env bash
# Installs the Debian 12 packages eacik needs, only those that are missing. Idempotent.
# Usage: scripts/setup.sh [extra packages...]   (scripts/memcheck.sh adds valgrind)
# The 3D viewer (docs/viewer.md) adds node and npm where they are not on the PATH, Chromium for
# its browser test, and its pinned npm packages (viewer/node_modules, npm ci); EACIK_SETUP_VIEWER=0
# skips all of that.
set -euo pipefail
viewer=${EACIK_SETUP_VIEWER:-1}
viewer_dir="$(cd "$(dirname "$0")/.." && pwd)/viewer"

# clang-14 and libclang-rt-14-dev (libFuzzer) are for the fuzzer that scripts/test.sh runs;
# python3-dev, pybind11-dev, python3-numpy and python3-pytest for the Python bindings (python/);
# libmujoco-dev for the closed loop in MuJoCo (examples/mujoco_closed_loop.cpp).
packages=(
  build-essential cmake pkg-config
  libeigen3-dev liburdfdom-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  liborocos-kdl-dev
  libmujoco-dev
  python3-matplotlib
  python3-dev pybind11-dev python3-numpy python3-pytest
  clang-14 libclang-rt-14-dev
  "$@"
)
if [ "$viewer" != 0 ]; then
  command -v node >/dev/null 2>&1 || packages+=(nodejs)
  command -v npm >/dev/null 2>&1 || packages+=(npm)
  packages+=(chromium)
fi

# npm ci of the viewer's lock file, once per lock file version; a failure only disables the viewer.
viewer_npm() {
  [ "$viewer" != 0 ] || return 0
  local stamp="$viewer_dir/node_modules/.eacik-package-lock.json"
  if [ -f "$stamp" ] && cmp -s "$stamp" "$viewer_dir/package-lock.json"; then
    echo "setup: viewer npm packages present"
    return 0
  fi
  echo "setup: installing the viewer's npm packages (npm ci in viewer/)"
  local log
  log=$(mktemp)
  if (cd "$viewer_dir" && npm ci --no-audit --no-fund --loglevel=error) >"$log" 2>&1; then
    cp "$viewer_dir/package-lock.json" "$stamp"
  else
    echo "setup: npm ci failed; the viewer and its test are unavailable:" >&2
    tail -n 20 "$log" >&2
  fi
  rm -f "$log"
}

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  viewer_npm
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
viewer_npm
