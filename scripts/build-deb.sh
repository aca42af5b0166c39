#!/usr/bin/env bash
# Builds the Debian package from a clean tree: a release build of ptzcovd and ptzcov in its own
# directory (build-deb/, or $PTZCOV_DEB_BUILD_DIR; prefix /usr, no tests, no benchmarks), then
# `cpack -G DEB`. Prints the .deb's path on the last line. Extra arguments go to the CMake
# configure step.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${PTZCOV_DEB_BUILD_DIR:-$root/build-deb}
# CMAKE_SKIP_INSTALL_ALL_DEPENDENCY: cpack installs what was built, without building "all".
PTZCOV_BUILD_DIR=$build PTZCOV_BUILD_TYPE=Release PTZCOV_TARGETS="ptzcovd ptzcov" \
  "$root/scripts/build.sh" -DCMAKE_INSTALL_PREFIX=/usr -DPTZCOV_BUILD_TESTS=OFF \
  -DPTZCOV_BUILD_BENCH=OFF -DCMAKE_SKIP_INSTALL_ALL_DEPENDENCY=ON "$@"
rm -rf "$build/deb"
(cd "$build" && cpack -G DEB -B "$build/deb" > "$build/cpack.log" 2>&1) || {
  cat "$build/cpack.log"
  exit 1
}
ls "$build"/deb/ptzcov_*.deb
