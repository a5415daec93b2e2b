"""Example 04: the velocity profile of a concentrated monolayer (Brady & Bossis 1988, plug flow).

Nondimensionalization: a = 1, mu = 1, top-wall speed dU = 1 (bottom at rest), time in a/dU.
25 spheres at phi_A = 0.6 in a cell with L = H (H = 11.4 a), lubrication with spheres and
walls, weak repulsion (F0 = 0.01, tau = 227), sheared to t = 100 (about 9 strain units). The
seed reports that the middle of such a cell locks into a plug moving at dU/2 with sheared layers
at the walls; the particle velocity profile across the gap is accumulated over the run and
compared with the linear Couette profile. Our runs show layers sliding over each other with a
profile close to linear, *not* the seed's plug, for every start and wall variant tried
(`benchmarks/plug_flow.py` and the README: random and lattice starts, particle-wall
lubrication off, coarse patches, runs to 35 strain units): an open question of this
reproduction. About 15 s here; ``smoke=True``: a few steps.
"""

from pathlib import Path

import wallsd  # noqa: F401  (first, before numpy: it sets OpenBLAS's spin time, see wallsd/__init__.py)
import numpy as np

from wallsd.experiments.couette import couette_cell, shear
from wallsd.analysis.observables import velocity_profile


def main(smoke: bool = False, out_dir: str | Path = "examples_output") -> dict:
    sc = couette_cell(25, 0.6, seed=3, duration=1.0 if smoke else 100.0, dt=0.25,
                      repulsion=(0.01, 227.0), patch_size=1.5 if smoke else 1.0,
                      far_field_refresh=0.0 if smoke else 0.25)
    res = shear(sc)
    a = res.arrays()
    H = float(sc.walls.height)
    y = a["positions"][:, :, 1].ravel()
    u = a["velocities"][:, :, 0].ravel()
    prof = velocity_profile(y, u, H, 8)
    mid = np.abs(prof.centres - H / 2) < H / 4
    print(f"phi_A = 0.6, H = {H:.3g}: middle of the gap moves at {np.nanmean(prof.mean[mid]):.3f} dU "
          f"(Couette would span {0.25:.2f}..{0.75:.2f}); {res.wall_time:.3g} s")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    try:
        from wallsd.render import plot_profile

        plot_profile(prof.centres, prof.mean, out / "04_plug_flow_profile.png", height=H, xlabel="u_x / dU",
                     reference=lambda yy: yy / H, labels="particles")
    except Exception as exc:
        print(f"(no plot: {exc})")
    return {"centres": prof.centres, "mean": prof.mean, "height": H, "eta_wall": a["eta_wall"]}


if __name__ == "__main__":
    main()
