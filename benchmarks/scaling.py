"""Time per solve against the number of spheres between walls, as a ratio to one dense Cholesky
of the particle block (6N unknowns for a monolayer) measured in the same run, and peak memory.

Cells: phi_A = 0.4 monolayers at H = 19.6 a (the classic cell's height), the period growing with
N (L = N pi / (phi_A H)); patch edge 1 a, growth 1.4, images 2; lubrication with spheres and
walls. For each N: the far-field build (sphere-patch coupling and wall elimination; once per
far-field refresh), then a solve with the far field cached (what multiple time stepping costs
per step between refreshes), then the cholesky baseline. Usage: python benchmarks/scaling.py [N ...]
"""

import os

os.environ.setdefault("WALLSD_CACHE_DIR", "off")  # measure the patch-system build, not the disk cache

import sys
import time
import tracemalloc

import wallsd  # noqa: F401  (first, before numpy: it sets OpenBLAS's spin time, see wallsd/__init__.py)
import numpy as np
import scipy.linalg as sla

import wallsd
from wallsd.experiments import couette_cell
from wallsd.resistance import TIMINGS, FarFieldCache, reset_timings


def main(ns):
    couette_cell(4, 0.2, height=8.0)  # imports
    print("| N | patches | walls s (once) | far-field build s | solve with cached far field s | split of the cached solve | "
          "cho_factor(6N) s | build / cho | cached solve / cho | peak MiB |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n in ns:
        sc = couette_cell(n, 0.4, height=19.6, seed=2, repulsion=(0.01, 227.0))
        from wallsd.slit import walls_for_scene

        tracemalloc.start()
        t0 = time.perf_counter()
        w = walls_for_scene(sc.walls)
        w.patch_system_mirror
        t_walls = time.perf_counter() - t0
        far = FarFieldCache(1e9)
        wallsd.solve(sc, far=far)  # compile + first build
        far = FarFieldCache(1e9)
        reset_timings()
        t0 = time.perf_counter()
        wallsd.solve(sc, far=far)
        t_build = time.perf_counter() - t0
        reset_timings()
        t0 = time.perf_counter()
        for _ in range(3):
            wallsd.solve(sc, far=far)
        t_cached = (time.perf_counter() - t0) / 3
        split = {k: v / 3 for k, v in TIMINGS.items()}
        peak = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
        m = 6 * n
        A = np.random.default_rng(0).normal(size=(m, m))
        A = A @ A.T + m * np.eye(m)
        t0 = time.perf_counter()
        for _ in range(5):
            sla.cho_factor(A)
        t_cho = (time.perf_counter() - t0) / 5
        s = ", ".join(f"{k} {v * 1e3:.1f} ms" for k, v in split.items())
        print(f"| {n} | {w.n_patches} | {t_walls:.2f} | {t_build:.3f} | {t_cached:.4f} | {s} | {t_cho:.2e} | "
              f"{t_build / t_cho:.0f} | {t_cached / t_cho:.1f} | {peak:.0f} |")


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [25, 49, 100, 200])
