# Sourced by scripts/build.sh and scripts/fuzz.sh with $root (the clone) and $build set: puts the
# CMake arguments that make every compile go through ccache, when it is installed, in the array
# ccache_args, and exports its settings. The cache lives outside the clone ($CCACHE_DIR, default
# ~/.cache/ccache) and is keyed by the preprocessed source and the full command line, so a clean
# checkout builds exactly what it would build without it, only sooner when the same bytes were
# compiled before. PTZCOV_CCACHE=0 turns it off.
ccache_args=(-DCMAKE_CXX_COMPILER_LAUNCHER=)
if [ "${PTZCOV_CCACHE:-1}" != 0 ] && command -v ccache > /dev/null 2>&1; then
  ccache_args=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Paths under the clone are hashed relative to it, and the working directory is left out of
  # the hash of -g compiles, so that another clone (CI's) of the same sources hits. The cost: an
  # object from the cache names the first clone's directory as its DWARF compilation directory
  # (its file names stay relative, so a debugger started in the source tree still finds them).
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root}
  export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-true}
  # This build's own hit counts (the shared cache's totals mix every developer's builds).
  export CCACHE_STATSLOG=$build/ccache-stats.log
  mkdir -p "$build"
  rm -f "$CCACHE_STATSLOG"
fi

# Prints this build's hits and misses (after the build).
ccache_report() {
  if [ -n "${CCACHE_STATSLOG:-}" ] && [ -f "$CCACHE_STATSLOG" ]; then
    echo "ccache, this build: $(ccache --show-log-stats 2> /dev/null | grep -E '^ *(Hits|Misses):' |
      tr -s ' ' | paste -sd ';')"
  fi
}
