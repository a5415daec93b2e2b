"""Error against run time of the tabulated wall correction (issue 16 item 3), one table.

The classic cell's 49-sphere start (H = L = 19.6 a, growth 1.4, |z| <= 2H) at patch edge 1 (the
default run's mesh) and 0.5. For each table setting (phase samples p per patch column, Chebyshev
nodes n_y in y): the table's build time and size, the far-field build per configuration (best of
5; as the resistance route builds it, without a Cholesky of its own) as a ratio to one Cholesky of the 6N particle block measured in this run, and the largest
entry error relative to the largest entry against

* the dense route averaged over 16 common shifts within a column (what the table represents:
  the interpolation error), and
* the dense route itself (adds the patch mesh's phase dependence, a discretisation error of the
  mesh that the table averages out).

The dense route's own build time is the first row of each block. Usage:
python benchmarks/walls_table.py [--quick]
"""

import os

os.environ.setdefault("WALLSD_CACHE_DIR", "off")

import sys
import time

import wallsd  # noqa: F401  (first: OpenBLAS spin time)
import numpy as np

from _timing import cholesky_baseline
from wallsd.dofs import DofMap
from wallsd.experiments.couette import default_scene
from wallsd.walls.slit import graded_walls, wall_corrected_mobility
from wallsd.walls.table import TabulatedWalls, phases_for, tabulated_mobility

H = L = 19.61746925739275


def best(f, n=5):
    t = np.inf
    for _ in range(n):
        t0 = time.perf_counter()
        out = f()
        t = min(t, time.perf_counter() - t0)
    return t, out


def main(quick=False):
    sc = default_scene()
    pos, rad = np.asarray(sc.spheres.positions), np.asarray(sc.spheres.radii)
    d = DofMap(len(pos), symmetry="monolayer")
    cho = cholesky_baseline(d.size, 20)
    print(f"# walls_table, {time.strftime('%Y-%m-%d')}; one Cholesky of {d.size} unknowns: {cho * 1e3:.2f} ms\n")
    print("| patch edge | route | table build s | table MiB | far-field build ms | build / Cholesky | "
          "err vs phase-averaged dense | err vs dense |")
    print("|---|---|---|---|---|---|---|---|")
    settings = [(None, 64)] if quick else [(4, 40), (8, 40), (8, 64), (16, 96), (None, 64)]
    for edge in (1.0, 0.5):
        walls = graded_walls(H, L, 2 * H, edge, 1.4)
        h = L / walls.columns.n
        wall_corrected_mobility(pos, rad, d, walls)  # patch system, compilation
        t_dense, dense = best(lambda: wall_corrected_mobility(pos, rad, d, walls))
        avg = 0.0
        for s in range(16):
            moved = pos.copy()
            moved[:, 0] = (moved[:, 0] + s * h / 16) % L
            avg = avg + wall_corrected_mobility(moved, rad, d, walls) / 16
        scale = np.abs(avg).max()
        print(f"| {edge:g} | dense | - | - | {t_dense * 1e3:.0f} | {t_dense / cho:.0f} | "
              f"{np.abs(dense - avg).max() / scale:.1e} | 0 |")
        for p, ny in settings:
            tw = TabulatedWalls(walls, rad, phases=p, y_nodes=ny)
            t0 = time.perf_counter()
            tab = tw.table(0, 0)
            t_table = time.perf_counter() - t0
            tabulated_mobility(pos, rad, d, tw)  # compile, tables
            # as the resistance route builds it (the inverse that follows proves it positive definite)
            t_fast, fast = best(lambda: tabulated_mobility(pos, rad, d, tw, check=False))
            label = f"p = {p}" if p is not None else f"default (p = {phases_for(walls)})"
            print(f"| {edge:g} | tabulated {label}, n_y = {ny} | {t_table:.1f} | {tab.values.nbytes / 2**20:.0f} | "
                  f"{t_fast * 1e3:.1f} | {t_fast / cho:.0f} | {np.abs(fast - avg).max() / scale:.1e} | "
                  f"{np.abs(fast - dense).max() / scale:.1e} |")


if __name__ == "__main__":
    main("--quick" in sys.argv)
