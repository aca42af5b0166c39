#!/usr/bin/env bash
# The test command: installs the Debian packages, builds, and runs the tests with CTest.
#   scripts/test.sh                    release-with-debug-info build of everything in build/,
#                                      every test
#   scripts/test.sh --sanitize         address + undefined sanitizers in build-asan/, every test
#                                      (no benchmarks)
#   scripts/test.sh --sanitize=thread  ThreadSanitizer in build-tsan/: the daemon, API and ptzcovd
#                                      tests, and the processes they start (ptzcov, ptzcovd), and
#                                      the core's thread pool
# Extra arguments after the mode go to ctest (e.g. -L unit).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mode=${1:-}
case "$mode" in
  --sanitize | --sanitize=address,undefined | --sanitize=thread) shift ;;
  "" | -*) mode= ;;
esac
"$root/scripts/install-deps.sh"
# -O1 -g1 (line tables) under the sanitizers, as their documentation suggests: reports keep
# file:line while the build, most of CI's time, is cheaper (on api/src/websocket_session.cpp,
# timed under load: -O1 about 18 % and -g1 about 24 % less than -O2 -g).
sanitizer_flags="-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
ctest_args=()
case "$mode" in
  --sanitize | --sanitize=address,undefined)
    export PTZCOV_BUILD_DIR=${PTZCOV_BUILD_DIR:-$root/build-asan}
    export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
    export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
    "$root/scripts/build.sh" -DPTZCOV_SANITIZE=address,undefined -DPTZCOV_BUILD_BENCH=OFF \
      "$sanitizer_flags"
    ;;
  --sanitize=thread)
    export PTZCOV_BUILD_DIR=${PTZCOV_BUILD_DIR:-$root/build-tsan}
    # Every process writes its reports to a file of its own, so that a race in a child process
    # (camsim, ptzcovd), whose exit status a test may not look at, still fails the run below.
    reports="$PTZCOV_BUILD_DIR/tsan-reports"
    rm -rf "$reports"
    mkdir -p "$reports"
    export TSAN_OPTIONS=${TSAN_OPTIONS:-second_deadlock_stack=1:history_size=4:log_path=$reports/tsan:suppressions=$root/tests/tsan.supp}
    PTZCOV_TARGETS="daemon_tests api_tests ptzcovd_tests coverage_tests" \
      "$root/scripts/build.sh" -DPTZCOV_SANITIZE=thread -DPTZCOV_BUILD_BENCH=OFF "$sanitizer_flags"
    # The core's thread pool too: its hand-over spins before it sleeps.
    ctest_args=(-R '^((daemon|api|ptzcovd)\.|coverage\.WorkerPool\.)')
    ;;
  *)
    export PTZCOV_BUILD_DIR=${PTZCOV_BUILD_DIR:-$root/build}
    "$root/scripts/build.sh"
    ;;
esac
status=0
ctest --test-dir "$PTZCOV_BUILD_DIR" --output-on-failure -j 2 --timeout 600 "${ctest_args[@]}" "$@" ||
  status=$?
if [ "$mode" = --sanitize=thread ] && [ -n "$(ls -A "$reports")" ]; then
  echo "!! ThreadSanitizer reports (one file per process) in $reports:" >&2
  cat "$reports"/* >&2
  status=1
fi
exit "$status"
