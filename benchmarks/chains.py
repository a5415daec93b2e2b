"""Chains of N spheres (gap 1e-5 a) against slender-body theory (seed fig. 2).

Prints, for N = 2..20: U/U_SB for an axial force on one end sphere (U = mean axial velocity of
the chain) and S12/S12_SB for a chain along the compressional axis of a pure strain, with
lubrication (full SD) and far-field only (no lubrication), and the run time of each solve.
Slender-body formulas: wallsd.experiments.chains (Batchelor 1970, 1971).

Run: python benchmarks/chains.py
"""

from __future__ import annotations

import time


import wallsd
from wallsd.experiments.chains import (chain_axial_scene, chain_strain_scene, sbt_axial_velocity,
                           sbt_stresslet_xy)

GAP = 1e-5


def main():
    wallsd.solve(chain_axial_scene(3, GAP))  # warm up numba and the tables
    print(f"# chains vs slender-body theory, gap {GAP:g} a, {time.strftime('%Y-%m-%d')}")
    print(f"{'N':>3} {'U/U_SB SD':>10} {'U/U_SB far':>11} {'S12/SB SD':>10} {'S12/SB far':>11} {'SD s':>7}")
    for n in [2, 3, 4, 5, 6, 8, 10, 12, 15, 20]:
        t = time.perf_counter()
        u = wallsd.solve(chain_axial_scene(n, GAP)).velocities[:, 0].mean()
        s = wallsd.solve(chain_strain_scene(n, GAP)).stresslets[:, 0, 1].sum()
        dt = time.perf_counter() - t
        uf = wallsd.solve(chain_axial_scene(n, GAP, lubrication=False)).velocities[:, 0].mean()
        sf = wallsd.solve(chain_strain_scene(n, GAP, lubrication=False)).stresslets[:, 0, 1].sum()
        usb = sbt_axial_velocity(n, 1.0)
        ssb = sbt_stresslet_xy(n, 0.5)
        print(f"{n:3d} {u / usb:10.4f} {uf / usb:11.4f} {s / ssb:10.4f} {sf / ssb:11.4f} {dt:7.3f}")


if __name__ == "__main__":
    main()
