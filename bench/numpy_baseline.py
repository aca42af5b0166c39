#!/usr/bin/python3
"""Straightforward vectorised numpy implementation of the spec's discrete law (24), written from
../shared/spec/coverage.md independently of the C++ core, obstacles included.

  numpy_baseline.py REPEATS SCENARIO...      speed baseline for bench/coverage_bench: one
      iteration (both diagram passes) per scenario and sensing model, as JSON lines
      {"case", "sensing", "obstacles", "ms_per_iteration", "sight_ms", "H"}
  numpy_baseline.py --trajectory N SCENARIO   N iterations with the scenario's own model, as
      {"trajectory": [{"iteration", "H", "cameras": [...]}]} (the simulator's result file)

Run with Debian's python3-numpy."""
import json
import sys
import time

import numpy as np


def in_box(X, box):
    lo, hi = np.array(box["min"], float), np.array(box["max"], float)
    return np.all((lo <= X) & (X <= hi), axis=1)


def line_of_sight(X, p, boxes):
    """Centres x whose closed segment from p meets no box: the slab test on t in [0, 1]."""
    visible = np.ones(len(X), bool)
    for box in boxes:
        t_lo, t_hi = np.zeros(len(X)), np.ones(len(X))
        for d in range(X.shape[1]):
            bmin, bmax = float(box["min"][d]), float(box["max"][d])
            direction = X[:, d] - p[d]
            moving = direction != 0.0
            safe = np.where(moving, direction, 1.0)
            t1, t2 = (bmin - p[d]) / safe, (bmax - p[d]) / safe
            inside = bmin <= p[d] <= bmax  # a segment that does not move along d
            axis_lo = np.where(moving, np.minimum(t1, t2), -np.inf if inside else np.inf)
            axis_hi = np.where(moving, np.maximum(t1, t2), np.inf if inside else -np.inf)
            t_lo, t_hi = np.maximum(t_lo, axis_lo), np.minimum(t_hi, axis_hi)
        visible &= ~(t_lo <= t_hi)
    return visible


def load(path, sensing=None):
    sc = json.load(open(path))
    env = sc["environment"]
    lo, hi, res = (np.array(env[k], float) for k in ("min", "max", "resolution"))
    res = res.astype(int)
    axes = [lo[d] + (np.arange(res[d]) + 0.5) * (hi[d] - lo[d]) / res[d] for d in range(len(res))]
    grids = np.meshgrid(*axes, indexing="ij")
    # Flat index x fastest, as the C++ core; order does not change any sum beyond rounding.
    X = np.stack([g.transpose().ravel() for g in grids], axis=1)
    dens = sc["density"]
    phi = np.full(len(X), float(dens["base"]))
    for g in dens["gaussians"]:
        phi += g["weight"] * np.exp(-((X - np.array(g["mean"])) ** 2).sum(1) / (2 * g["sigma"] ** 2))
    w = phi * np.prod((hi - lo) / res)
    boxes = env.get("obstacles", [])
    for box in boxes:
        w[in_box(X, box)] = 0.0  # out of the environment
    m = dict(sc["model"], sensing=sensing or sc["model"]["sensing"])
    P = np.array([c["position"] for c in sc["cameras"]], float)
    V = np.array([c["direction"] for c in sc["cameras"]], float)
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    A = np.radians([c["half_angle_deg"] for c in sc["cameras"]])
    return X, w, m, P, V, A, boxes


def sight_sets(X, P, boxes):
    """Per camera, the centres it sees past the obstacles (None: no obstacles, all of them)."""
    return None if not boxes else [line_of_sight(X, p, boxes) for p in P]


def diagram(X, w, m, P, V, A, L=None):
    R, kappa, sigma, lam, eps = m["R"], m["kappa"], m["sigma"], m["lambda"], m["epsilon"]
    limited = m["sensing"] == "limited"
    n_cam = len(P)
    Q = np.empty((n_cam, len(X)))
    for i in range(n_cam):
        D = X - P[i]
        r = np.linalg.norm(D, axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            s = np.where(r > 0, D @ V[i] / r, 0.0)
        c = np.cos(A[i])
        if limited:
            vis = (s >= c) & (r <= (lam + 1) / lam * R * c)
            q = (lam + 1) / (1 - c) * (s - c) * (c - lam * r / ((lam + 1) * R)) * (r / R) ** lam
        else:
            vis = s >= c
            q = c ** kappa / (1 - c) * (s - c) * np.exp(-(r - R) ** 2 / (2 * sigma ** 2))
        if L is not None:
            vis &= L[i]
        Q[i] = np.where(vis, q, -np.inf)
    owner = np.argmax(Q, axis=0)
    best = Q[owner, np.arange(len(X))]
    seen = best > -np.inf
    H = float((w * np.where(seen, best, 0.0)).sum())
    perspective, delta = np.empty_like(V), np.empty(n_cam)
    for i in range(n_cam):
        sel = seen & (owner == i)
        D = X[sel] - P[i]
        r = np.linalg.norm(D, axis=1)
        u = D / r[:, None]
        c = np.cos(A[i])
        if limited:
            rho = (r / R) ** lam * w[sel]
            a = lam * r / ((lam + 1) * R)
            mu = rho.sum()
            if mu > 0:
                perspective[i] = (u * ((c - a) * rho)[:, None]).sum(0) / mu
                delta[i] = ((1 - u @ V[i]) * (1 - a) * rho).sum() / mu
        else:
            g = np.exp(-(r - R) ** 2 / (2 * sigma ** 2)) * w[sel]
            mu = g.sum()
            if mu > 0:
                perspective[i] = (u * g[:, None]).sum(0) / mu
                delta[i] = 1 - perspective[i] @ V[i]
        if not mu > 0:
            perspective[i], delta[i] = (1 - eps) * V[i], eps
    if limited:
        alpha = np.arccos(1 - np.sqrt(delta))
    else:
        k1 = kappa - 1
        alpha = np.arccos(1 - (k1 * delta + np.sqrt(k1 * k1 * delta ** 2 + 4 * kappa * delta)) / (2 * kappa))
    return H, perspective, alpha


def iteration(X, w, m, P, V, A, L=None):
    H, persp, _ = diagram(X, w, m, P, V, A, L)
    V1 = persp / np.linalg.norm(persp, axis=1, keepdims=True)
    _, _, alpha = diagram(X, w, m, P, V1, A, L)
    return H, V1, alpha


def trajectory(path, iterations):
    sc = json.load(open(path))
    X, w, m, P, V, A, boxes = load(path)
    L = sight_sets(X, P, boxes)
    points = []
    for k in range(iterations + 1):
        H, V1, alpha = iteration(X, w, m, P, V, A, L)
        points.append({"iteration": k, "H": H, "cameras": [
            {"id": c["id"], "direction": list(V[i]), "half_angle_deg": float(np.degrees(A[i]))}
            for i, c in enumerate(sc["cameras"])]})
        V, A = V1, alpha
    print(json.dumps({"trajectory": points}))


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--trajectory":
        trajectory(sys.argv[3], int(sys.argv[2]))
        return
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    for path in sys.argv[2:]:
        for sensing in ("unlimited", "limited"):
            X, w, m, P, V, A, boxes = load(path, sensing)
            t0 = time.perf_counter()
            L = sight_sets(X, P, boxes)
            sight_ms = 1e3 * (time.perf_counter() - t0)
            iteration(X, w, m, P, V, A, L)  # warm-up
            times = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                H, _, _ = iteration(X, w, m, P, V, A, L)
                times.append(time.perf_counter() - t0)
            print(json.dumps({"case": path.rsplit("/", 1)[-1], "sensing": sensing,
                              "obstacles": len(boxes), "ms_per_iteration": 1e3 * min(times),
                              "sight_ms": sight_ms, "H": H}), flush=True)


if __name__ == "__main__":
    main()
