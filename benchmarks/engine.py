"""Engine speed: assembly, factorization and solve of the far-field FTS grand mobility.

Prints, for N = 25, 49, 100, 400 spheres (random 3D configurations, FTS level, 11N unknowns,
and the monolayer reduction, 6N unknowns):

* assembly of M-infinity (numba kernel, warmed up first),
* Cholesky factorization of the block that the mobility solve factors,
* the whole `wallsd.solve` (mobility problem in simple shear),
* baseline: one `scipy.linalg.cho_factor` of an SPD matrix of the same size as M, measured in
  the same run, and the ratio solve / baseline,
* peak memory of the solve (tracemalloc, numpy allocations included).

Run: python benchmarks/engine.py [--quick]
"""

from __future__ import annotations

import argparse
import platform
import time
import tracemalloc

import wallsd  # noqa: F401  (first, before numpy: it sets OpenBLAS's spin time, see wallsd/__init__.py)
import numpy as np
import scipy.linalg as sla

from wallsd.dofs import DofMap
from wallsd.hydro.mobility import mobility_matrix


def spheres(n, rng, monolayer):
    # random sequential placement at a moderate density
    box = (n * (np.pi if monolayer else 4.19) / (0.3 if monolayer else 0.15)) ** (1 / (2 if monolayer else 3))
    pos = np.zeros((n, 3))
    k = 0
    while k < n:
        p = rng.uniform(0, box, 3)
        if monolayer:
            p[2] = 0
        if k == 0 or (np.linalg.norm(pos[:k] - p, axis=1) > 2.05).all():
            pos[k] = p
            k += 1
    return pos


def best(f, repeat):
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t)
    return min(ts)


def main(quick=False):
    rng = np.random.default_rng(0)
    sizes = [25, 49, 100] if quick else [25, 49, 100, 400]
    # warm up numba (compile / cache load) outside the timings
    mobility_matrix(np.array([[0.0, 0, 0], [3.0, 0, 0]]), np.ones(2), DofMap(2))
    print(f"# wallsd engine benchmark, {time.strftime('%Y-%m-%d')}, {platform.processor() or platform.machine()}, "
          f"numpy {np.__version__}")
    print(f"{'N':>5} {'layout':>10} {'unknowns':>8} {'assemble s':>11} {'factor s':>9} {'solve s':>9} "
          f"{'cho_factor base s':>17} {'solve/base':>10} {'peak MiB':>9}")
    for n in sizes:
        for mono in (False, True):
            pos = spheres(n, rng, mono)
            d = {"spheres": {"positions": pos.tolist(), "radius": 1.0}, "flow": {"shear_rate": 1.0},
                 "numerics": {"symmetry": "monolayer" if mono else "none"}}
            sc = wallsd.Scene.from_dict(d)
            dofs = wallsd.make_plan(sc).dofs
            rep = 3 if n <= 100 else 1
            t_asm = best(lambda: mobility_matrix(pos, np.ones(n), dofs), rep)
            M = mobility_matrix(pos, np.ones(n), dofs)
            strain = dofs.mask([6, 7, 8, 9, 10])
            Mss = M[np.ix_(strain, strain)]
            t_fac = best(lambda: sla.cho_factor(Mss), rep)
            wallsd.solve(sc)
            t_sol = best(lambda: wallsd.solve(sc), rep)
            A = rng.normal(size=M.shape)
            A = A @ A.T + M.shape[0] * np.eye(M.shape[0])
            t_base = best(lambda: sla.cho_factor(A), rep)
            tracemalloc.start()
            wallsd.solve(sc)
            peak = tracemalloc.get_traced_memory()[1] / 2**20
            tracemalloc.stop()
            print(f"{n:5d} {'monolayer' if mono else '3D FTS':>10} {dofs.size:8d} {t_asm:11.4f} {t_fac:9.4f} "
                  f"{t_sol:9.4f} {t_base:17.4f} {t_sol / t_base:10.2f} {peak:9.1f}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    main(ap.parse_args().quick)
