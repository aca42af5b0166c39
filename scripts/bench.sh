#!/usr/bin/env bash
# Benchmarks one discrete iteration (24) of the core against the numpy baseline on the same
# cases and prints a Markdown table with the speed-up (README "Performance").
#   scripts/bench.sh [REPEATS]     (numpy repeats per case, default 3; the best of each side is kept)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
build=${PTZCOV_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -G Ninja > /dev/null
cmake --build "$build" -j 2 --target coverage_bench > /dev/null
PTZCOV_BUILD_DIR=$build
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$PTZCOV_BUILD_DIR/bench/coverage_bench" --benchmark_format=json --benchmark_min_time=1 \
  --benchmark_repetitions=5 > "$tmp/cpp.json"
/usr/bin/python3 "$root/bench/numpy_baseline.py" "${1:-3}" "$root"/bench/scenarios/*.json > "$tmp/numpy.jsonl"
/usr/bin/python3 - "$tmp/cpp.json" "$tmp/numpy.jsonl" <<'PY'
import json, sys
# Best of the repetitions on both sides: the least disturbed run of each.
cpp, sight = {}, {}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if b.get("run_type") != "iteration":
        continue
    parts = b["run_name"].split("/")
    if parts[0] == "sight_sets":
        best = sight.get(parts[1], (float("inf"),))[0]
        sight[parts[1]] = (min(best, b["real_time"]), int(b["cells"]), int(b["cameras"]))
        continue
    case, sensing = parts[:2]
    run = (b["real_time"], b["per_visit"] * 1e9, int(b["threads"]))
    if (case, sensing) not in cpp or run < cpp[(case, sensing)]:
        cpp[(case, sensing)] = run
rows = [json.loads(line) for line in open(sys.argv[2])]
print("| case | sensing | boxes | ptzcov ms/iteration | vs open site | ns per cell x camera visit | numpy ms/iteration | speed-up |")
print("|---|---|---:|---:|---:|---:|---:|---:|")
for r in rows:
    case = r["case"].removesuffix(".json")
    ms, ns, threads = cpp[(case, r["sensing"])]
    open_ms = cpp.get((case.removesuffix("_20boxes"), r["sensing"]), (ms,))[0]
    ratio = f"{ms / open_ms:.2f}x" if case.endswith("_20boxes") else ""
    print(f"| {case.removesuffix('_20boxes')} | {r['sensing']} | {r['obstacles']} | {ms:.3f} | {ratio} | {ns:.2f} | {r['ms_per_iteration']:.1f} | {r['ms_per_iteration'] / ms:.0f}x |")
print(f"\nptzcov on {threads} threads; numpy {__import__('numpy').__version__} single-threaded.\n")
print("| line-of-sight sets (all cameras) | cells | boxes | ptzcov ms | numpy ms | speed-up |")
print("|---|---:|---:|---:|---:|---:|")
for r in rows:
    case = r["case"].removesuffix(".json")
    if case in sight and r["sensing"] == "limited":
        ms, cells, cameras = sight[case]
        print(f"| {case.removesuffix('_20boxes')}, {cameras} cameras | {cells} | {r['obstacles']} | {ms:.1f} | {r['sight_ms']:.0f} | {r['sight_ms'] / ms:.0f}x |")
PY
