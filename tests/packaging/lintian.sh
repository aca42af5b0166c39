#!/usr/bin/env bash
# packaging.lintian: lintian finds no error in the .deb, and every warning it gives is one that
# packaging/README.md ("lintian") lists with its justification (a new warning fails until it is
# fixed or justified there).
set -uo pipefail
source "$(dirname "$0")/lib.sh"
find_deb
command -v lintian > /dev/null || skip "no lintian (scripts/install-deps.sh installs it)"
readme="$PTZCOV_SOURCE_DIR/packaging/README.md"
out=$(lintian --no-cfg "$deb" 2>&1)
status=$?
echo "$out"
errors=$(echo "$out" | grep '^E:' || true)
[ -z "$errors" ] && pass "lintian: no error (exit $status)" || fail "lintian errors: $errors"
case $status in 0 | 2) ;; *) fail "lintian itself failed (exit $status)" ;; esac
for tag in $(echo "$out" | awk '$1 == "W:" {print $3}' | sort -u); do
  grep -q -- "\`$tag\`" "$readme" && pass "warning $tag is justified in packaging/README.md" ||
    fail "warning $tag is not listed in packaging/README.md (fix it or justify it there)"
done
finish
