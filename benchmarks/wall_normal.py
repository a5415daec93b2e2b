"""The wall-normal stress against the wall numerics (issue 17): one table, one run.

One configuration, the classic cell's start (`default_scene`: 49 spheres, L = H = 19.6 a,
lubrication with spheres and walls, the default repulsion). For each setting of the numerics
that are not physics (patch edge and growth, near-region half width, explicit images, the dense
or the tabulated far field): the wall-normal stress by the reciprocal theorem
(`wallsd.analysis.rheology.wall_normal_stress`), eta_wall, N2 from the particle stress, the
normal force of the top wall by the direct patch sum (`wall_forces_direct`, for comparison: the
patch model fixes it only up to a uniform pressure on both walls), and the solve time. Each
column's change against the first row is the numerics' error in it.

Usage: python benchmarks/wall_normal.py
"""

import os

os.environ.setdefault("WALLSD_CACHE_DIR", "off")

import time
from dataclasses import replace

import wallsd  # noqa: F401

from wallsd.analysis.rheology import observables, wall_forces_direct
from wallsd.experiments.couette import default_scene

SETTINGS = [
    ("tabulated, edge 1, growth 1.4 (default)", {}),
    ("tabulated, edge 0.7", {"patch_size": 0.7}),
    ("tabulated, edge 0.5, growth 1.3", {"patch_size": 0.5, "patch_growth": 1.3}),
    ("dense, edge 1", {"far_field": "dense"}),
    ("dense, edge 1, images 2", {"far_field": "dense", "images": 2}),
    ("dense, edge 1, half width 3 H", {"far_field": "dense", "half_width": "3H"}),
]


def main():
    sc0 = default_scene()
    H = float(sc0.walls.height)
    print(f"# wall_normal, {time.strftime('%Y-%m-%d')}\n")
    print("| setting | wall-normal stress | eta_wall | N2 | top normal force, reciprocal | top normal force, "
          "direct patch sum | direct - reciprocal | solve s |\n|---|---|---|---|---|---|---|---|")
    for name, change in SETTINGS:
        change = dict(change)
        if change.get("half_width") == "3H":
            change["half_width"] = 3 * H
        sc = sc0.replace(walls=replace(sc0.walls, **change))
        model = wallsd.Model(sc)
        t0 = time.perf_counter()
        sol = model.solve()
        t = time.perf_counter() - t0
        ob = observables(model, sol)
        direct = wall_forces_direct(model, sol)[1, 1]
        print(f"| {name} | {ob['wall_normal_stress']:.6f} | {ob['eta_wall']:.6f} | {ob['N2']:.6f} | "
              f"{sol.wall_forces[1, 1]:.6f} | {direct:.6f} | {direct - sol.wall_forces[1, 1]:.1e} | {t:.1f} |", flush=True)


if __name__ == "__main__":
    main()
