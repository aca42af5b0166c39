#!/bin/sh
# Runs the npm-onvif interoperability test; installs the locked client first if needed.
set -eu
cd "$(dirname "$0")"
if [ ! -d node_modules/onvif ]; then
  npm ci --no-audit --no-fund
fi
exec node --test
