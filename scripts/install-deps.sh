#!/usr/bin/env bash
# Installs every Debian package ptzcov needs to build, test, benchmark and run (Debian 12).
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config clang-format ccache
  libeigen3-dev
  libboost1.81-dev
  nlohmann-json3-dev
  libapriltag-dev
  libopencv-dev
  libsystemd-dev
  libxml2-dev
  libssl-dev
  openssl
  libpng-dev
  libjpeg62-turbo-dev
  libgtest-dev libgmock-dev googletest
  libbenchmark-dev
  clang libclang-rt-14-dev
  python3-numpy
  python3-websocket
  nodejs
  wrk
  curl
  chromium
  lintian
)
if [ "$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm ships inside some nodejs builds (NodeSource) and separately in Debian's: add it only when
# missing, so that apt never tries to replace a NodeSource nodejs.
command -v npm > /dev/null 2>&1 || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
