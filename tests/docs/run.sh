#!/bin/sh
# Runs one of the docs tests (a file of this directory, or "lint" for redocly lint); installs the
# locked npm tooling (@redocly/cli, @stoplight/prism-cli, ws) first if needed.
# Stays in the caller's directory so that relative PTZCOV_BIN/PTZCOVD_BIN paths keep working.
set -eu
here="$(cd "$(dirname "$0")" && pwd)"
if [ ! -x "$here/node_modules/.bin/prism" ] || [ ! -x "$here/node_modules/.bin/redocly" ] \
   || [ ! -d "$here/node_modules/ws" ]; then
  (cd "$here" && npm ci --no-audit --no-fund)
fi
# No telemetry or update checks from the tools: CI reaches the npm registry and nothing else.
export REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_UPDATE_NOTICE=true
if [ "$1" = lint ]; then
  # The recommended rules; warnings are printed, an error fails.
  exec "$here/node_modules/.bin/redocly" lint --extends=recommended --format=stylish \
    "${PTZCOV_SOURCE_DIR:-$here/../..}/api/openapi.json"
fi
exec node --test "$here/$1"
