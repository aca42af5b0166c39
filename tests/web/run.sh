#!/bin/sh
# Runs the dashboard's browser tests (the files named, relative to this directory, else all);
# installs the locked playwright-core first if needed.
# Stays in the caller's directory so that relative PTZCOV_BIN/PTZCOVD_BIN paths keep working.
set -eu
here="$(cd "$(dirname "$0")" && pwd)"
if [ ! -d "$here/node_modules/playwright-core" ]; then
  (cd "$here" && npm ci --no-audit --no-fund)
fi
if [ "$#" -eq 0 ]; then
  set -- dashboard.test.mjs tags.test.mjs obstacles.test.mjs
fi
files=""
for f in "$@"; do
  files="$files $here/$f"
done
# shellcheck disable=SC2086 # the paths are this directory's own file names, without spaces
exec node --test $files
