"""How the x-periodic image sums converge today, and how translation invariant the cell is (the
baseline of issue 16: untruncated sums should make both columns of errors round-off).

Prints two tables for the classic cell (H = L = 19.6 a, 49 spheres at phi_A = 0.4, seed 1, patch
edge 1, growth 1.4, |z| <= 2H, no lubrication so that only the far field is measured):

1. eta_wall (reciprocal theorem), the top wall's shear force and the direct patch-sum normal force
   against the image count M (explicit images per side before the exact Gauss tail: nothing may change), with the time of one
   far-field build;
2. a forced pair (20 uniform patch columns, edge 0.98) shifted by whole columns: the largest
   change of the velocities, which would be round-off for an exactly periodic cell.

    .venv/bin/python benchmarks/periodic_images.py [--quick]
"""

from __future__ import annotations

import sys
import time

import wallsd  # noqa: F401  (first, before numpy: OpenBLAS spin time, see wallsd/__init__.py)
import numpy as np

from wallsd.analysis.rheology import observables, wall_forces_direct
from wallsd.experiments.couette import couette_cell


def image_table(images):
    print("| images M | sums | eta_wall | top shear force | top normal force (direct sum) | build s |")
    print("|---|---|---|---|---|---|")
    for M in images:
        sc = couette_cell(49, 0.4, seed=1, lubrication=False, images=M)
        model = wallsd.Model(sc)
        model.solve()  # walls factored, kernels compiled (far_field_refresh = 0: every solve builds)
        t0 = time.perf_counter()
        sol = model.solve()
        t = time.perf_counter() - t0
        ob = observables(model, sol)
        direct = wall_forces_direct(model, sol)
        print(f"| {M} | exact | {ob['eta_wall']:.6f} | "
              f"{sol.wall_forces[1, 0]:.5f} | {direct[1, 1]:.4f} | {t:.2f} |", flush=True)


def shift_table(images=2):
    L, dx = 19.6, 0.98
    pos = np.array([[2.3, 4.0, 0.0], [5.1, 6.2, 0.0], [16.9, 12.5, 0.0]])

    def solve(x):
        return wallsd.solve(wallsd.Scene.from_dict({
            "spheres": {"positions": x.tolist(), "radius": 1.0,
                        "forces": [[1.0, 0.3, 0.0], [-0.5, 0.2, 0.0], [0.0, -0.4, 0.0]]},
            "walls": {"height": 19.6, "period": L, "top_velocity": [1.0, 0.0, 0.0], "patch_size": dx,
                      "patch_growth": 1.6, "images": images}}))

    base = solve(pos)
    print(f"\n| shift (columns of {dx} a), images {images} | max change of the velocities / max velocity |")
    print("|---|---|")
    for k in (1, 10, 13):
        x = pos.copy()
        x[:, 0] = np.mod(x[:, 0] + k * dx, L)
        d = np.abs(solve(x).velocities - base.velocities).max() / np.abs(base.velocities).max()
        print(f"| {k} | {d:.2e} |", flush=True)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    print(f"periodic images, {time.strftime('%Y-%m-%d')}")
    image_table((1, 2, 4) if "--quick" in argv else (1, 2, 4, 8, 12))
    shift_table()
    return 0


if __name__ == "__main__":
    sys.exit(main())
