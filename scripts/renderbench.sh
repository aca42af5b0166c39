#!/usr/bin/env bash
# Render-flood benchmark of ptzcovd (README "The daemon under load"): the demo room with the loop
# iterating continuously, and the latency of GET /api/v1/health and GET /api/v1/state (wrk -t1
# -c4, SECONDS each) measured three ways in one run: idle; under a flood of 20 parallel
# `GET /coverage?format=png&width=4096` in a loop (wrk -c20) plus 50 WebSocket clients on
# /api/v1/stream; and under the same with the 20 requests spread over 32 widths (4096 down to
# 3848), so that they cannot share a render. Prints a Markdown table.
#   scripts/renderbench.sh [SECONDS]   (default 15)
# PTZCOV_PTZCOVD=path measures another ptzcovd binary (an older build) with the same tools.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-15}
source "$root/scripts/bench-daemon.sh"
png_seconds() {  # one 4096-pixel picture, end to end
  curl -sf -o /dev/null -w '%{time_total}' -H "$auth" "$url/coverage?format=png&width=$1"
}
single=$(png_seconds 4000)
cat > "$tmp/widths.lua" <<'LUA'
counter = 0
request = function()
  counter = counter + 1
  return wrk.format(nil, "/api/v1/coverage?format=png&width=" .. (4096 - 8 * (counter % 32)))
end
LUA
probe() {  # probe NAME PATH: wrk on PATH into $tmp/NAME.txt
  wrk -t1 -c4 -d${seconds}s --timeout 60s --latency -H "$auth" "$url$2" > "$tmp/$1.txt"
}
metric() {
  curl -sf -m 120 -H "$auth" "$url/metrics" | awk -v n="$1" '$1 == n { print $2 }'
}
under_flood() {  # under_flood NAME [wrk -s script]: both probes under the PNG flood + 50 clients
  local name=$1
  shift
  local r0
  r0=$(metric 'ptzcov_renders_total{format="png"}')
  "$build/bench/ws_load" $port "$token" 50 $((2 * seconds + 4)) > "$tmp/$name-ws.json" &
  wsload=$!
  wrk -t2 -c20 -d$((2 * seconds + 3))s --timeout 60s --latency -H "$auth" "$@" \
    "$url/coverage?format=png&width=4096" > "$tmp/$name-flood.txt" &
  flood=$!
  sleep 1
  probe "$name-health" /health
  probe "$name-state" /state
  wait $flood || true
  flood=
  wait $wsload || true
  wsload=
  echo "$r0 $(metric 'ptzcov_renders_total{format="png"}')" > "$tmp/$name-renders.txt"
}
probe idle-health /health
probe idle-state /state
under_flood same
under_flood spread -s "$tmp/widths.lua"
/usr/bin/python3 - "$tmp" "$seconds" "$single" <<'PY'
import json, re, sys
tmp, seconds, single = sys.argv[1], sys.argv[2], float(sys.argv[3])
def wrk(name):
    text = open("%s/%s.txt" % (tmp, name)).read()
    def find(pattern, default="0"):
        m = re.search(pattern, text)
        return m.group(1) if m else default
    return {"p50": find(r"\n\s+50%\s+(\S+)", "-"), "p99": find(r"\n\s+99%\s+(\S+)", "-"),
            "rps": find(r"Requests/sec:\s+([\d.]+)"), "total": find(r"(\d+) requests in"),
            "non2xx": find(r"Non-2xx or 3xx responses: (\d+)"),
            "errors": find(r"Socket errors: (.*)", "none")}
cols = ["idle", "same", "spread"]
print("| measure (wrk -t1 -c4, %s s each) | idle | PNG flood, one width + 50 stream clients "
      "| PNG flood, 32 widths + 50 stream clients |" % seconds)
print("|---|---:|---:|---:|")
for path in ["health", "state"]:
    w = [wrk("%s-%s" % (c, path)) for c in cols]
    print("| GET /%s p50 / p99 | %s |" % (path, " | ".join(
        "%s / %s" % (x["p50"], x["p99"]) if x["total"] != "0" else "none answered in %s s" % seconds
        for x in w)))
    print("| GET /%s requests/s (non-2xx; socket errors) | %s |" % (
        path, " | ".join("%s (%s; %s)" % (x["rps"], x["non2xx"], x["errors"]) for x in w)))
floods = [wrk("%s-flood" % c) for c in cols[1:]]
print("| PNG responses/s (of which 503 busy) | - | %s |" % " | ".join(
    "%s (%s)" % (f["rps"], f["non2xx"]) for f in floods))
print("| PNG latency p50 / p99 | - | %s |" % " | ".join("%s / %s" % (f["p50"], f["p99"]) for f in floods))
def renders(c):
    try:
        a, b = open("%s/%s-renders.txt" % (tmp, c)).read().split()
        return str(int(float(b) - float(a)))
    except ValueError:
        return "n/a"
print("| PNGs drawn (ptzcov_renders_total) | - | %s |" % " | ".join(renders(c) for c in cols[1:]))
ws = [json.load(open("%s/%s-ws.json" % (tmp, c))) for c in cols[1:]]
print("| stream clients connected / dropped | - | %s |" % " | ".join(
    "%d / %d" % (x["connected"], x["closed_early"]) for x in ws))
print("\nOne 4096-pixel PNG alone: %.0f ms." % (1000 * single))
PY
