"""Lubrication: cost of assembling R = M^-1 + sum (R2B - R2B_inf) vs N, and the size of the
correction that the cutoff leaves out.

Table 1, for random monolayers at areal fraction 0.5 (N = 25, 49, 100, 400; 3D FTS layout,
11N unknowns, and the monolayer layout, 6N): time for M-infinity, for its inverse, for the
pair corrections (scalar functions + tensors + two-sphere far-field inverse + scatter), the
number of corrected pairs, and the whole `grand_resistance`; baseline: one
`scipy.linalg.cho_factor` of a matrix of the same size, measured in the same run.

Table 2: max |R2B - R2B_inf| / max |R2B| for an equal pair at scaled gaps 0.1 .. 4, i.e. the
relative jump in R that a cutoff at that gap causes.

Run: python benchmarks/lubrication.py [--quick]
"""

from __future__ import annotations

import argparse
import time

import wallsd  # noqa: F401  (first, before numpy: it sets OpenBLAS's spin time, see wallsd/__init__.py)
import numpy as np
import scipy.linalg as sla

from wallsd.dofs import DofMap
from wallsd.forces import near_pairs
from wallsd.hydro.lubrication import lubrication_correction, pair_corrections
from wallsd.hydro.mobility import mobility_matrix
from wallsd.hydro.linalg import spd_inverse


def monolayer(n, phi, rng):
    box = np.sqrt(n * np.pi / phi)
    pos = np.zeros((n, 3))
    k = 0
    while k < n:
        p = np.array([*rng.uniform(0, box, 2), 0.0])
        if k == 0 or (np.linalg.norm(pos[:k] - p, axis=1) > 2.0005).all():
            pos[k] = p
            k += 1
    return pos


def timed(f):
    t = time.perf_counter()
    out = f()
    return time.perf_counter() - t, out


def main(quick=False):
    rng = np.random.default_rng(1)
    cutoff = 2.0
    # warm up the numba kernels and the table load
    pos = monolayer(4, 0.3, rng)
    lubrication_correction(pos, np.ones(4), DofMap(4), cutoff)
    print(f"# wallsd lubrication benchmark, {time.strftime('%Y-%m-%d')}, cutoff gap/a = {cutoff}")
    print(f"{'N':>5} {'layout':>10} {'unknowns':>8} {'pairs':>6} {'M s':>8} {'inv s':>8} {'lub s':>8} "
          f"{'R total s':>9} {'cho base s':>10} {'R/base':>7}")
    for n in ([25, 49, 100] if quick else [25, 49, 100, 400]):
        pos = monolayer(n, 0.5, rng)
        radii = np.ones(n)
        for sym in ("none", "monolayer"):
            d = DofMap(n, "FTS", sym)
            tM, M = timed(lambda: mobility_matrix(pos, radii, d))
            tinv, _ = timed(lambda: spd_inverse(M, 'M'))
            tlub, _ = timed(lambda: lubrication_correction(pos, radii, d, cutoff))
            npairs = len(near_pairs(pos, radii, cutoff)[0])
            sc = wallsd.Scene.from_dict({"spheres": {"positions": pos.tolist(), "radius": 1.0},
                                         "lubrication": {"cutoff": cutoff}, "numerics": {"symmetry": sym}})
            ttot, _ = timed(lambda: wallsd.grand_resistance(sc))
            A = M + M.shape[0] * np.eye(M.shape[0])
            tb, _ = timed(lambda: sla.cho_factor(A))
            print(f"{n:5d} {'3D FTS' if sym == 'none' else 'monolayer':>10} {d.size:8d} {npairs:6d} {tM:8.4f} "
                  f"{tinv:8.4f} {tlub:8.4f} {ttot:9.4f} {tb:10.4f} {ttot / tb:7.2f}")
    print()
    print("# relative size of R2B - R2B_inf for an equal pair (the jump a cutoff at that gap leaves)")
    print(f"{'gap/a':>7} {'max|D|/max|R2B|':>16}")
    from wallsd.hydro.twosphere import resistance_scalars  # noqa: F401  (table loaded above)
    for xi in (0.1, 0.25, 0.5, 1.0, 2.0, 3.0, 4.0):
        x1 = np.zeros((1, 3))
        x2 = np.array([[2 + xi, 0.3, 0.0]]) / np.linalg.norm([2 + xi, 0.3, 0]) * (2 + xi)
        D = pair_corrections(x1, np.ones(1), x2, np.ones(1), np.arange(11), "FTS")[0]
        from wallsd._kernels.lubrication import batched_pairs
        from wallsd.hydro.twosphere import resistance_scalars as rs
        f = rs(np.array([2 + xi]), np.array([1.0]))
        R2B = np.empty((1, 22, 22))
        M2 = np.empty((1, 22, 22))
        batched_pairs(x1, np.ones(1), x2, np.ones(1), f, f, R2B, M2)
        print(f"{xi:7.2f} {np.abs(D).max() / np.abs(R2B[0]).max():16.3e}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    main(ap.parse_args().quick)
