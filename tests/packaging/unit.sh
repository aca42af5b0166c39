#!/usr/bin/env bash
# packaging.unit: the unit as packaged. `systemd-analyze security --offline=yes` rates it 2.0 or
# better, and the figure is the one packaging/README.md gives; `systemd-analyze verify` accepts
# it, run where the package's files are in place (a private mount namespace with the package's
# /usr/bin and unit laid over the system's: root only, else this part skips).
set -uo pipefail
source "$(dirname "$0")/lib.sh"
find_deb
command -v systemd-analyze > /dev/null || skip "no systemd-analyze"
x=$(mktemp -d /tmp/ptzcov-unit.XXXXXX)
trap 'rm -rf "$x"' EXIT
dpkg-deb -x "$deb" "$x"

out=$(systemd-analyze security --offline=yes --root="$x" ptzcovd.service 2>&1)
figure=$(echo "$out" | sed -n 's/.*Overall exposure level for ptzcovd.service: \([0-9.]*\).*/\1/p')
echo "$out" | grep -v '✓'
if [ -n "$figure" ] && awk -v f="$figure" 'BEGIN {exit !(f <= 2.0)}'; then
  pass "systemd-analyze security --offline=yes: $figure (<= 2.0)"
else fail "systemd-analyze security --offline=yes: '$figure', not <= 2.0"; fi
grep -q "exposure level $figure" "$PTZCOV_SOURCE_DIR/packaging/README.md" &&
  pass "packaging/README.md gives the figure $figure" ||
  fail "packaging/README.md does not say \"exposure level $figure\""

if [ "$(id -u)" -ne 0 ] || ! unshare --mount --propagation private true 2> /dev/null; then
  [ "$failures" -eq 0 ] || finish
  skip "systemd-analyze verify needs root here (a mount namespace with the package's files)"
fi
verify=$(unshare --mount --propagation private sh -c '
  set -e
  mount -t overlay overlay -o "lowerdir=$1/usr/bin:/usr/bin" /usr/bin
  mount -t overlay overlay -o "lowerdir=$1/lib/systemd/system:/lib/systemd/system" /lib/systemd/system
  systemd-analyze verify ptzcovd.service' sh "$x" 2>&1)
status=$?
[ "$status" -eq 0 ] && [ -z "$verify" ] && pass "systemd-analyze verify ptzcovd.service: no complaint" ||
  fail "systemd-analyze verify ptzcovd.service (exit $status): $verify"
finish
