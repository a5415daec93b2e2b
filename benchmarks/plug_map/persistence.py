"""Do the plugs of the map persist? (issue 18)

Continues plugged runs of `map_h11.toml` / `map_onset_075.toml` (phi_A = 0.75, H/a = 11.44,
F0 = 1 at tau = 227, set velocity) from their last stored configuration for more strain units,
with the same scene, and prints the plug measures in windows of 10 strain units (mean of the
per-frame values) for the original run and its continuation.

Usage: python benchmarks/plug_map/persistence.py [EXTRA_STRAIN]   (default 40; ~5 min per run here)
"""

import sys
import time
from dataclasses import replace
from pathlib import Path

import wallsd  # noqa: F401
import numpy as np

from wallsd.analysis.plug import plug_observables
from wallsd.experiments.couette import shear
from wallsd.io.runfile import read_run, scene_of_run

HERE = Path(__file__).resolve().parent
RUNS = [HERE / "out_h11/members/n=31_phi_area=0.75_height=11.44_start=random_repulsion=1.0,227.0_duration=228.8_seed=2.h5",
        HERE / "out_onset_075/members/n=31_phi_area=0.75_height=11.44_start=random_repulsion=1.0,227.0_duration=228.8_seed=4.h5"]


def windows(t, series, H, t0=0.0, width=10.0):
    s = (t - t0) / H
    out = []
    for k in range(int(np.floor(s.max() / width + 1e-9))):
        sel = (s >= k * width) & (s < (k + 1) * width)
        out.append(float(np.nanmean(series[sel])))
    return out


def main(extra=40.0):
    for f in RUNS:
        if not f.exists():
            print(f"{f.name}: not there (run the map's sweeps first)")
            continue
        run = read_run(f)
        sc = scene_of_run(run)
        t, plug, x_last = run.time, run.observables["plug_shear_rate"], run.positions[-1]
        H = float(sc.walls.height)
        print(f"{f.name}")
        print(f"  strain 0-20, windows of 10: plug shear rate {['%.3f' % v for v in windows(t, plug, H)]}")
        sc2 = sc.with_positions(x_last)
        sc2 = sc2.replace(run=replace(sc2.run, duration=extra * H, steps=10**9, output="persistence.h5"))
        t0 = time.perf_counter()
        res = shear(sc2)
        a = res.arrays()
        vals = [plug_observables(xt, ut, run.radii, H, 0.0, w)["plug_shear_rate"]  # bottom wall at rest
                for xt, ut, w in zip(a["positions"], a["velocities"], a["wall_velocity"])]
        print(f"  continued {extra:g} strain units ({time.perf_counter() - t0:.0f} s): windows of 10: "
              f"{['%.3f' % v for v in windows(a['time'], np.array(vals), H)]}")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 40.0)
