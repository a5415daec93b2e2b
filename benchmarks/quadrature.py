"""Sphere-patch quadrature: error and cost of the distance-chosen Gauss rules.

The classic cell (49 spheres, phi_A 0.4, H = L = 19.6 a, patch edge 1, growth 1.4): the
wall-corrected far-field mobility with each rule set against a reference that uses 6 x 6 points
(with subdivision) on every patch, and the sphere's velocities in the Couette flow (mobility
problem, no lubrication, so the far field alone is tested); assembly time per build, measured in
the same run. Thresholds are in patch diagonals: 6 points below t0 (split to half the distance),
4 below t1, 3 below t2, 2 below t3, 1 beyond.
"""

import os

os.environ.setdefault("WALLSD_CACHE_DIR", "off")  # measure the patch-system build, not the disk cache

import time

import wallsd  # noqa: F401  (first, before numpy: it sets OpenBLAS's spin time, see wallsd/__init__.py)
import numpy as np

from wallsd.walls import slit
from wallsd.experiments.couette import couette_cell

RULES = {
    "reference (6 pts everywhere)": (1e300, 1e300, 1e300, 1e300),
    "session 1 (3, 8, 8, inf)": (3.0, 8.0, 8.0, 1e300),
    "(3, 5, 10, inf)": (3.0, 5.0, 10.0, 1e300),
    "(3, 5, 10, 30)": (3.0, 5.0, 10.0, 30.0),
    "(2, 4, 8, 20)": (2.0, 4.0, 8.0, 20.0),
    "(3, 4, 6, 12)": (3.0, 4.0, 6.0, 12.0),
}


def main():
    sc = couette_cell(49, 0.4, seed=1, lubrication=False)
    model = wallsd.Model(sc)
    d, walls = model.dofs, model.walls
    x, r = sc.spheres.positions, sc.spheres.radii
    out = {}
    for name, thr in RULES.items():
        slit.SPHERE_PATCH_RULE = thr
        slit.wall_corrected_mobility(x, r, d, walls)  # warm
        t0 = time.perf_counter()
        for _ in range(3):
            M = slit.wall_corrected_mobility(x, r, d, walls)
        t = (time.perf_counter() - t0) / 3
        U = wallsd.solve(sc).velocities
        out[name] = (M, U, t)
    Mref, Uref, tref = out["reference (6 pts everywhere)"]
    print("| rule (t0, t1, t2, t3) | max rel err M (entries > 1e-3 max) | max |dU| | build s | ratio to reference |")
    print("|---|---|---|---|---|")
    big = np.abs(Mref) > 1e-3 * np.abs(Mref).max()
    for name, (M, U, t) in out.items():
        e = np.max(np.abs(M - Mref)[big] / np.abs(Mref)[big])
        print(f"| {name} | {e:.2e} | {np.abs(U - Uref).max():.2e} | {t:.3f} | {t / tref:.2f} |")
    slit.SPHERE_PATCH_RULE = RULES["session 1 (3, 8, 8, inf)"]


if __name__ == "__main__":
    main()
