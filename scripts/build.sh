#!/usr/bin/env bash
# Configures and builds ptzcov into build/ (or $PTZCOV_BUILD_DIR) with Ninja, two jobs, through
# ccache when it is installed (scripts/ccache.sh). Extra arguments go to the CMake configure
# step, e.g. -DPTZCOV_SANITIZE=ON. PTZCOV_TARGETS="a b" builds only those targets (and what
# they need).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${PTZCOV_BUILD_DIR:-$root/build}
mkdir -p "$build"
source "$root/scripts/ccache.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=${PTZCOV_BUILD_TYPE:-RelWithDebInfo} \
  "${ccache_args[@]}" "$@" > "$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
targets=()
for t in ${PTZCOV_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$build" -j "${PTZCOV_JOBS:-2}" "${targets[@]}"
ccache_report
