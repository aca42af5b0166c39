#!/usr/bin/env bash
# packaging.hardened_daemon: ptzcovd from the .deb, started by systemd from the installed unit
# with its whole sandbox (User=ptzcov, ProtectSystem=strict, SystemCallFilter=, an empty
# capability set, ...), in a throwaway systemd root (lib.sh), against camsim on the host's
# loopback. It must come up (Type=notify), iterate, answer the API and the dashboard, persist a
# PUT /density into /var/lib/ptzcov/accepted.json, take `systemctl reload`, stop cleanly, and
# log no denial; a port below 1024 is refused, and served with packaging/README.md's drop-in;
# then `dpkg --purge` takes /etc/ptzcov and /var/lib/ptzcov away. Whatever the
# daemon needs and the sandbox forbids fails here.
set -uo pipefail
source "$(dirname "$0")/lib.sh"
find_deb
need_sdboot
[ -x "${PTZCOV_BIN:-}" ] || skip "no ptzcov binary (PTZCOV_BIN) for camsim"
command -v jq > /dev/null || skip "no jq"
command -v curl > /dev/null || skip "no curl"
command -v python3 > /dev/null || skip "no python3 (to find free ports)"

# Four free loopback ports in 20000..32000 (below the kernel's ephemeral range): three cameras and
# the API.
base=$(python3 - << 'PY'
import random, socket
for _ in range(200):
    b = random.randrange(20000, 32000 - 4)
    try:
        socks = []
        for p in range(b, b + 4):
            s = socket.socket(); s.bind(("127.0.0.1", p)); socks.append(s)
        print(b); break
    except OSError:
        pass
    finally:
        for s in socks: s.close()
PY
)
[ -n "$base" ] || skip "no free loopback port range in 20000..32000"
api_port=$((base + 3))
api=http://127.0.0.1:$api_port

sd_boot
scene="$PTZCOV_SOURCE_DIR/config/demo-scene.json"
"$PTZCOV_BIN" camsim "$scene" --port-base "$base" --bind 127.0.0.1 > "$sd_dir/camsim.log" 2>&1 &
camsim=$!
trap 'kill "$camsim" 2> /dev/null || true; sd_stop' EXIT
for _ in $(seq 1 100); do grep -q "camsim: ready" "$sd_dir/camsim.log" && break; sleep 0.1; done
grep -q "camsim: ready" "$sd_dir/camsim.log" || {
  cat "$sd_dir/camsim.log"
  fail "camsim did not start"
  finish
}

put_file "$deb" /tmp/ptzcov.deb
in_root dpkg -i /tmp/ptzcov.deb > "$sd_dir/dpkg-i.log" 2>&1 || {
  cat "$sd_dir/dpkg-i.log"
  fail "dpkg -i"
  finish
}
# The journal, where the unit's output goes.
in_root systemctl start systemd-journald.service || fail "systemctl start systemd-journald"

# The site's config (camsim's cameras and tags: the scan runs the detector's threads under the
# filter too), written over the installed one, which keeps its owner and mode; a token file with
# one admin hash line.
"$PTZCOV_BIN" camsim "$scene" --port-base "$base" --bind 127.0.0.1 --print-config |
  jq --arg listen "127.0.0.1:$api_port" '.api.listen = $listen
    | .loop = {"io_timeout_s": 1.0, "settle_poll_s": 0.05, "settle_timeout_s": 10.0,
               "rest_poll_s": 0.3, "retry_min_s": 0.2, "retry_max_s": 0.5}' > "$sd_dir/config.json"
put_file "$sd_dir/config.json" /etc/ptzcov/ptzcovd.json
token=$(head -c 24 /dev/urandom | od -An -tx1 | tr -d ' \n')
hash=$(printf %s "$token" | sha256sum | cut -d' ' -f1)
printf '# role sha256:hash id\nadmin sha256:%s test\n' "$hash" > "$sd_dir/tokens"
put_file "$sd_dir/tokens" /etc/ptzcov/tokens
check_eq "config and token file after writing" "640 root:ptzcov 640 root:ptzcov" \
  "$(in_root stat -c '%a %U:%G' /etc/ptzcov/ptzcovd.json /etc/ptzcov/tokens | tr '\n' ' ' | sed 's/ $//')"

journal() { in_root journalctl -u ptzcovd --no-pager -o cat 2> /dev/null || true; }
if ! in_root systemctl start ptzcovd; then
  journal | tail -n 20
  if journal | grep -q '/etc/ptzcov/tokens:2: '; then
    # This ptzcovd predates hash lines (ROLE sha256:HEX [ID]): a plain line instead, said loudly.
    echo "NOTE: this ptzcovd refuses the hash line; falling back to a plain 'admin TOKEN' line"
    printf 'admin %s\n' "$token" > "$sd_dir/tokens"
    put_file "$sd_dir/tokens" /etc/ptzcov/tokens
    in_root systemctl stop ptzcovd || true
    in_root systemctl reset-failed ptzcovd || true
    in_root systemctl start ptzcovd || fail "systemctl start ptzcovd (plain token line)"
  else
    fail "systemctl start ptzcovd"
  fi
fi
check_eq "systemctl is-active ptzcovd" active "$(in_root systemctl is-active ptzcovd || true)"
pid=$(in_root systemctl show -p MainPID --value ptzcovd)
# The sandbox as the kernel holds it (/proc/PID/status of the main process).
status=$(in_root cat "/proc/$pid/status" 2> /dev/null || true)
field() { echo "$status" | awk -v k="$1:" '$1 == k {print $2}'; }
check_eq "ptzcovd's uid (real effective saved fs)" "$(in_root id -u ptzcov)" \
  "$(echo "$status" | awk '$1 == "Uid:" {print ($2 == $3 && $3 == $4 && $4 == $5) ? $2 : $0}')"
check_eq "NoNewPrivs" 1 "$(field NoNewPrivs)"
check_eq "Seccomp (2: a filter)" 2 "$(field Seccomp)"
check_eq "CapBnd (no capability)" 0000000000000000 "$(field CapBnd)"
check_eq "CapEff" 0000000000000000 "$(field CapEff)"

auth=(-H "Authorization: Bearer $token")
check_eq "GET /api/v1/health" 200 "$(curl -s -o /dev/null -w '%{http_code}' "$api/api/v1/health")"
check_eq "GET / (the dashboard from /usr/share/ptzcov/web)" 200 \
  "$(curl -s -o "$sd_dir/index.html" -w '%{http_code}' "$api/")"
grep -q "<html" "$sd_dir/index.html" || fail "GET / is not the dashboard: $(head -c 200 "$sd_dir/index.html")"
iterations() {
  curl -s "${auth[@]}" "$api/api/v1/metrics" | awk '$1 == "ptzcov_iterations_total" {print $2}'
}
first=$(iterations)
for _ in $(seq 1 100); do
  now=$(iterations)
  [ -n "$first" ] && [ -n "$now" ] && awk -v a="$first" -v b="$now" 'BEGIN {exit !(b >= a + 2)}' && break
  sleep 0.2
done
if [ -n "$first" ] && [ -n "$now" ] && awk -v a="$first" -v b="$now" 'BEGIN {exit !(b >= a + 2)}'; then
  pass "iterations advance: ptzcov_iterations_total $first -> $now"
else fail "iterations do not advance: ptzcov_iterations_total '$first' -> '$now'"; fi
check_eq "cameras online" "cam1 online,cam2 online,cam3 online" \
  "$(curl -s "${auth[@]}" "$api/api/v1/state" | jq -r '[.cameras[] | "\(.id) \(.status)"] | sort | join(",")' 2>&1)"

check_eq "PUT /api/v1/density without a token" 401 \
  "$(curl -s -o /dev/null -w '%{http_code}' -X PUT -H 'Content-Type: application/json' \
     --data '{"base": 0.75, "gaussians": []}' "$api/api/v1/density")"
check_eq "PUT /api/v1/density with the token" 200 \
  "$(curl -s -o "$sd_dir/put.json" -w '%{http_code}' -X PUT "${auth[@]}" -H 'Content-Type: application/json' \
     --data '{"base": 0.75, "gaussians": []}' "$api/api/v1/density")"
# accepted.json: a header line (length, checksum), then the JSON document.
check_eq "/var/lib/ptzcov/accepted.json: density.density.base" 0.75 \
  "$(in_root tail -n +2 /var/lib/ptzcov/accepted.json | jq '.density.density.base' 2>&1)"
check_eq "/var/lib/ptzcov" "700 ptzcov:ptzcov" "$(in_root stat -c '%a %U:%G' /var/lib/ptzcov)"
check_eq "/var/lib/ptzcov/accepted.json (UMask=0077)" "600 ptzcov:ptzcov" \
  "$(in_root stat -c '%a %U:%G' /var/lib/ptzcov/accepted.json)"

in_root systemctl reload ptzcovd && pass "systemctl reload ptzcovd" || fail "systemctl reload ptzcovd"
for _ in $(seq 1 50); do journal | grep -q "reload: .* API tokens from /etc/ptzcov/tokens" && break; sleep 0.1; done
journal | grep -q "reload: .* API tokens from /etc/ptzcov/tokens" &&
  pass "the reload re-read /etc/ptzcov/tokens" || fail "no reload line in the journal"
check_eq "after the reload: same main PID, active" "$pid active" \
  "$(in_root systemctl show -p MainPID --value ptzcovd) $(in_root systemctl is-active ptzcovd || true)"
check_eq "GET /api/v1/density after the reload: base" 0.75 \
  "$(curl -s "${auth[@]}" "$api/api/v1/density" | jq .base)"

# Secrets at rest: the installed modes (0640 root:ptzcov, read through the service's group) draw
# no warning; a world-readable config does, at the next reload (a ptzcovd that has the warning).
journal | grep -q "secrets at rest" && fail "a secrets-at-rest warning for the installed files: $(journal | grep 'secrets at rest')" ||
  pass "no secrets-at-rest warning for the installed 0640 root:ptzcov files"
if grep -q "secrets at rest" <(in_root cat /usr/bin/ptzcovd | tr -c '[:print:]' '\n'); then
  in_root chmod 0644 /etc/ptzcov/ptzcovd.json
  in_root systemctl reload ptzcovd
  for _ in $(seq 1 50); do journal | grep -q "ptzcovd.json is mode 0644" && break; sleep 0.1; done
  journal | grep -q "/etc/ptzcov/ptzcovd.json is mode 0644, readable by every user" &&
    pass "a 0644 config draws the warning at reload" || fail "no warning for a 0644 config"
  in_root chmod 0640 /etc/ptzcov/ptzcovd.json
else
  echo "NOTE: this ptzcovd has no secrets-at-rest warning: the 0644 part is left out"
fi

in_root systemctl stop ptzcovd || fail "systemctl stop ptzcovd"
check_eq "after stop: Result, NRestarts, ExecMainStatus" "success 0 0" \
  "$(in_root systemctl show -p Result -p NRestarts -p ExecMainStatus --value ptzcovd | tr '\n' ' ' | sed 's/ $//')"
journal > "$sd_dir/journal.txt"
echo "--- journal of ptzcovd.service"
cat "$sd_dir/journal.txt"
echo "---"
grep -q "listening on http://127.0.0.1:$api_port/" "$sd_dir/journal.txt" || fail "no 'listening' line in the journal"
# Denials: a refused system call (SIGSYS, EPERM), a read-only or hidden path, a capability.
denials=$(grep -iE "denied|not permitted|read-only file system|bad system call|SIGSYS|status=31|EACCES|EPERM|EROFS|capabilit" "$sd_dir/journal.txt" || true)
[ -z "$denials" ] && pass "no denial in the journal" || fail "denials in the journal: $denials"

# A port below 1024: refused under the unit as shipped, served with the drop-in that
# packaging/README.md gives (taken from it, so that the text cannot drift).
low=$(python3 - << 'PY'
import random, socket
for p in random.sample(range(600, 1000), 50):
    s = socket.socket()
    try:
        s.bind(("127.0.0.1", p)); print(p); break
    except OSError:
        pass
    finally:
        s.close()
PY
)
dropin=$(awk '/^### A port below 1024/ {on = 1} on && /^```ini/ {getline; while ($0 != "```") {print; getline}; exit}' \
  "$PTZCOV_SOURCE_DIR/packaging/README.md")
if [ -z "$low" ]; then
  echo "NOTE: no free port in 600..999: the low-port part is left out"
elif [ -z "$dropin" ]; then
  fail "no drop-in under '### A port below 1024' in packaging/README.md"
else
  jq --arg listen "127.0.0.1:$low" '.api.listen = $listen' "$sd_dir/config.json" > "$sd_dir/config-low.json"
  put_file "$sd_dir/config-low.json" /etc/ptzcov/ptzcovd.json
  if in_root systemctl start ptzcovd 2> /dev/null; then
    fail "port $low was served without the drop-in (CapabilityBoundingSet= is not in force)"
  else
    journal | grep -q "cannot listen on 127.0.0.1:$low: Permission denied" &&
      pass "port $low without the drop-in: Permission denied" ||
      fail "port $low without the drop-in: no 'Permission denied' in the journal"
  fi
  in_root systemctl stop ptzcovd
  in_root systemctl reset-failed ptzcovd
  in_root mkdir -p /etc/systemd/system/ptzcovd.service.d
  echo "$dropin" > "$sd_dir/low-port.conf"
  put_file "$sd_dir/low-port.conf" /etc/systemd/system/ptzcovd.service.d/low-port.conf
  in_root systemctl daemon-reload
  in_root systemctl start ptzcovd || fail "systemctl start ptzcovd with the README's drop-in"
  check_eq "GET /api/v1/health on port $low with the README's drop-in" 200 \
    "$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$low/api/v1/health")"
  in_root systemctl stop ptzcovd
  in_root rm -r /etc/systemd/system/ptzcovd.service.d
  in_root systemctl daemon-reload
fi

in_root dpkg --purge ptzcov > "$sd_dir/dpkg-purge.log" 2>&1 || {
  cat "$sd_dir/dpkg-purge.log"
  fail "dpkg --purge ptzcov"
}
check_eq "after purge: /etc/ptzcov and /var/lib/ptzcov" "gone gone" \
  "$(in_root sh -c 'for d in /etc/ptzcov /var/lib/ptzcov; do [ -e $d ] && echo -n "there " || echo -n "gone "; done' | sed 's/ $//')"
finish
