#!/usr/bin/env bash
# packaging.install_purge: the .deb installed and purged in a throwaway systemd root (lib.sh).
# After `dpkg -i`: the user ptzcov exists (system account, no login shell, home the state
# directory), every file has the owner and mode packaging/README.md gives, ptzcovd
# --check-config passes on the installed example as user ptzcov (and the config is unreadable to
# another user), the unit is enabled but not running. After `dpkg --purge`: the system's file
# list is what it was before, and /etc/passwd and /etc/group differ by the ptzcov lines alone
# (the account is kept; packaging/README.md says why).
set -uo pipefail
source "$(dirname "$0")/lib.sh"
find_deb
need_sdboot
sd_boot

system_files > "$sd_dir/files.before"
in_root cat /etc/passwd > "$sd_dir/passwd.before"
in_root cat /etc/group > "$sd_dir/group.before"
put_file "$deb" /tmp/ptzcov.deb
in_root dpkg -i /tmp/ptzcov.deb > "$sd_dir/dpkg-i.log" 2>&1 || {
  cat "$sd_dir/dpkg-i.log"
  fail "dpkg -i $(basename "$deb")"
  finish
}
pass "dpkg -i $(basename "$deb")"

IFS=: read -r name _ uid gid _ home shell <<< "$(in_root getent passwd ptzcov || true)"
check_eq "user ptzcov" ptzcov "$name"
check_eq "ptzcov's home" /var/lib/ptzcov "$home"
check_eq "ptzcov's shell" /usr/sbin/nologin "$shell"
if [ -n "$uid" ] && [ "$uid" -gt 0 ] && [ "$uid" -lt 1000 ]; then
  pass "ptzcov is a system account (uid $uid)"
else fail "ptzcov's uid '$uid' is not a system uid (1..999)"; fi
check_eq "group ptzcov" "ptzcov:$gid" "$(in_root getent group ptzcov | cut -d: -f1,3)"

# The documented owners and modes (packaging/README.md, "Files").
while IFS='|' read -r path want; do
  check_eq "$path" "$want" "$(in_root stat -c '%a %U:%G %F' "$path" 2>&1 || true)"
done << 'LIST'
/etc/ptzcov|750 root:ptzcov directory
/etc/ptzcov/ptzcovd.json|640 root:ptzcov regular file
/etc/ptzcov/tokens|640 root:ptzcov regular empty file
/usr/bin/ptzcovd|755 root:root regular file
/usr/bin/ptzcov|755 root:root regular file
/lib/systemd/system/ptzcovd.service|644 root:root regular file
/usr/lib/sysusers.d/ptzcov.conf|644 root:root regular file
/usr/share/ptzcov/web|755 root:root directory
/usr/share/ptzcov/web/index.html|644 root:root regular file
/usr/share/doc/ptzcov/copyright|644 root:root regular file
/usr/share/doc/ptzcov/changelog.Debian.gz|644 root:root regular file
LIST
check_eq "the shipped config is the example" \
  "$(sha256sum < "$PTZCOV_SOURCE_DIR/config/ptzcovd.example.json")" \
  "$(in_root cat /etc/ptzcov/ptzcovd.json | sha256sum)"

if out=$(in_root runuser -u ptzcov -- /usr/bin/ptzcovd --check-config /etc/ptzcov/ptzcovd.json 2>&1); then
  pass "ptzcovd --check-config /etc/ptzcov/ptzcovd.json as ptzcov: $(echo "$out" | tail -n 1)"
else fail "ptzcovd --check-config as ptzcov: $out"; fi
if out=$(in_root runuser -u nobody -- /usr/bin/ptzcovd --check-config /etc/ptzcov/ptzcovd.json 2>&1); then
  fail "user nobody read the config (the cameras' passwords): $out"
else pass "user nobody cannot read the config: $(echo "$out" | tail -n 1)"; fi

check_eq "systemctl is-enabled ptzcovd" enabled "$(in_root systemctl is-enabled ptzcovd 2>&1 || true)"
check_eq "systemctl is-active ptzcovd (installed, not started)" inactive \
  "$(in_root systemctl is-active ptzcovd 2>&1 || true)"

in_root dpkg --purge ptzcov > "$sd_dir/dpkg-purge.log" 2>&1 || {
  cat "$sd_dir/dpkg-purge.log"
  fail "dpkg --purge ptzcov"
}
system_files > "$sd_dir/files.after"
# The root is an overlay of the live host: a file the host made or removed meanwhile (a compiler
# cache, a log) is the host's change, not the package's.
left=$(comm -13 "$sd_dir/files.before" "$sd_dir/files.after" |
  while read -r p; do [ -e "$p" ] || echo "$p"; done)
gone=$(comm -23 "$sd_dir/files.before" "$sd_dir/files.after" |
  while read -r p; do [ ! -e "$p" ] || echo "$p"; done)
if [ -z "$left$gone" ]; then
  pass "after dpkg --purge the system's $(wc -l < "$sd_dir/files.after") files are those before dpkg -i"
else
  fail "dpkg --purge left the file list changed: new: [${left//$'\n'/ }] gone: [${gone//$'\n'/ }]"
fi
check_eq "/etc/passwd after purge: the kept account" "> ptzcov:x:$uid:$gid:ptzcov PTZ coverage service:/var/lib/ptzcov:/usr/sbin/nologin" \
  "$(in_root cat /etc/passwd | diff "$sd_dir/passwd.before" - | grep '^[<>]' || true)"
check_eq "/etc/group after purge: the kept group" "> ptzcov:x:$gid:" \
  "$(in_root cat /etc/group | diff "$sd_dir/group.before" - | grep '^[<>]' || true)"
check_eq "dpkg -s ptzcov after purge" "not installed" \
  "$(in_root dpkg-query -W -f='${Status}' ptzcov > /dev/null 2>&1 && echo installed || echo 'not installed')"
finish
