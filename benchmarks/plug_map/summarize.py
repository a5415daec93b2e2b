"""Tables and figure of the plug-map sweeps (issue 18).

* the map: per point (phi_A, H/a, N, repulsion, start, driving) the plug shear rate (middle-half
  shear rate over dU/H: 1 = Couette, 0 = plug) and the wall slips, mean +- standard error over
  the seeds of each run's block average after the sweep's skip (`wallsd sweep`'s summary.json);
* the soak: steps (all; at phi_A >= 0.6 with the repulsion at tau = 227), failed members, datasets
  with NaN, rejected steps (the run files' integrator counters), the smallest sphere-sphere and
  sphere-wall gaps (every frame, or 400 per run), wall-clock per strain unit (median; strain
  from the stored wall velocities, so set-force runs count their own strain);
* ``--figure PATH``: plugness against phi_A, one panel per H/a, one line per repulsion, start and
  driving;
* ``--force-toml PATH``: the set-force sweep at the stress of each matching set-velocity point
  (H/a = 11.44, F0 = 1, phi_A 0.5 / 0.6 / 0.7 / 0.75; shear_stress = mean wall stress = eta_wall dU/H with dU = 1).

Usage::

    python benchmarks/plug_map/summarize.py benchmarks/plug_map/out_h11 benchmarks/plug_map/out_h19 \
        [--figure docs/plug_map.png] [--force-toml benchmarks/plug_map/map_force.toml]
"""

import argparse
import json
from pathlib import Path

import h5py
import numpy as np

from wallsd.forces import near_pairs

PLUG = ("plug_shear_rate", "slip_bottom", "slip_top", "eta_wall")


def labels(params: dict) -> dict:
    """The point's physical labels from its sweep parameters (the sweep files' own keys)."""
    rep = params.get("cell.repulsion", None)
    if rep is None and "interparticle.F0" in params:
        rep = [params["interparticle.F0"], 227.0]
    if rep is None or rep == "none":
        rep_label, tau = "none", None
    else:
        rep_label, tau = f"F0 = {float(rep[0]):g}", float(rep[1])
    stress = params.get("cell.shear_stress")
    return {"phi": float(params["cell.phi_area"]), "H": float(params["cell.height"]), "N": int(params["cell.n"]),
            "repulsion": rep_label, "tau": tau, "start": params.get("cell.start", "random"),
            "driving": "set force" if stress is not None else "set velocity", "stress": stress}


def points(dirs):
    out = []
    for d in dirs:
        s = json.loads((Path(d) / "summary.json").read_text())
        for p in s["points"]:
            out.append({**labels(p["params"]), "dir": str(d), **{k: p.get(k) for k in PLUG},
                        "seeds": len(p["seeds"]), "members": len(p["members"]), "failed": len(p["failed"])})
    return out


def fmt(v):
    if v is None:
        return "-"
    err = v.get("error")
    return f"{v['mean']:.3f} +- {err:.3f}" if err is not None else f"{v['mean']:.3f}"


def table(pts):
    print("| phi_A | H / a | N | repulsion | start | driving | plug shear rate / (dU/H) | slip bottom / dU | "
          "slip top / dU | eta_wall | seeds ok |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for p in sorted(pts, key=lambda p: (p["H"], p["driving"], p["repulsion"], p["start"], p["phi"])):
        print(f"| {p['phi']:g} | {p['H']:g} | {p['N']} | {p['repulsion']} | {p['start']} | {p['driving']} | "
              f"{fmt(p['plug_shear_rate'])} | {fmt(p['slip_bottom'])} | {fmt(p['slip_top'])} | "
              f"{fmt(p['eta_wall'])} | {p['seeds']} of {p['members']} |")


def soak(dirs):
    steps = steps_06 = nan = rejected = with_counters = runs = 0
    gmin_pair, gmin_wall = np.inf, np.inf
    per_strain = []
    failed = 0
    for d in dirs:
        d = Path(d)
        s = json.loads((d / "summary.json").read_text())
        failed += sum(len(p["failed"]) for p in s["points"])
        wall_time = {m["name"]: m.get("wall_time") for m in s.get("members", [])}
        params = {m["name"]: m["params"] for m in s.get("members", [])}
        for f in sorted((d / "members").glob("*.h5")):
            if f.stem not in params:
                continue
            lab = labels(params[f.stem])
            runs += 1
            with h5py.File(f, "r", locking=False) as h:
                sc = json.loads(h.attrs["scene"])
                g = h["frames"]
                n_steps = int(g["step"][-1]) if len(g["step"]) else 0
                steps += n_steps
                if lab["phi"] >= 0.6 and lab["tau"] == 227.0:
                    steps_06 += n_steps
                if "run_stats" in h.attrs:
                    st = json.loads(h.attrs["run_stats"])
                    rejected += st.get("rejected_error", 0) + st.get("rejected_overlap", 0)
                    with_counters += 1
                for k in g:
                    if g[k].dtype.kind != "f" or k in PLUG or k in ("eta_stresslet", "N1", "N2", "shear_rate"):
                        continue  # ratios and fits may be NaN by definition (empty layer, dU = 0)
                    if not np.all(np.isfinite(g[k][...])):
                        nan += 1
                a = np.array(sc["spheres"]["radii"], float)
                H, L = float(sc["walls"]["height"]), float(sc["walls"]["period"])
                x = g["positions"][...]
                for xt in x[:: max(1, len(x) // 400)]:
                    *_, xi = near_pairs(xt, a, 0.5, L)
                    if len(xi):
                        gmin_pair = min(gmin_pair, float(xi.min()))
                    gmin_wall = min(gmin_wall, float(np.min(np.minimum(xt[:, 1] - a, H - xt[:, 1] - a) / a)))
                t = g["time"][...]
                wv = g["wall_velocities"][...]
                du = wv[:, 1, 0] - wv[:, 0, 0]
                strain = float(np.sum(0.5 * (du[1:] + du[:-1]) * np.diff(t))) / H
            wt = wall_time.get(f.stem)
            if wt and strain > 0:
                per_strain.append(wt / strain)
    print(f"soak ({runs} runs): {steps} steps in all, {steps_06} at phi_A >= 0.6 with tau = 227; failed members "
          f"{failed}; datasets with NaN {nan}; rejected steps {rejected} ({with_counters} runs with counters); "
          f"smallest scaled gap sphere-sphere {gmin_pair:.3g}, sphere-wall {gmin_wall:.3g}; wall-clock per strain "
          f"unit {np.median(per_strain):.3g} s (median; {min(per_strain):.3g} - {max(per_strain):.3g})")


def figure(pts, path):
    from wallsd.render.plots import new_figure

    Hs = sorted({p["H"] for p in pts})
    fig = new_figure((5.0 * len(Hs), 4.0))
    axes = fig.subplots(1, len(Hs), sharey=True, squeeze=False)[0]
    styles = {"none": "o", "F0 = 0.01": "s", "F0 = 1": "^"}
    for ax, H in zip(axes, Hs):
        groups = sorted({(p["repulsion"], p["start"], p["driving"]) for p in pts if p["H"] == H})
        for k, grp in enumerate(groups):
            sel = sorted((p for p in pts if p["H"] == H and (p["repulsion"], p["start"], p["driving"]) == grp
                          and p["plug_shear_rate"]), key=lambda p: p["phi"])
            if not sel:
                continue
            phi = np.array([p["phi"] for p in sel]) + 0.004 * (k - len(groups) / 2)
            m = np.array([p["plug_shear_rate"]["mean"] for p in sel])
            e = np.array([p["plug_shear_rate"].get("error") or 0.0 for p in sel])
            ls = "-" if grp[1] == "random" else "--"
            ax.errorbar(phi, m, yerr=e, marker=styles.get(grp[0], "x"), ls=ls if grp[2] == "set velocity" else ":",
                        capsize=2, label=f"{grp[0]}, {grp[1]}, {grp[2]}")
        ax.axhline(1.0, color="0.6", lw=0.8)
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_ylim(-0.1, 1.25)
        ax.set_xlabel("areal fraction phi_A")
        ax.set_title(f"H / a = {H:g}")
        ax.legend(fontsize=7, loc="lower left")
    axes[0].set_ylabel("middle-half shear rate / (dU/H)   (1 Couette, 0 plug)")
    fig.savefig(path, dpi=120)
    print(f"figure: {path}")


def force_toml(pts, path):
    """The set-force sweep at the wall stress of each set-velocity point with H = 11.44, F0 = 1,
    phi_A in {0.5, 0.6, 0.7} (both starts) and 0.75 (random; the cluster start is the same there)."""
    lines = ["# Set force at the stress of the matching set-velocity run (issue 18): shear_stress = the",
             "# seed-averaged wall shear stress eta_wall dU / H of the point in out_h11 (dU = 1). Written by",
             "# python benchmarks/plug_map/summarize.py benchmarks/plug_map/out_h11 --force-toml <this file>",
             "# Run: wallsd sweep benchmarks/plug_map/map_force.toml",
             'name = "plug map, set force, H=11.44"', 'output_dir = "out_force"', "seeds = [1, 2, 3]",
             'set = ["numerics.far_field_refresh=0.1"]', "", "[cell]", "n = 25", "phi_area = 0.6",
             'far_field = "tabulated"', "dt = 0.5", "", "[execution]", "processes = 2", "skip = 100.0", ""]
    for p in sorted(pts, key=lambda p: (p["start"], p["phi"])):
        if not (p["H"] == 11.44 and p["repulsion"] == "F0 = 1" and p["driving"] == "set velocity"
                and p["phi"] in (0.5, 0.6, 0.7, 0.75) and p["eta_wall"]):
            continue
        if p["phi"] >= 0.75 and p["start"] == "cluster":
            continue  # at phi_A >= 0.75 the cluster start is the random start (same runs)
        stress = p["eta_wall"]["mean"] / p["H"]
        lines += ["[[points]]", f'"cell.n" = {p["N"]}', f'"cell.phi_area" = {p["phi"]}', f'"cell.height" = {p["H"]}',
                  f'"cell.start" = "{p["start"]}"', '"cell.repulsion" = [1.0, 227.0]',
                  f'"cell.shear_stress" = {stress:.6g}', '"run.duration" = 228.8', ""]
    Path(path).write_text("\n".join(lines))
    print(f"set-force sweep: {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+", help="sweep output folders (with summary.json)")
    ap.add_argument("--figure", help="write the phase-map figure here")
    ap.add_argument("--force-toml", help="write the set-force sweep file here")
    ap.add_argument("--no-soak", action="store_true", help="skip the soak figures (they read every run file)")
    args = ap.parse_args()
    pts = points(args.dirs)
    table(pts)
    print()
    if not args.no_soak:
        soak(args.dirs)
    if args.figure:
        figure(pts, args.figure)
    if args.force_toml:
        force_toml(pts, args.force_toml)


if __name__ == "__main__":
    main()
