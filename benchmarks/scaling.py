"""Time per solve against the number of spheres between walls, as a ratio to one dense Cholesky
of the particle block (6N unknowns for a monolayer) measured in the same run, and peak memory.

Cells: phi_A = 0.4 monolayers at H = 19.6 a (the classic cell's height), the period growing with
N (L = N pi / (phi_A H)); patch edge 1 a, growth 1.4, images 2; lubrication with spheres and
walls. For each N: the far-field build (sphere-patch coupling and wall elimination; once per
far-field refresh), then a solve with the far field cached (what multiple time stepping costs
per step between refreshes), then the cholesky baseline, each the best of several repetitions; ``--patches``: the 49-sphere classic cell
with patch edges 1.5 to 0.5 a (the patch count at fixed N). A Heun step is two solves: with the far
field rebuilt once per step (what refresh 0.1 a does in the classic cell) it costs one of each;
between refreshes two cached solves. Usage: python benchmarks/scaling.py [N ...]
"""

import os

os.environ.setdefault("WALLSD_CACHE_DIR", "off")  # measure the patch-system build, not the disk cache

import sys
import time
import tracemalloc

import wallsd  # noqa: F401  (first, before numpy: it sets OpenBLAS's spin time, see wallsd/__init__.py)
import numpy as np

from _timing import cholesky_baseline
from wallsd.experiments.couette import couette_cell
from wallsd.model.build import _graded, build_walls


HEADER = ("| N | patch edge / growth | patches | walls s (once) | solve with a far-field build s | "
          "solve with cached far field s | split of the cached solve | cho_factor(6N) s | build / cho | "
          "cached solve / cho | Heun step, one build / cho | Heun step, cached / cho | peak MiB |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|")


def measure(n, patch_size=1.0, growth=1.4):
    """One table row for n spheres with the given patch edge and growth."""
    from dataclasses import replace

    sc = couette_cell(n, 0.4, height=19.6, seed=2, repulsion=(0.01, 227.0), patch_size=patch_size,
                      patch_growth=growth)
    sc = sc.replace(numerics=replace(sc.numerics, far_field_refresh=1e9))  # build once, then cached
    t0 = time.perf_counter()
    w = build_walls(sc.walls)
    w.patch_system_mirror
    t_walls = time.perf_counter() - t0
    wallsd.Model(sc).solve()  # compile + first build
    # best of several (the machine is shared and noisy): builds with a fresh model each time,
    # then solves with the far field cached
    t_build = np.inf
    for _ in range(3 if n <= 200 else 1):
        model = wallsd.Model(sc)
        t0 = time.perf_counter()
        model.solve()
        t_build = min(t_build, time.perf_counter() - t0)
    t_cached, split = np.inf, {}
    for _ in range(5):
        model.timings.clear()
        t0 = time.perf_counter()
        model.solve()
        t = time.perf_counter() - t0
        if t < t_cached:
            t_cached, split = t, dict(model.timings)
    # peak memory in a separate pass (tracemalloc slows Python-bound code): walls built afresh,
    # one solve with a far-field build
    _graded.cache_clear()
    tracemalloc.start()
    w = build_walls(sc.walls)
    w.patch_system_mirror
    wallsd.Model(sc).solve()
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    _graded.cache_clear()
    t_cho = cholesky_baseline(6 * n, 7)
    s = ", ".join(f"{k} {v * 1e3:.1f} ms" for k, v in split.items())
    return (f"| {n} | {patch_size:g} / {growth:g} | {w.n_patches} | {t_walls:.2f} | {t_build:.3f} | {t_cached:.4f} | "
            f"{s} | {t_cho:.2e} | {t_build / t_cho:.0f} | {t_cached / t_cho:.1f} | "
            f"{(t_build + t_cached) / t_cho:.0f} | {2 * t_cached / t_cho:.1f} | {peak:.0f} |")


def main(ns, patches=False):
    couette_cell(4, 0.2, height=8.0)  # imports
    print(HEADER)
    if patches:  # the classic cell's 49 spheres, finer and finer walls
        for edge, growth in ((1.5, 1.5), (1.0, 1.4), (0.7, 1.3), (0.5, 1.3)):
            print(measure(49, edge, growth), flush=True)
        return
    for n in ns:
        print(measure(n), flush=True)


if __name__ == "__main__":
    args = sys.argv[1:]
    main([int(a) for a in args if a != "--patches"] or [25, 49, 100, 200], patches="--patches" in args)
