"""Tables of a plug-map sweep (issue 18): the map (plugness and wall slips per point, mean +-
standard error over seeds of each run's block average after the sweep's skip) and the soak
figures (steps, failures, NaN, smallest gaps, wall-clock per strain unit).

Usage: python benchmarks/plug_map/summarize.py benchmarks/plug_map/out_small
"""

import json
import sys
from pathlib import Path

import h5py
import numpy as np

from wallsd.forces import near_pairs


def main(out_dir):
    out = Path(out_dir)
    summary = json.loads((out / "summary.json").read_text())
    print("| phi_A | H / a | N | F0 | plug shear rate / (dU/H) | slip bottom / dU | slip top / dU | eta_wall | seeds ok |")
    print("|---|---|---|---|---|---|---|---|---|")
    for p in summary["points"]:
        pr = p["params"]

        def cell(q):
            v = p.get(q)
            if v is None:
                return "-"
            err = v.get("error")
            return f"{v['mean']:.3f} +- {err:.3f}" if err is not None else f"{v['mean']:.3f}"

        print(f"| {pr['cell.phi_area']} | {pr['cell.height']} | {pr['cell.n']} | {pr['interparticle.F0']} | "
              f"{cell('plug_shear_rate')} | {cell('slip_bottom')} | {cell('slip_top')} | {cell('eta_wall')} | "
              f"{len(p['seeds'])} of {len(p['members'])} |")
    # the soak
    steps = nan = 0
    rejected, recorded = 0, 0
    steps_06 = 0
    gmin_pair, gmin_wall = np.inf, np.inf
    per_strain = []
    records = {r["name"]: r for r in summary.get("members", [])} if isinstance(summary.get("members"), list) else {}
    for f in sorted((out / "members").glob("*.h5")):
        with h5py.File(f, "r", locking=False) as h:
            sc = json.loads(h.attrs["scene"])
            if "run_stats" in h.attrs:  # run files from 2026-12-18 on
                st = json.loads(h.attrs["run_stats"])
                rejected += st.get("rejected_error", 0) + st.get("rejected_overlap", 0)
                recorded += 1
            g = h["frames"]
            n_steps = int(g["step"][-1]) if len(g["step"]) else 0
            steps += n_steps
            phi = float(f.name.split("phi_area=")[1].split("_")[0])
            if phi >= 0.6:
                steps_06 += n_steps
            for k in g:
                if g[k].dtype.kind == "f" and k not in ("slip_bottom", "slip_top", "plug_shear_rate", "eta_wall",
                                                        "eta_stresslet") and not np.all(np.isfinite(g[k][...])):
                    nan += 1
            x = g["positions"][...]
            a = np.array(sc["spheres"]["radii"], float)
            H, L = float(sc["walls"]["height"]), float(sc["walls"]["period"])
            for xt in x[:: max(1, len(x) // 400)]:
                *_, xi = near_pairs(xt, a, 0.5, L)
                if len(xi):
                    gmin_pair = min(gmin_pair, float(xi.min()))
                gmin_wall = min(gmin_wall, float(np.min(np.minimum(xt[:, 1] - a, H - xt[:, 1] - a) / a)))
        r = records.get(f.stem)
        if r is not None and r.get("wall_time") and r.get("time"):
            per_strain.append(r["wall_time"] / (float(r["time"]) / H))  # strain = t dU / H, dU = 1
    fails = [p for p in summary["points"] if p["failed"]]
    failed = sum(len(p["failed"]) for p in fails)
    print()
    print(f"soak: {steps} steps in all, {steps_06} at phi_A >= 0.6 (tau = 227); failed members {failed}; "
          f"datasets with NaN {nan}; smallest scaled gap sphere-sphere {gmin_pair:.3g}, sphere-wall {gmin_wall:.3g} "
          f"(every frame, or 400 per run); rejected steps {rejected if recorded else 'not recorded'}"
          f"{f' ({recorded} runs with counters)' if recorded else ''}" + (f"; wall-clock per strain unit {np.median(per_strain):.3g} s (median)"
                                              if per_strain else ""))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "benchmarks/plug_map/out_small")
