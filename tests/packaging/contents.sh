#!/usr/bin/env bash
# packaging.contents: what `dpkg-deb -c` lists is expected-contents.txt (mode, owner, path),
# plus any docs/*.md in /usr/share/doc/ptzcov; the control part has the conffile, the maintainer
# scripts, and dependencies from dpkg-shlibdeps.
set -uo pipefail
source "$(dirname "$0")/lib.sh"
find_deb
here=$(cd "$(dirname "$0")" && pwd)
listed=$(dpkg-deb -c "$deb" | awk '{print $1, $2, $6}' | sort)
expected=$(sort "$here/expected-contents.txt")
missing=$(comm -23 <(echo "$expected") <(echo "$listed"))
extra=$(comm -13 <(echo "$expected") <(echo "$listed") |
  grep -vE '^-rw-r--r-- root/root \./usr/share/doc/ptzcov/[A-Za-z0-9_.-]+\.md$' || true)
[ -z "$missing" ] && pass "every expected entry is listed ($(echo "$expected" | wc -l))" ||
  fail "not in the package (or another mode/owner): ${missing//$'\n'/; }"
[ -z "$extra" ] && pass "nothing unexpected ($(echo "$listed" | wc -l) entries)" ||
  fail "unexpected in the package: ${extra//$'\n'/; }"
for f in "$PTZCOV_SOURCE_DIR"/docs/*.md; do
  [ -e "$f" ] || continue
  echo "$listed" | grep -q " \./usr/share/doc/ptzcov/$(basename "$f")$" &&
    pass "docs/$(basename "$f") is in /usr/share/doc/ptzcov" || fail "docs/$(basename "$f") is not packaged"
done

check_eq "conffiles" /etc/ptzcov/ptzcovd.json "$(dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./conffiles)"
for s in postinst prerm postrm; do
  check_eq "$s in the control part" "-rwxr-xr-x root/root ./$s" \
    "$(dpkg-deb --ctrl-tarfile "$deb" | tar -tv ./$s | awk '{print $1, $2, $6}')"
done
check_eq "Package Version Architecture" "ptzcov 0.1.0-1 amd64" \
  "$(dpkg-deb -f "$deb" Package Version Architecture | cut -d' ' -f2 | tr '\n' ' ' | sed 's/ $//')"
depends=$(dpkg-deb -f "$deb" Depends)
for lib in 'systemd (>= 247)' libc6 libstdc++6 libopencv-core libssl3 libsystemd0 libxml2; do
  [[ "$depends" == *"$lib"* ]] && pass "Depends names $lib" || fail "Depends lacks $lib: $depends"
done
changelog=$(dpkg-deb --fsys-tarfile "$deb" | tar -xO ./usr/share/doc/ptzcov/changelog.Debian.gz | gzip -dc | head -n 1)
check_eq "changelog.Debian.gz's first line" "ptzcov (0.1.0-1) bookworm; urgency=medium" "$changelog"
copyright=$(dpkg-deb --fsys-tarfile "$deb" | tar -xO ./usr/share/doc/ptzcov/copyright | head -n 1)
check_eq "copyright (DEP-5)" "Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/" "$copyright"
finish
