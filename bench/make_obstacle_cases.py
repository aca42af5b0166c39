#!/usr/bin/python3
"""Writes each benchmark case again with 20 boxes (bench/scenarios/*_20boxes.json): a 5 x 4
block of shelves over the middle of the site, floor-standing and 40 % of the height in 3-D, none
containing a camera. Run from the repository root; the files are committed."""
import json
import pathlib

here = pathlib.Path(__file__).parent / "scenarios"
for path in sorted(here.glob("*.json")):
    if path.stem.endswith("_20boxes"):
        continue
    sc = json.loads(path.read_text())
    env = sc["environment"]
    lo, hi = env["min"], env["max"]
    dim = len(lo)
    ext = [h - l for l, h in zip(lo, hi)]
    boxes = []
    for i in range(5):
        for j in range(4):
            x0 = lo[0] + ext[0] * (0.18 + 0.14 * i)
            y0 = lo[1] + ext[1] * (0.2 + 0.17 * j)
            box_min = [round(x0, 6), round(y0, 6)]
            box_max = [round(x0 + 0.05 * ext[0], 6), round(y0 + 0.04 * ext[1], 6)]
            if dim == 3:
                box_min.append(lo[2])
                box_max.append(round(lo[2] + 0.4 * ext[2], 6))
            boxes.append({"min": box_min, "max": box_max})
    for cam in sc["cameras"]:
        for b in boxes:
            assert not all(b["min"][d] <= cam["position"][d] <= b["max"][d] for d in range(dim))
    sc["description"] = sc.get("description", path.stem) + ", with 20 boxes"
    env["obstacles"] = boxes
    (here / (path.stem + "_20boxes.json")).write_text(json.dumps(sc, indent=1) + "\n")
