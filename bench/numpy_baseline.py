#!/usr/bin/python3
"""Straightforward vectorised numpy implementation of one discrete iteration (24) of the spec
(both diagram passes), as the speed baseline for bench/coverage_bench. Prints JSON lines:
{"case", "sensing", "ms_per_iteration", "H"}. Run with Debian's python3-numpy."""
import json
import sys
import time

import numpy as np


def load(path, sensing):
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
    m = dict(sc["model"], sensing=sensing)
    P = np.array([c["position"] for c in sc["cameras"]], float)
    V = np.array([c["direction"] for c in sc["cameras"]], float)
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    A = np.radians([c["half_angle_deg"] for c in sc["cameras"]])
    return X, w, m, P, V, A


def diagram(X, w, m, P, V, A):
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


def iteration(X, w, m, P, V, A):
    H, persp, _ = diagram(X, w, m, P, V, A)
    V1 = persp / np.linalg.norm(persp, axis=1, keepdims=True)
    _, _, alpha = diagram(X, w, m, P, V1, A)
    return H, V1, alpha


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    for path in sys.argv[2:]:
        for sensing in ("unlimited", "limited"):
            X, w, m, P, V, A = load(path, sensing)
            iteration(X, w, m, P, V, A)  # warm-up
            times = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                H, _, _ = iteration(X, w, m, P, V, A)
                times.append(time.perf_counter() - t0)
            print(json.dumps({"case": path.rsplit("/", 1)[-1], "sensing": sensing,
                              "ms_per_iteration": 1e3 * min(times), "H": H}), flush=True)


if __name__ == "__main__":
    main()
