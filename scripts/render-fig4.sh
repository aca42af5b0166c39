#!/usr/bin/env bash
# Renders the paper's Fig. 4 set-ups from ../shared/spec/scenarios into docs/img/ (used by the
# README): for one and four cameras, the initial pose and the converged ones for area (uniform)
# and event (31)/(32) coverage under both sensing models. Needs a build (scripts/build.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${PTZCOV_BIN:-$root/build/tools/ptzcov/ptzcov}
scenarios=${PTZCOV_SCENARIOS:-$root/../shared/spec/scenarios}
out=$root/docs/img
mkdir -p "$out"
iterations=200
for n in one four; do
  event=$([ "$n" = one ] && echo peak73 || echo mix32)
  "$bin" simulate "$scenarios/fig4_${n}_unlimited_${event}.json" --iterations 0 \
    --render "$out/fig4_${n}_a_initial.png" --render-width 360 > /dev/null
  i=0
  for sensing in unlimited limited; do
    for density in uniform "$event"; do
      letters=(b c d e)
      "$bin" simulate "$scenarios/fig4_${n}_${sensing}_${density}.json" --iterations $iterations \
        --render "$out/fig4_${n}_${letters[$i]}_${sensing}_${density}.png" --render-width 360 > /dev/null
      i=$((i + 1))
    done
  done
done
ls "$out"
