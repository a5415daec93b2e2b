"""Couette-cell runs: time per step and its split, and the error that multiple time stepping costs.

The seed's classic cell (Brady & Bossis 1988): 49 spheres, phi_A = 0.4, a/H = 0.051, L = H,
set velocity dU = 1, two-sphere and particle-wall lubrication, weak repulsion (F0 = 0.01,
tau = 227). For each far-field refresh distance the cell is sheared to t = T (Heun, dt <= 1,
tolerance 1e-3) from the same start; the table gives the wall time, solves, far-field builds,
the time split, the mean wall-route viscosity and the largest position difference from the
run that rebuilds the far field at every solve (refresh 0, the baseline measured in the same
run). Usage: python benchmarks/couette.py [T]   (default T = 20; the README quotes T = 20)
"""

import sys
import time

import wallsd  # noqa: F401  (first, before numpy: it sets OpenBLAS's spin time, see wallsd/__init__.py)
import numpy as np

from wallsd.experiments.couette import couette_cell, shear


def run(T, refresh):
    sc = couette_cell(49, 0.4, seed=1, duration=T, dt=1.0, far_field_refresh=refresh, repulsion=(0.01, 227.0))
    t0 = time.perf_counter()
    res = shear(sc)
    return sc, res, time.perf_counter() - t0


def main(T=20.0):
    couette_cell(4, 0.2, height=8.0, duration=1.0)  # warm-up (numba compile) outside the timings
    rows = []
    base = None
    for refresh in (0.0, 0.1, 0.25, 0.5):
        sc, res, wall = run(T, refresh)
        a = res.arrays()
        x = a["positions"][-1]
        if base is None:
            base = x
        d = x - base
        L = float(sc.walls.period)
        d[:, 0] -= L * np.round(d[:, 0] / L)
        tim = res.stats["timings"]
        rows.append((refresh, wall, res.stats["solves"], res.stats["far_field_builds"], tim, np.mean(a["eta_wall"]),
                     np.abs(d).max(), len(a["time"]) - 1))
    print(f"classic cell to t = {T:g}: 49 spheres, H = L = {float(sc.walls.height):.4g}")
    print("| refresh | wall s | steps | solves | builds | far field s | inverse s | lubrication s | wall lub s | solve s | "
          "other s | mean eta_r | max |dx| vs refresh 0 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r, wall, ns, nb, tim, eta, dx, steps in rows:
        print(f"| {r:g} | {wall:.1f} | {steps} | {ns} | {nb} | {tim.get('far_field', 0):.1f} | {tim.get('inverse', 0):.1f} | "
              f"{tim.get('lubrication', 0):.1f} | {tim.get('wall_lubrication', 0):.1f} | {tim.get('solve', 0):.1f} | "
              f"{tim.get('other', 0):.1f} | {eta:.4f} | {dx:.2e} |")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 20.0)
