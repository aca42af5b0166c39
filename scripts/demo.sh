#!/usr/bin/env bash
# The main job on its embedded default: installs the Debian packages, builds, then
#  1. runs the discrete law offline on the paper's Fig. 4 four-camera set-up and on the demo
#     room (config/demo-scene.json) and renders both (out/demo/*.png);
#  2. serves the demo room's three simulated ONVIF cameras on 127.0.0.1:8081-8083 and probes
#     each one with the real ONVIF driver;
#  3. runs ptzcovd on them (API and dashboard on 127.0.0.1:8080, or $PTZCOV_DEMO_PORT) and
#     prints the dashboard's URL: the paper's section V experiment, the daemon starting on the
#     base density alone, scanning the room, finding the two tags and converging on the density
#     they give; Ctrl-C stops everything (--once: stop once the cameras are at rest after the
#     scan, after printing the tags found and the state).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
once=0
[ "${1:-}" = "--once" ] && once=1
"$root/scripts/install-deps.sh"
export PTZCOV_BUILD_DIR=${PTZCOV_BUILD_DIR:-$root/build}
"$root/scripts/build.sh"
bin=$PTZCOV_BUILD_DIR/tools/ptzcov/ptzcov
PTZCOVD_BIN=$PTZCOV_BUILD_DIR/tools/ptzcovd/ptzcovd
out=$root/out/demo
mkdir -p "$out"
scene=$root/config/demo-scene.json
fig4=${PTZCOV_SHARED_DIR:-$root/../shared}/spec/scenarios/fig4_four_unlimited_mix32.json

summary() {  # prints H at the first and last iteration of a trajectory on stdin
  python3 -c 'import json, sys; t = json.load(sys.stdin)["trajectory"]; print("   H %.4f -> %.4f after %d iterations" % (t[0]["H"], t[-1]["H"], t[-1]["iteration"]))'
}
if [ -f "$fig4" ]; then
  echo "== Fig. 4: four corner cameras, density (32), unlimited range"
  "$bin" simulate "$fig4" --iterations 100 --render "$out/fig4.png" | summary
fi
echo "== Demo room (5 x 6.5 x 4 m, three ceiling cameras, two tags), offline"
"$bin" simulate "$scene" --scene --iterations 50 --render "$out/room.png" | summary
echo "   pictures: $out/fig4.png $out/room.png"

echo "== Simulated ONVIF cameras of the demo room on 127.0.0.1:8081.."
"$bin" camsim "$scene" --port-base 8081 > "$out/camsim.log" 2>&1 &
camsim=$!
trap 'kill $camsim 2> /dev/null || true; wait $camsim 2> /dev/null || true' EXIT
for _ in $(seq 100); do
  grep -q "camsim: ready" "$out/camsim.log" && break
  kill -0 $camsim 2> /dev/null || { cat "$out/camsim.log"; exit 1; }
  sleep 0.1
done
cameras=$(python3 -c 'import json, sys; print(len(json.load(open(sys.argv[1]))["cameras"]))' "$scene")
for i in $(seq 0 $((cameras - 1))); do
  url="http://127.0.0.1:$((8081 + i))/onvif/device_service"
  echo "-- ptzcov probe $url"
  "$bin" probe "$url" --user admin --password ptzcov-demo
done
"$bin" camsim "$scene" --port-base 8081 --print-config > "$out/ptzcovd.json"
chmod 0600 "$out/ptzcovd.json"  # it holds the cameras' passwords (ptzcovd warns otherwise)
echo "   a ptzcovd configuration for these cameras: $out/ptzcovd.json"

port=${PTZCOV_DEMO_PORT:-8080}
# The token file holds only the token's hash, as on a site; the demo keeps the token itself in
# admin-token (0600) for the link it prints. Both are kept across runs so that a bookmarked
# dashboard link stays valid.
tokens=$out/tokens
if [ ! -s "$tokens" ] || [ ! -s "$out/admin-token" ]; then
  rm -f "$tokens" "$out/admin-token" "$out/tokens.txt"
  (umask 077 && "$bin" token new --role admin --id demo --file "$tokens" 2> /dev/null > "$out/admin-token")
fi
token=$(cat "$out/admin-token")
echo "== ptzcovd on the simulated cameras (state in $out/state)"
"$PTZCOVD_BIN" --config "$out/ptzcovd.json" --state-dir "$out/state" --listen "127.0.0.1:$port" \
  --token-file "$tokens" --web-root "$root/web" 2> "$out/ptzcovd.log" &
daemon=$!
trap 'kill $daemon 2> /dev/null || true; wait $daemon 2> /dev/null || true;
      kill $camsim 2> /dev/null || true; wait $camsim 2> /dev/null || true' EXIT
for _ in $(seq 100); do
  grep -q "listening on" "$out/ptzcovd.log" && break
  kill -0 $daemon 2> /dev/null || { cat "$out/ptzcovd.log"; exit 1; }
  sleep 0.1
done
grep -q "listening on" "$out/ptzcovd.log" || { cat "$out/ptzcovd.log"; exit 1; }
echo "   dashboard: http://127.0.0.1:$port/#token=$token"
echo "   API:       curl -H 'Authorization: Bearer $token' http://127.0.0.1:$port/api/v1/state"
echo "   log:       $out/ptzcovd.log"
state() { curl -sf -H "Authorization: Bearer $token" "http://127.0.0.1:$port/api/v1/state"; }
if [ $once = 1 ]; then
  for _ in $(seq 600); do
    state | python3 -c 'import json, sys; s = json.load(sys.stdin); sys.exit(0 if s["converged"] and s["scan"]["state"] in ("done", "idle") else 1)' && break
    sleep 0.1
  done
  state | python3 -c 'import json, sys
s = json.load(sys.stdin)
scan = s["scan"]
print("   scan %s: %d of %d views, %d tags" % (scan["state"], scan["views_done"], scan["views_planned"], scan["tags_found"]))
for t in s["tags"]:
    print("   %s:%d at (%.3f, %.3f, %.3f) m, +- %.1f mm, seen by %s" % (t["family"], t["id"], *t["position"], 1e3 * t["uncertainty_m"], ", ".join(t["seen_by"])))
print("   iteration %d, H %.4f, %s" % (s["iteration"], s["H"] or 0, "at rest" if s["converged"] else "moving"))
for c in s["cameras"]:
    print("   %-5s %-7s half-angle %5.2f deg, cell mass %.3f" % (c["id"], c["status"], c["half_angle_deg"] or 0, c["cell_mass"]))'
  exit 0
fi
echo "== Running; Ctrl-C stops the daemon and the cameras."
wait $daemon
