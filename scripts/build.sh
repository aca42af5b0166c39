#!/usr/bin/env bash
# Configures and builds ptzcov into build/ (or $PTZCOV_BUILD_DIR) with Ninja, two jobs.
# Extra arguments go to the CMake configure step, e.g. -DPTZCOV_SANITIZE=ON.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${PTZCOV_BUILD_DIR:-$root/build}
mkdir -p "$build"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=${PTZCOV_BUILD_TYPE:-RelWithDebInfo} "$@" > "$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j "${PTZCOV_JOBS:-2}"
