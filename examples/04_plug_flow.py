"""Example 04: does a concentrated monolayer flow as a plug? (Brady & Bossis 1988, plug flow)

Nondimensionalization: a = 1, mu = 1, top-wall speed dU = 1 (bottom at rest), time in a/dU.

The seed reports that 25 spheres at phi_A = 0.6 between walls (L = H = 11.4 a), "all bunched
together in a single cluster", lock into a plug in the middle of the gap with sheared layers at
the walls. It gives no start, force law or run length. The plug-flow map of
`benchmarks/plug_map/` (docs/investigations.md, figure docs/plug_map.png) varied the areal
fraction (0.5 - 0.75), the confinement (H = 11.44 a and 19.6 a), the repulsion (none, F0 = 0.01
and 1 at tau = 227), the start (random, one compact cluster) and the driving (set velocity, set
force at the matching stress), three seeds each at H = 11.44 a, 20 strain units: **no point
plugs** (middle-half shear rate 0.9 - 1.05 of the Couette rate everywhere).

This example runs the seed's stated conditions as closely as they are stated: 25 spheres,
phi_A = 0.6, L = H, a compact-cluster start, lubrication with spheres and walls, the weak
repulsion (F0 = 0.01, tau = 227), 20 strain units, with a run file. It reports the plug measure
(`wallsd.analysis.plug`: the least-squares shear rate of the spheres in the middle half of the
gap over dU/H, 1 = Couette, 0 = plug; block-averaged over t >= 100) and the slips at the walls,
and plots the time-averaged velocity profile beside the Couette line and beside the seed's plug
(middle at dU/2). Full run: about 1 minute here; ``smoke=True``: a few steps on coarse walls.
"""

from pathlib import Path

import wallsd  # noqa: F401  (first, before numpy: it sets OpenBLAS's spin time, see wallsd/__init__.py)
import h5py
import numpy as np

from wallsd.analysis.observables import block_average, velocity_profile
from wallsd.experiments.couette import couette_cell, shear
from wallsd.io.hdf5 import H5Writer


def main(smoke: bool = False, out_dir: str | Path = "examples_output") -> dict:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    H = 11.44
    if smoke:
        sc = couette_cell(25, 0.6, height=H, start="cluster", seed=3, duration=3.0, dt=0.5, repulsion=(0.01, 227.0),
                          patch_size=1.5, patch_growth=1.5)
        skip = 0.0
    else:
        sc = couette_cell(25, 0.6, height=H, start="cluster", seed=3, duration=20 * H, dt=0.5,
                          repulsion=(0.01, 227.0), far_field="tabulated", far_field_refresh=0.1)
        skip = 100.0
    run_file = out / "04_plug_run.h5"
    model = wallsd.Model(sc)
    res = shear(model, writers=[H5Writer(run_file, model)])
    with h5py.File(run_file, "r") as h:
        g = h["frames"]
        t = g["time"][...]
        plug = g["plug_shear_rate"][...]
        slips = g["slip_bottom"][...], g["slip_top"][...]
        y, u = g["positions"][:, :, 1], g["velocities"][:, :, 0]
    keep = t >= skip
    stats = {}
    for name, v in (("plug_shear_rate", plug), ("slip_bottom", slips[0]), ("slip_top", slips[1])):
        v = v[keep & np.isfinite(v)]
        b = block_average(v) if len(v) >= 4 else None
        stats[name] = (float(np.mean(v)), float(b.stderr) if b is not None else float("nan"))
    prof = velocity_profile(y[keep], u[keep], H, 8)
    print(f"25 spheres, phi_A = 0.6, H = L = {H:g} a, cluster start, {len(t)} frames in {res.wall_time:.3g} s")
    print(f"middle-half shear rate / (dU/H) = {stats['plug_shear_rate'][0]:.3f} +- {stats['plug_shear_rate'][1]:.2g} "
          f"(1 Couette, 0 plug); slip bottom {stats['slip_bottom'][0]:.3f}, top {stats['slip_top'][0]:.3f} dU")
    try:
        from wallsd.render import plot_profile

        def seed_plug(yy):  # the seed's picture: sheared layers of one diameter, a plug at dU/2 between
            return np.clip(np.where(yy < 2, yy / 4, np.where(yy > H - 2, 1 - (H - yy) / 4, 0.5)), 0, 1)

        plot_profile(prof.centres, np.column_stack([prof.mean, seed_plug(prof.centres)]),
                     out / "04_plug_flow_profile.png", height=H, xlabel="u_x / dU", reference=lambda yy: yy / H,
                     labels=["particles (this run)", "the seed's plug (sketch)"])
    except Exception as exc:
        print(f"(no plot: {exc})")
    return {"run_file": run_file, "skip": skip, "plug_shear_rate": stats["plug_shear_rate"],
            "slips": (stats["slip_bottom"], stats["slip_top"]), "centres": prof.centres, "mean": prof.mean,
            "height": H}


if __name__ == "__main__":
    main()
