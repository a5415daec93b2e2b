"""Walls: error against the exact two-wall far field (Swan & Brady 2010) next to the run time,
for several patch sizes, gradings, near-region half-widths Zc, periods L and image counts.

One sphere at mid-channel, H = 10 a; error of 6 pi mu a M_UF parallel (x, the periodic
direction) and normal (y) relative to 1 - f1/H + f3/H^3 - f5/H^5 (f1 = 2.00824, f3 = 3.34365,
f5 = 5.41318) and 1 - g1/H + g3/H^3 - g5/H^5 (g1 = 2.90314, g3 = 6.32610, g5 = 7.06805).
Times: patch-system assembly + factorization (once per wall set) and the sphere part.
Baseline: one scipy.linalg.lu_factor of a random matrix of the patch-system size, same run.

Run: python benchmarks/walls.py
"""

from __future__ import annotations

import os

os.environ.setdefault("WALLSD_CACHE_DIR", "off")  # measure the patch-system build, not the disk cache

import time

import wallsd  # noqa: F401  (first, before numpy: it sets OpenBLAS's spin time, see wallsd/__init__.py)
import numpy as np
import scipy.linalg as sla

from wallsd.dofs import DofMap
from wallsd.walls.slit import graded_walls, wall_corrected_mobility

H = 10.0
PAR = 1 - 2.00824 / H + 3.34365 / H**3 - 5.41318 / H**5
NOR = 1 - 2.90314 / H + 6.32610 / H**3 - 7.06805 / H**5

CASES = [  # (L, Zc, h_min, growth, images)
    (40, 20, 1.0, 1.4, 2), (40, 20, 0.5, 1.3, 2), (40, 20, 0.5, 1.2, 2), (40, 20, 0.25, 1.2, 2),
    (40, 10, 0.5, 1.3, 2), (40, 40, 0.5, 1.3, 2),
    (40, 20, 0.5, 1.3, 0), (40, 20, 0.5, 1.3, 1), (40, 20, 0.5, 1.3, 4),
    (20, 20, 0.5, 1.3, 2), (80, 20, 0.5, 1.3, 2),
]


def main():
    d = DofMap(1, "FTS", "none")
    w = graded_walls(4.0, 8.0, 4.0, 1.0, 1.5, x_centre=4.0)  # warm up numba
    wall_corrected_mobility(np.array([[4.0, 2.0, 0.0]]), np.ones(1), d, w)
    print(f"# walls benchmark {time.strftime('%Y-%m-%d')}: one sphere at mid-channel, H = {H:g} a")
    print(f"{'L':>4} {'Zc':>4} {'h_min':>6} {'growth':>6} {'M':>2} {'patches':>7} {'err par':>9} {'err nor':>9} "
          f"{'walls s':>8} {'sphere s':>8} {'lu base s':>9}")
    for L, Zc, h, g, M in CASES:
        walls = graded_walls(H, float(L), float(Zc), h, g, x_centre=L / 2, images=M)
        t0 = time.perf_counter()
        walls.patch_system
        t1 = time.perf_counter()
        Mm = wall_corrected_mobility(np.array([[L / 2, H / 2, 0.0]]), np.ones(1), d, walls)
        t2 = time.perf_counter()
        n = 3 * walls.n_patches + 3
        A = np.random.default_rng(0).normal(size=(n, n))
        t3 = time.perf_counter()
        sla.lu_factor(A)
        t4 = time.perf_counter()
        ep = 6 * np.pi * Mm[0, 0] / PAR - 1
        en = 6 * np.pi * Mm[1, 1] / NOR - 1
        print(f"{L:4d} {Zc:4d} {h:6.2f} {g:6.2f} {M:2d} {walls.n_patches:7d} {ep:+9.5f} {en:+9.5f} "
              f"{t1 - t0:8.2f} {t2 - t1:8.3f} {t4 - t3:9.3f}")


if __name__ == "__main__":
    main()
