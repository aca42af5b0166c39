#!/bin/sh
# Runs the dashboard's browser test; installs the locked playwright-core first if needed.
# Stays in the caller's directory so that relative PTZCOV_BIN/PTZCOVD_BIN paths keep working.
set -eu
here="$(cd "$(dirname "$0")" && pwd)"
if [ ! -d "$here/node_modules/playwright-core" ]; then
  (cd "$here" && npm ci --no-audit --no-fund)
fi
exec node --test "$here/dashboard.test.mjs"
