#!/usr/bin/env bash
# Load benchmark of ptzcovd (README "Performance"): the simulated demo room with the loop
# iterating continuously (rest_poll_s 0.05), then for 30 s sustained REST reads of /api/v1/state
# (wrk, 2 threads, 32 connections) and 50 WebSocket clients on /api/v1/stream at once. Prints a
# Markdown table: requests/s, p50/p99 latency, failed requests, messages per stream client, and
# the loop's iteration rate with and without the load.
#   scripts/loadbench.sh [SECONDS]   (default 30)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-30}
source "$root/scripts/bench-daemon.sh"
iterations() {
  curl -sf -H "$auth" "$url/metrics" | awk '$1 == "ptzcov_iterations_total" { print $2 }'
}
rate() {  # iterations per second over $1 seconds
  local a b
  a=$(iterations); sleep "$1"; b=$(iterations)
  /usr/bin/python3 -c "print('%.1f' % (($b - $a) / $1))"
}
idle=$(rate 10)
"$build/bench/ws_load" $port "$token" 50 $((seconds + 2)) > "$tmp/ws.json" &
wsload=$!
sleep 1
a=$(iterations); t0=$(date +%s.%N)
wrk -t2 -c32 -d${seconds}s --latency -H "$auth" "$url/state" > "$tmp/wrk.txt"
b=$(iterations); t1=$(date +%s.%N)
wait $wsload || true
wsload=
loaded=$(/usr/bin/python3 -c "print('%.1f' % (($b - $a) / ($t1 - $t0)))")
/usr/bin/python3 - "$tmp/wrk.txt" "$tmp/ws.json" "$idle" "$loaded" "$seconds" <<'PY'
import json, re, sys
wrk = open(sys.argv[1]).read()
ws = json.load(open(sys.argv[2]))
def find(pattern, default="0"):
    m = re.search(pattern, wrk)
    return m.group(1) if m else default
rps = find(r"Requests/sec:\s+([\d.]+)")
p50 = find(r"\n\s+50%\s+(\S+)")
p99 = find(r"\n\s+99%\s+(\S+)")
total = find(r"(\d+) requests in")
non2xx = find(r"Non-2xx or 3xx responses: (\d+)")
errors = find(r"Socket errors: (.*)", "none")
print("| measure (%s s, wrk -t2 -c32 on /api/v1/state + 50 stream clients) | value |" % sys.argv[5])
print("|---|---:|")
print("| REST requests/s | %s |" % rps)
print("| REST latency p50 / p99 | %s / %s |" % (p50, p99))
print("| REST requests / failed (non-2xx) | %s / %s |" % (total, non2xx))
print("| socket errors | %s |" % errors)
print("| stream clients connected / dropped | %d / %d |" % (ws["connected"], ws["closed_early"]))
print("| stream messages per client (min..max) | %d..%d |" % (ws["min_per_client"], ws["max_per_client"]))
print("| loop iterations/s, idle | %s |" % sys.argv[3])
print("| loop iterations/s, under the load | %s |" % sys.argv[4])
PY
