# Shared by the packaging tests: skipping (exit 77, CTest's SKIP_RETURN_CODE), checks that fail
# naming what differs, and a throwaway systemd: a real systemd booted as PID 1 of a PID + mount
# namespace over an overlay of the host's root (writes land in a tmpfs and vanish with it), so
# that dpkg, systemd-sysusers and the unit's sandbox run for real without touching the host.
# The network namespace is the host's: loopback servers on the host are reachable from inside.

SKIP=77
failures=0

skip() {
  echo "SKIP: $*"
  exit "$SKIP"
}
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
pass() { echo "ok: $*"; }
# check_eq WHAT EXPECTED ACTUAL
check_eq() {
  if [ "$2" = "$3" ]; then pass "$1: $3"; else fail "$1: expected '$2', got '$3'"; fi
}
finish() {
  if [ "$failures" -ne 0 ]; then
    echo "$failures check(s) failed"
    exit 1
  fi
  echo "all checks passed"
}

# The package the packaging.deb fixture built (tests/packaging/make-deb.sh).
find_deb() {
  deb=$(ls "$PTZCOV_DEB_DIR"/ptzcov_*.deb 2> /dev/null | head -n 1)
  [ -n "$deb" ] || skip "no .deb in $PTZCOV_DEB_DIR (the packaging.deb fixture did not build one)"
}

need_sdboot() {
  [ "$(id -u)" -eq 0 ] || skip "not root: the throwaway systemd needs namespaces and mounts"
  command -v unshare > /dev/null && command -v nsenter > /dev/null ||
    skip "no unshare/nsenter (util-linux)"
  [ -x /lib/systemd/systemd ] || skip "no systemd (/lib/systemd/systemd)"
  unshare --pid --fork --mount --propagation private true 2> /dev/null ||
    skip "unshare --pid --mount refused here (no privileges for namespaces)"
}

# sd_boot: boots the throwaway systemd; sets sd_pid (its host PID) and sd_dir. sd_stop (also
# on exit) kills it; its mounts go with its mount namespace.
sd_boot() {
  sd_dir=$(mktemp -d /tmp/ptzcov-sdboot.XXXXXX)
  cat > "$sd_dir/boot.sh" << 'BOOT'
#!/bin/bash
set -e
d=$1
R=$d/root
U=$d/ov
mkdir -p "$R" "$U"
mount -t tmpfs tmpfs "$U"
mkdir -p "$U/upper" "$U/work"
mount -t overlay overlay -o "lowerdir=/,upperdir=$U/upper,workdir=$U/work" "$R"
mount --rbind /dev "$R/dev"
mount -t proc proc "$R/proc"
mount --rbind /sys "$R/sys"
mount -t tmpfs tmpfs "$R/run"
mount -t tmpfs tmpfs "$R/tmp"
mkdir -p "$R/etc/systemd/system"
cat > "$R/etc/systemd/system/ptzcov-test.target" << T
[Unit]
Description=ptzcov packaging test
DefaultDependencies=no
T
# pivot_root, not chroot: the kernel refuses a new user namespace (PrivateUsers=) to a process
# whose root is not its mount namespace's.
cd "$R"
mkdir -p .oldroot
pivot_root . .oldroot
umount -l /.oldroot
rmdir /.oldroot
exec env container=ptzcov-test /lib/systemd/systemd --system --unit=ptzcov-test.target \
  --log-target=console
BOOT
  chmod +x "$sd_dir/boot.sh"
  # Cgroups systemd makes in the host's (shared) hierarchy, removed again by sd_stop.
  find /sys/fs/cgroup -mindepth 1 -type d 2> /dev/null | sort > "$sd_dir/cgroups.before"
  unshare --pid --fork --mount --propagation private "$sd_dir/boot.sh" "$sd_dir" \
    > "$sd_dir/console.log" 2>&1 &
  sd_unshare=$!
  trap sd_stop EXIT
  sd_pid=
  local i state
  for i in $(seq 1 100); do
    sd_pid=$(cat "/proc/$sd_unshare/task/$sd_unshare/children" 2> /dev/null | awk '{print $1}')
    [ -n "$sd_pid" ] && [ "$(cat "/proc/$sd_pid/comm" 2> /dev/null)" = systemd ] && break
    sd_pid=
    sleep 0.1
  done
  [ -n "$sd_pid" ] || {
    cat "$sd_dir/console.log"
    skip "the throwaway systemd did not start (console above)"
  }
  for i in $(seq 1 150); do
    state=$(in_root systemctl is-system-running 2> /dev/null || true)
    case "$state" in running | degraded) break ;; esac
    sleep 0.2
  done
  case "$state" in
    running | degraded) echo "throwaway systemd: PID $sd_pid on the host, $state" ;;
    *)
      cat "$sd_dir/console.log"
      skip "the throwaway systemd did not come up (is-system-running: '$state')"
      ;;
  esac
}

# in_root CMD...: runs CMD in the throwaway root (its mounts, its PID namespace, its systemd).
in_root() { nsenter -t "$sd_pid" -m -p --root --wd "$@"; }

sd_stop() {
  [ -n "${sd_unshare:-}" ] || return 0
  cd /
  if [ -n "${sd_pid:-}" ]; then
    # PID 1 of the namespace: its end takes every process of the namespace with it.
    kill -KILL "$sd_pid" 2> /dev/null || true
  fi
  wait "$sd_unshare" 2> /dev/null || true
  sd_unshare=
  # The namespace's last processes may still be on their way out: a cgroup goes once empty.
  local i left
  for i in $(seq 1 50); do
    find /sys/fs/cgroup -mindepth 1 -type d 2> /dev/null | sort > "$sd_dir/cgroups.after"
    left=$(comm -13 "$sd_dir/cgroups.before" "$sd_dir/cgroups.after" | sort -r)
    [ -n "$left" ] || break
    for g in $left; do rmdir "$g" 2> /dev/null || true; done
    sleep 0.1
  done
  [ -z "$left" ] || echo "NOTE: cgroups the throwaway systemd made are still there: $left"
  # Only the empty mount points are left on the host's side.
  rm -rf "$sd_dir"
}

# Copies a host file into the throwaway root (the host does not see the namespace's mounts).
put_file() { in_root sh -c "cat > '$2'" < "$1"; }

# The system's files (not /proc, /sys, /dev, /run, /tmp, /work ...) as "mode owner group path".
system_files() {
  in_root find /etc /usr /lib /lib64 /bin /sbin /var /opt /srv /root /home -xdev \
    \( -path /var/lib/dpkg -o -path /var/log -o -path /var/cache -o -path /var/tmp \) \
    -prune -o -printf '%p\n' 2> /dev/null | sort
}
