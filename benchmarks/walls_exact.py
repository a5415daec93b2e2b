"""Exact image sums and the block-circulant patch system (issue 16 items 1-2): one table.

Rows (each measured in this run, on this machine):

* images knob: the classic-cell wall-corrected mobility with 0, 2 and 6 explicit images before
  the Gauss tail, against 0 (it must not change: the sums are exact);
* shift by whole patch columns (1, 5 and 10 columns) and by half a column (the patch
  discretisation's own phase dependence, physics of the mesh, not of the sums), patch edge 1 and
  0.5 a;
* circulant against dense: the same mobility through both patch-system routes, and the time of
  the patch system (assembly + factorisation) and of one elimination, as ratios to one Cholesky of
  the 6N particle block;
* a large cell, H = 40 a, L = 160 a at the default mesh (patch edge 0.5, growth 1.3: 18,560
  patches, refused before as a dense system of 24 GiB): first solve, a later solve, peak memory.

Usage: python benchmarks/walls_exact.py
"""

import os

os.environ.setdefault("WALLSD_CACHE_DIR", "off")  # time the patch systems, not the disk cache

import dataclasses
import resource
import time

import wallsd  # noqa: F401  (first: OpenBLAS spin time)
import numpy as np

from _timing import cholesky_baseline
from wallsd.dofs import DofMap
from wallsd.walls import slit
from wallsd.walls.slit import graded_walls, wall_corrected_mobility

H = L = 19.61746925739275  # the classic cell (n = 49, phi_A = 0.4)


def classic_positions():
    from wallsd.experiments.couette import default_scene

    sc = default_scene()
    return np.asarray(sc.spheres.positions), np.asarray(sc.spheres.radii)


def rel(a, b):
    return float(np.abs(a - b).max() / np.abs(b).max())


def main():
    pos, rad = classic_positions()
    d = DofMap(len(pos), symmetry="monolayer")
    cho = cholesky_baseline(d.size, 20)
    print(f"# walls_exact, {time.strftime('%Y-%m-%d')}; one Cholesky of the {d.size} particle unknowns: "
          f"{cho * 1e3:.2f} ms\n")
    print("| check | setting | result |\n|---|---|---|")
    base_walls = graded_walls(H, L, 2 * H, 1.0, 1.4)
    base = wall_corrected_mobility(pos, rad, d, base_walls)
    for M in (2, 6):
        w = dataclasses.replace(base_walls, images=M)
        print(f"| images knob | {M} explicit images vs 0 | max rel. change {rel(wall_corrected_mobility(pos, rad, d, w), base):.1e} |")
    for ps in (1.0, 0.5):
        walls = base_walls if ps == 1.0 else graded_walls(H, L, 2 * H, ps, 1.4)
        ref = base if ps == 1.0 else wall_corrected_mobility(pos, rad, d, walls)
        h = L / walls.columns.n
        for k in (1, 5, 10, 0.5):
            moved = pos.copy()
            moved[:, 0] = (moved[:, 0] + k * h) % L
            r = rel(wall_corrected_mobility(moved, rad, d, walls), ref)
            what = "half a column (mesh phase)" if k == 0.5 else f"{k} whole columns"
            print(f"| shift | patch edge {ps:g}, {what} | max rel. change {r:.1e} |")
    # circulant vs dense: patch edge 0.5 (2,000 even modes) and 0.35
    for ps in (0.5, 0.35):
        times = {}
        mob = {}
        for route in ("dense", "circulant"):
            slit.CIRCULANT_MIN_UNKNOWNS = 10**9 if route == "dense" else 0
            walls = graded_walls(H, L, 2 * H, ps, 1.4)
            if route == "dense":
                walls = dataclasses.replace(walls, structured=False)
            t0 = time.perf_counter()
            system = walls.patch_system_mirror
            t_sys = time.perf_counter() - t0
            reps, cols, scale = walls.mirror_reduction
            _, Msp = slit.sphere_patch_coupling(pos, rad, d, walls, patches=reps)
            Msp = Msp[:, cols] * scale
            Bs = slit._translation_rows(d, (0, 1))
            best = np.inf
            for _ in range(5):
                t0 = time.perf_counter()
                system.eliminate(Msp, Bs)
                best = min(best, time.perf_counter() - t0)
            times[route] = (t_sys, best, system.method, Msp.shape[1])
            mob[route] = wall_corrected_mobility(pos, rad, d, walls)
        slit.CIRCULANT_MIN_UNKNOWNS = 2000
        for route, (ts, te, method, pe) in times.items():
            print(f"| patch system | edge {ps:g} ({pe} even modes), {method} | assembly + factor {ts:.2f} s; "
                  f"elimination {te * 1e3:.1f} ms = {te / cho:.1f} Cholesky |")
        print(f"| circulant = dense | edge {ps:g} | max rel. difference of the mobility {rel(mob['circulant'], mob['dense']):.1e} |")
    # the large cell
    sc = wallsd.Scene.from_dict({"spheres": {"positions": [[80.0, 3.0, 0.0], [84.0, 20.0, 0.0]]},
                                 "walls": {"height": 40.0, "period": 160.0, "top_velocity": [1.0, 0.0, 0.0]}})
    t0 = time.perf_counter()
    model = wallsd.Model(sc)
    p0 = np.asarray(sc.spheres.positions)
    sol = model.solve(p0)
    t_first = time.perf_counter() - t0
    t0 = time.perf_counter()
    model.solve(p0 + [[0.3, 0.0, 0.0], [0.0, 0.0, 0.0]])
    t_next = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    u = sol.velocities[:, 0]
    print(f"| large cell | H = 40, L = 160, default mesh ({model.walls.n_patches} patches) | first solve {t_first:.1f} s, "
          f"next {t_next * 1e3:.0f} ms, peak RSS {peak:.0f} MiB (whole run); U_x = {u[0]:.5f}, {u[1]:.5f} "
          f"(Couette at y: {3 / 40:.5f}, {20 / 40:.5f}) |")


if __name__ == "__main__":
    main()
