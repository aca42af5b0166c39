#!/usr/bin/env bash
# packaging.deb (the fixture of the other packaging tests): `cpack -G DEB` in the build
# directory the tests run from, into OUT_DIR, so that the package holds the binaries the other
# tests ran (built already: no second build in CI). scripts/build-deb.sh makes the same package
# from a clean tree.
#   make-deb.sh BUILD_DIR OUT_DIR
set -uo pipefail
source "$(dirname "$0")/lib.sh"
build=$1
out=$2
for tool in cpack dpkg-deb dpkg-shlibdeps; do
  command -v "$tool" > /dev/null || skip "no $tool (dpkg-dev) to build the .deb"
done
prefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")
if [ "$prefix" != /usr ]; then
  echo "FAIL: $build is configured with CMAKE_INSTALL_PREFIX=$prefix: its ptzcovd looks for the"
  echo "dashboard under $prefix/share, the package puts it in /usr/share (the default prefix is /usr"
  echo "since the package exists: reconfigure with -DCMAKE_INSTALL_PREFIX=/usr)"
  exit 1
fi
rm -rf "$out"
mkdir -p "$out"
if ! (cd "$build" && cpack -G DEB -B "$out" --config "$build/CPackConfig.cmake") > "$out/cpack.log" 2>&1; then
  cat "$out/cpack.log"
  echo "FAIL: cpack -G DEB in $build"
  exit 1
fi
deb=$(ls "$out"/ptzcov_*.deb 2> /dev/null | head -n 1)
[ -n "$deb" ] || {
  cat "$out/cpack.log"
  echo "FAIL: cpack made no ptzcov_*.deb in $out"
  exit 1
}
echo "ok: $deb ($(stat -c %s "$deb") bytes)"
