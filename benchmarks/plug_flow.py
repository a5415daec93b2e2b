"""Plug flow at phi_A = 0.6? The seed's concentrated cell under variations of start and walls.

Brady & Bossis (1988), from Durlofsky & Brady (1989), report for 25 spheres at phi_A = 0.6
(a/H = 0.0874, L = H = 11.44 a) a plug: the particle-averaged x-velocity flat at ~dU/2 across the
middle with rapid shear next to the walls. This script shears that cell (lubrication with
spheres and walls, repulsion F0 = 0.01, tau = 227, Heun dt <= 0.5, tolerance 1e-3, far-field
refresh 0.1 a) from several starts and with variations of the walls, and prints for each the
particle velocity profile over the second half of the run (8 bins across the gap), the shear
rate of the middle half in units of dU/H (1 = the linear Couette profile, 0 = a plug), the mean
wall-route eta_r and the fraction of time a cluster (gaps < 0.1 a) spans the gap.

Variants: random starts (seeds 1-3); lattice starts of 5 rows of 5 (row spacing 1.95 a,
interlocked, or a square lattice, sliding freely); the particle-wall lubrication switched off
(walls that drag the wall layer less); coarse patches (edge 3 a, "leakier" walls).
Usage: python benchmarks/plug_flow.py [T]   (default T = 100; about 3 minutes here)
"""

import sys
import time

import wallsd  # noqa: F401  (first, before numpy: it sets OpenBLAS's spin time, see wallsd/__init__.py)
import numpy as np

from wallsd.experiments.couette import couette_cell, shear
from wallsd.analysis.observables import velocity_profile
from wallsd.scene import Scene


def lattice(kind, H, L):
    """5 rows of 5 spheres centred in the gap: 'nested' rows 1.95 a apart, alternate rows offset
    by half a spacing (they cannot slide without opening up); 'square' rows (H - 2.6)/4 apart."""
    dx = L / 5
    s = 1.95 if kind == "nested" else (H - 2.6) / 4
    pos = []
    for k in range(5):
        y = H / 2 + (k - 2) * s
        off = 0.5 * dx if (k % 2 and kind == "nested") else 0.0
        pos += [[0.25 * dx + off + j * dx, y, 0.0] for j in range(5)]
    return np.array(pos)


def run(label, T, seed=3, start=None, walls=None, wall_lubrication=True):
    sc = couette_cell(25, 0.6, seed=seed, duration=T, dt=0.5, repulsion=(0.01, 227.0), far_field_refresh=0.1)
    H, L = float(sc.walls.height), float(sc.walls.period)
    d = sc.to_dict()
    if start is not None:
        d["spheres"]["positions"] = lattice(start, H, L).tolist()
    if walls:
        d["walls"].update(walls)
    if not wall_lubrication:
        d["lubrication"]["walls"] = False
    sc = Scene.from_dict(d)
    t0 = time.perf_counter()
    res = shear(sc)
    wall = time.perf_counter() - t0
    a = res.arrays()
    keep = a["time"] >= 0.5 * T
    y = a["positions"][keep, :, 1].ravel()
    u = a["velocities"][keep, :, 0].ravel()
    prof = velocity_profile(y, u, H, 8)
    mid = np.abs(y - H / 2) < H / 4
    slope = np.polyfit(y[mid], u[mid], 1)[0] * H if mid.sum() > 2 else float("nan")
    return (label, prof.mean, slope, float(np.mean(a["eta_wall"][keep])), float(np.mean(a["spanning"][keep])), wall)


def main(T=100.0):
    couette_cell(4, 0.2, height=8.0, duration=1.0)  # imports
    rows = [run("random start, seed 1", T, seed=1), run("random start, seed 2", T, seed=2),
            run("random start, seed 3", T, seed=3),
            run("5 x 5 lattice, interlocked rows", T, start="nested"),
            run("5 x 5 square lattice", T, start="square"),
            run("seed 3, no particle-wall lubrication", T, wall_lubrication=False),
            run("seed 3, patch edge 3 a", T, walls={"patch_size": 3.0})]
    print(f"25 spheres, phi_A = 0.6, H = L = 11.44 a, to t = {T:g}; profiles over t > {T / 2:g}")
    print("| run | u_x/dU in 8 bins across the gap | middle shear rate / (dU/H) | eta_r | spanning | wall s |")
    print("|---|---|---|---|---|---|")
    for label, prof, slope, eta, span, wall in rows:
        p = " ".join("-" if not np.isfinite(v) else f"{v:.2f}" for v in prof)
        print(f"| {label} | {p} | {slope:.2f} | {eta:.2f} | {span:.2f} | {wall:.0f} |")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 100.0)
