# Sourced by the daemon benchmarks (loadbench.sh, renderbench.sh): builds what they run, starts
# the simulated demo room and ptzcovd on it with the loop iterating continuously, and waits until
# the cameras are at rest. Sets build, tmp, port, token, auth, url, daemon, camsim; at exit kills
# them and the benchmark's own clients ($wsload, $flood, when set). PTZCOV_PTZCOVD=path runs another ptzcovd binary (an older build).
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"
build=${PTZCOV_BUILD_DIR:-$root/build}
# The README's build (RelWithDebInfo: -O2 -g), so the figures are those of what users run.
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=${PTZCOV_BUILD_TYPE:-RelWithDebInfo} > /dev/null
cmake --build "$build" -j 2 --target ptzcov ptzcovd ws_load > /dev/null
ptzcovd=${PTZCOV_PTZCOVD:-$build/tools/ptzcovd/ptzcovd}
tmp=$(mktemp -d)
base=$((20000 + RANDOM % 12000))  # below the ephemeral ports (32768..) clients take
port=$((base + 10))
bench_cleanup() {
  kill "${daemon:-}" "${camsim:-}" "${wsload:-}" "${flood:-}" 2> /dev/null || true
  wait 2> /dev/null || true
  rm -rf "$tmp"
}
trap bench_cleanup EXIT
"$build/tools/ptzcov/ptzcov" camsim "$root/config/demo-scene.json" --port-base $base > "$tmp/camsim.log" 2>&1 &
camsim=$!
for _ in $(seq 100); do grep -q "camsim: ready" "$tmp/camsim.log" && break; sleep 0.1; done
# Every benchmark client comes from 127.0.0.1: the per-peer connection limit is raised for them
# (left out for a daemon too old to know it).
bench_config() {
  "$build/tools/ptzcov/ptzcov" camsim "$root/config/demo-scene.json" --port-base $base --print-config --no-tags |
    /usr/bin/python3 -c 'import json, sys; d = json.load(sys.stdin); d["loop"] = {"rest_poll_s": 0.05}; d["api"] = json.loads(sys.argv[1]); print(json.dumps(d))' "$1" > "$tmp/config.json"
}
bench_config '{"max_connections_per_peer": 256}'
"$ptzcovd" --check-config "$tmp/config.json" > /dev/null 2>&1 || bench_config '{}'
token=$(head -c 18 /dev/urandom | base64 | tr '+/' '-_')
echo "viewer $token" > "$tmp/tokens.txt"
"$ptzcovd" --config "$tmp/config.json" --state-dir "$tmp/state" \
  --listen 127.0.0.1:$port --token-file "$tmp/tokens.txt" 2> "$tmp/ptzcovd.log" &
daemon=$!
for _ in $(seq 100); do grep -q "listening on" "$tmp/ptzcovd.log" && break; sleep 0.1; done
auth="Authorization: Bearer $token"
url="http://127.0.0.1:$port/api/v1"
for _ in $(seq 300); do
  curl -sf -H "$auth" "$url/state" | grep -q '"converged":true' && break
  sleep 0.1
done
