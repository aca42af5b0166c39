#!/usr/bin/env bash
# Tag re-check benchmark of ptzcovd (README "Tags"): the simulated demo room with the tags found
# by the daemon's own scan, then, at rest, SECONDS of sampling with the re-check off and at 10 s
# and 1 s periods, side by side in one run. Prints a Markdown table per period: the loop's
# compute (the coverage core) and the detection workers' time as fractions of wall time, the
# daemon's whole CPU, and the looks processed.
#   scripts/tagbench.sh [SECONDS]   (default 30)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-30}
"$root/scripts/install-deps.sh"
build=${PTZCOV_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=${PTZCOV_BUILD_TYPE:-RelWithDebInfo} > /dev/null
cmake --build "$build" -j 2 --target ptzcov ptzcovd > /dev/null
ptzcov="$build/tools/ptzcov/ptzcov"
ptzcovd="$build/tools/ptzcovd/ptzcovd"
tmp=$(mktemp -d)
base=$((20000 + RANDOM % 12000))  # below the ephemeral ports (32768..) clients take
cleanup() {
  kill "${daemon:-}" "${camsim:-}" 2> /dev/null || true
  wait 2> /dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT
"$ptzcov" camsim "$root/config/demo-scene.json" --port-base $base > "$tmp/camsim.log" 2>&1 &
camsim=$!
for _ in $(seq 100); do grep -q "camsim: ready" "$tmp/camsim.log" && break; sleep 0.1; done
token=$(head -c 18 /dev/urandom | base64 | tr '+/' '-_')
echo "operator $token" > "$tmp/tokens.txt"
auth="Authorization: Bearer $token"

metric() { awk -v m="$1" '$1 == m { print $2 }' "$2"; }
cpu_ticks() { awk '{ print $14 + $15 }' "/proc/$1/stat"; }

run_period() {  # $1: recheck_period_s (0: off); prints one table row
  local port=$((base + 10)) a b t0 t1 c0 c1
  "$ptzcov" camsim "$root/config/demo-scene.json" --port-base $base --print-config |
    /usr/bin/python3 -c 'import json, sys; d = json.load(sys.stdin); d["tags"]["recheck_period_s"] = float(sys.argv[1]); print(json.dumps(d))' "$1" > "$tmp/config.json"
  rm -rf "$tmp/state"
  "$ptzcovd" --config "$tmp/config.json" --state-dir "$tmp/state" --listen 127.0.0.1:$port \
    --token-file "$tmp/tokens.txt" 2> "$tmp/ptzcovd.log" &
  daemon=$!
  for _ in $(seq 100); do grep -q "listening on" "$tmp/ptzcovd.log" && break; sleep 0.1; done
  local url="http://127.0.0.1:$port/api/v1"
  for _ in $(seq 1200); do
    curl -sf -H "$auth" "$url/state" | /usr/bin/python3 -c 'import json, sys; s = json.load(sys.stdin); sys.exit(0 if s["scan"]["state"] == "done" and s["converged"] else 1)' && break
    sleep 0.1
  done
  curl -sf -H "$auth" "$url/metrics" > "$tmp/m0"; t0=$(date +%s.%N); c0=$(cpu_ticks $daemon)
  sleep "$seconds"
  curl -sf -H "$auth" "$url/metrics" > "$tmp/m1"; t1=$(date +%s.%N); c1=$(cpu_ticks $daemon)
  kill $daemon; wait $daemon 2> /dev/null || true; daemon=
  /usr/bin/python3 - "$1" "$t0" "$t1" "$c0" "$c1" "$(getconf CLK_TCK)" \
    "$(metric ptzcov_compute_seconds_total $tmp/m0)" "$(metric ptzcov_compute_seconds_total $tmp/m1)" \
    "$(metric ptzcov_tag_detect_seconds_total $tmp/m0)" "$(metric ptzcov_tag_detect_seconds_total $tmp/m1)" \
    "$(metric ptzcov_tag_looks_total $tmp/m0)" "$(metric ptzcov_tag_looks_total $tmp/m1)" \
    "$(metric ptzcov_iterations_total $tmp/m0)" "$(metric ptzcov_iterations_total $tmp/m1)" <<'PY'
import sys
p, t0, t1, c0, c1, hz, k0, k1, d0, d1, l0, l1, i0, i1 = sys.argv[1:]
wall = float(t1) - float(t0)
f = lambda a, b: 100 * (float(b) - float(a)) / wall
print("| %s | %.0f | %d | %.3f %% | %.2f %% | %.2f %% | %d |" % (
    "off" if float(p) == 0 else p + " s", wall, int(float(i1) - float(i0)), f(k0, k1), f(d0, d1),
    100 * (int(c1) - int(c0)) / float(hz) / wall, int(float(l1) - float(l0))))
PY
}

echo "| re-check period | sampled (s) | iterations | loop compute | detection workers | ptzcovd CPU (one core = 100 %) | looks |"
echo "|---|---|---|---|---|---|---|"
for period in 0 10 1; do run_period $period; done
