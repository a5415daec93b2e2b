"""Particle-wall lubrication: a lone sphere near the bottom wall, every mode, against the exact
sphere-plane resistance, for gaps from 1e-6 a to 30 a, with run times.

Up to half the wall cutoff (gap < 1 a) the engine replaces the patch model's own lone-sphere far
field by the exact resistance, so the error there is the table's (~1e-12, tools/sphere_wall);
between 1 a and the cutoff 2 a the cell's own far-field extras are blended back in; beyond it
the patch walls alone give the far field. In these periodic two-wall cells the "error" against
the one-wall solution beyond the cutoff is mostly physics the one-wall solution lacks: the
periodic images (a mean flow, ~h/L for the parallel modes) and the far wall (normal modes). The exact values
are the sphere-plane functions of `wallsd.hydro.spherewall` (validated against Brenner, Jeffery,
O'Neill, Dean & O'Neill and GCB in tests/validation/test_sphere_wall_functions.py). Cells:
H = max(40, 4 h), L = H / 2, patch edge H / 40 (so the cell is wide compared with the gap; the
far wall's second reflection is part of the "error" beyond the cutoff).

Columns: relative error of XA (normal translation), YA (parallel), YB (coupling), XC (rotation
about the normal), YC (rotation about a parallel axis), YG (stresslet from parallel
translation), YH (stresslet from rotation); time of one `grand_resistance` (patch walls cached)
and of the wall correction alone, and the baseline: the same resistance without particle-wall
lubrication, measured in the same run.
"""

import time

import wallsd  # noqa: F401  (first, before numpy: it sets OpenBLAS's spin time, see wallsd/__init__.py)
import numpy as np

from wallsd.walls.lubrication import basis_tensors, plane_scalars

ENTRIES = {"XA": (1, 1), "YA": (0, 0), "YB": (5, 0), "XC": (4, 4), "YC": (5, 5), "YG": (7, 0), "YH": (7, 5)}


def scene(eps, walls=True):
    h = 1.0 + eps
    H = max(40.0, 4 * h)
    return wallsd.Scene.from_dict({
        "spheres": {"positions": [[H / 4, h, 0.0]], "radius": 1.0},
        "walls": {"height": H, "period": H / 2, "top_velocity": [0.0, 0.0, 0.0], "patch_size": H / 40,
                  "patch_growth": 1.3},
        "lubrication": {"cutoff": 2.0, "walls": walls},
        "numerics": {"symmetry": "none"},
    })


def main():
    print("| gap/a | " + " | ".join(ENTRIES) + " | R s | wall term s | R without wall term s |")
    print("|---|" + "---|" * (len(ENTRIES) + 3))
    for eps in (1e-6, 1e-4, 1e-2, 0.1, 0.5, 1.0, 1.9, 3.0, 10.0, 30.0):
        sc = scene(eps)
        wallsd.grand_resistance(sc)  # warm-up: patch system factored, kernels compiled
        model = wallsd.Model(sc, route="resistance")
        t0 = time.perf_counter()
        R = model.resistance_matrix(sc.spheres.positions)
        t_r = time.perf_counter() - t0
        t_w = model.timings.get("wall_lubrication", 0.0)
        sc0 = scene(eps, walls=False)
        wallsd.grand_resistance(sc0)
        t0 = time.perf_counter()
        wallsd.grand_resistance(sc0)
        t_0 = time.perf_counter() - t0
        e = float(sc.spheres.positions[0, 1]) - 1.0
        Rex = np.tensordot(plane_scalars(e), basis_tensors([0.0, -1.0, 0.0]), axes=1)
        errs = [abs(R[c] / Rex[c] - 1) for c in ENTRIES.values()]
        print(f"| {eps:g} | " + " | ".join(f"{x:.1e}" for x in errs) + f" | {t_r:.3f} | {t_w:.4f} | {t_0:.3f} |")


if __name__ == "__main__":
    main()
