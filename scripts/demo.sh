#!/usr/bin/env bash
# The main job on its embedded default: installs the Debian packages, builds, then
#  1. runs the discrete law offline on the paper's Fig. 4 four-camera set-up and on the demo
#     room (config/demo-scene.json) and renders both (out/demo/*.png);
#  2. serves the demo room's three simulated ONVIF cameras on 127.0.0.1:8081-8083 and probes
#     each one with the real ONVIF driver, then keeps them serving until Ctrl-C
#     (--once: stop after the probes).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
once=0
[ "${1:-}" = "--once" ] && once=1
"$root/scripts/install-deps.sh"
export PTZCOV_BUILD_DIR=${PTZCOV_BUILD_DIR:-$root/build}
"$root/scripts/build.sh"
bin=$PTZCOV_BUILD_DIR/tools/ptzcov/ptzcov
out=$root/out/demo
mkdir -p "$out"
scene=$root/config/demo-scene.json
fig4=$root/../shared/spec/scenarios/fig4_four_unlimited_mix32.json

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
echo "   a ptzcovd configuration for these cameras: $out/ptzcovd.json"
if [ $once = 0 ]; then
  echo "== Cameras serving; Ctrl-C stops them."
  wait $camsim
fi
