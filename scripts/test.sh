#!/usr/bin/env bash
# The test command: installs the Debian packages, builds, and runs every test with CTest.
#   scripts/test.sh               release-with-debug-info build in build/
#   scripts/test.sh --sanitize    address + undefined sanitizers in build-asan/
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
if [ "${1:-}" = "--sanitize" ]; then
  export PTZCOV_BUILD_DIR=${PTZCOV_BUILD_DIR:-$root/build-asan}
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  # -O1 -g1 (line tables), as the sanitizers' documentation suggests: reports keep file:line
  # while the build, most of CI's time, is cheaper (on api/src/websocket_session.cpp, timed
  # under load: -O1 about 18 % and -g1 about 24 % less than -O2 -g).
  "$root/scripts/build.sh" -DPTZCOV_SANITIZE=ON -DPTZCOV_BUILD_BENCH=OFF \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
else
  export PTZCOV_BUILD_DIR=${PTZCOV_BUILD_DIR:-$root/build}
  "$root/scripts/build.sh"
fi
ctest --test-dir "$PTZCOV_BUILD_DIR" --output-on-failure -j 2 --timeout 600
