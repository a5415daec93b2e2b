"""Tables and figure of the plug-map sweeps (issue 18).

* the map: per point (phi_A, H/a, N, repulsion, start, driving) the plug shear rate (middle-half
  shear rate over dU/H: 1 = Couette, 0 = plug) and the wall slips, mean +- standard error over
  the seeds of each run's block average after the sweep's skip (`wallsd sweep`'s summary.json);
* the soak: steps (all; at phi_A >= 0.6 with the repulsion at tau = 227; cluster starts at
  phi_A >= 0.75 are left out, they repeat the random runs), failed members, datasets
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

from wallsd.analysis.protocols import strain_history
from wallsd.forces import near_pairs
from wallsd.geometry import SlitCell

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
    """The map's points, each gathered over every sweep folder that ran it (e.g. seeds 1-3 in one
    sweep and 4-6 in another; a seed run in two folders counts once, from the first folder
    given): per quantity the mean over the seeds of each run's block average
    and its standard error over the seeds (one seed: that run's block-average error). Cluster
    starts at phi_A >= 0.75 are left out: there the cluster is the whole cell, the random start."""
    groups = {}
    for d in dirs:
        s = json.loads((Path(d) / "summary.json").read_text())
        for m in s.get("members", []):
            lab = labels(m["params"])
            if lab["start"] == "cluster" and lab["phi"] >= 0.75:
                continue
            key = (lab["phi"], lab["H"], lab["N"], lab["repulsion"], lab["start"], lab["driving"])
            g = groups.setdefault(key, {**lab, "dirs": set(), "runs": [], "members": 0, "seen": set()})
            if m["seed"] in g["seen"]:
                continue  # the same run in an earlier folder (e.g. plug_map_small and map_h11): counted once
            g["seen"].add(m["seed"])
            g["dirs"].add(str(d))
            g["members"] += 1
            if m.get("status") != "failed" and m.get("stats"):
                g["runs"].append(m["stats"])
    out = []
    for g in groups.values():
        for q in PLUG:
            vals = [r[q]["mean"] for r in g["runs"] if q in r and np.isfinite(r[q]["mean"])]
            if not vals:
                g[q] = None
            elif len(vals) == 1:
                g[q] = {"mean": vals[0], "error": next(r[q]["stderr"] for r in g["runs"] if q in r)}
            else:
                g[q] = {"mean": float(np.mean(vals)), "error": float(np.std(vals, ddof=1) / np.sqrt(len(vals)))}
        g["seeds"] = len(g["runs"])
        g["per_seed"] = [r["plug_shear_rate"]["mean"] for r in g["runs"] if "plug_shear_rate" in r]
        out.append(g)
    return out


def fmt(v):
    if v is None:
        return "-"
    err = v.get("error")
    return f"{v['mean']:.3f} +- {err:.3f}" if err is not None else f"{v['mean']:.3f}"


def table(pts, per_seed=False):
    print("| phi_A | H / a | N | repulsion | start | driving | plug shear rate / (dU/H) | slip bottom / dU | "
          "slip top / dU | eta_wall | seeds ok |" + (" per seed |" if per_seed else ""))
    print("|---|---|---|---|---|---|---|---|---|---|---|" + ("---|" if per_seed else ""))
    for p in sorted(pts, key=lambda p: (p["H"], p["driving"], p["repulsion"], p["start"], p["phi"])):
        print(f"| {p['phi']:g} | {p['H']:g} | {p['N']} | {p['repulsion']} | {p['start']} | {p['driving']} | "
              f"{fmt(p['plug_shear_rate'])} | {fmt(p['slip_bottom'])} | {fmt(p['slip_top'])} | "
              f"{fmt(p['eta_wall'])} | {p['seeds']} of {p['members']} |"
              + (f" {' '.join(f'{v:.2f}' for v in p['per_seed'])} |" if per_seed else ""))


class _Soak:
    """Counters of one group of runs."""

    def __init__(self, name):
        self.name = name
        self.runs = self.steps = self.failed = self.nan = self.rejected = self.counted = 0
        self.gap_pair = self.gap_wall = np.inf
        self.per_strain = []
        self.t_fail = []

    def line(self):
        if not self.runs:
            return f"{self.name}: no runs"
        ps = np.array(self.per_strain) if self.per_strain else np.array([np.nan])
        fail = f" (ended at t = {min(self.t_fail):.3g} - {max(self.t_fail):.3g})" if self.t_fail else ""
        return (f"{self.name}: {self.runs} runs, {self.steps} steps, failed {self.failed}{fail}, datasets with NaN "
                f"{self.nan}, rejected steps {self.rejected} ({self.counted} runs with counters), smallest scaled "
                f"gap sphere-sphere {self.gap_pair:.3g}, sphere-wall {self.gap_wall:.3g}, wall-clock per strain "
                f"unit {np.median(ps):.3g} s (median; {ps.min():.3g} - {ps.max():.3g})")


def soak(dirs):
    """Soak figures for the runs with the repulsion at tau = 227 and phi_A >= 0.6 (the issue's soak),
    for all runs with a repulsion, and for the runs without one."""
    groups = {"soak (phi_A >= 0.6, tau = 227)": _Soak("soak (phi_A >= 0.6, tau = 227)"),
              "repulsion": _Soak("all runs with a repulsion"), "none": _Soak("runs without repulsion")}
    seen = set()
    for d in dirs:
        d = Path(d)
        s = json.loads((d / "summary.json").read_text())
        members = {m["name"]: m for m in s.get("members", [])}
        for f in sorted((d / "members").glob("*.h5")):
            m = members.get(f.stem)
            if m is None:
                continue
            lab = labels(m["params"])
            if lab["start"] == "cluster" and lab["phi"] >= 0.75:
                continue  # the same start (and run) as the random one: not an independent trajectory
            ident = (lab["phi"], lab["H"], lab["repulsion"], lab["start"], lab["driving"], m["seed"])
            if ident in seen:
                continue  # the same run in an earlier folder
            seen.add(ident)
            mine = [groups["none"]] if lab["tau"] is None else [groups["repulsion"]]
            if lab["tau"] == 227.0 and lab["phi"] >= 0.6:
                mine.append(groups["soak (phi_A >= 0.6, tau = 227)"])
            with h5py.File(f, "r", locking=False) as h:
                sc = json.loads(h.attrs["scene"])
                g = h["frames"]
                n_steps = int(g["step"][-1]) if len(g["step"]) else 0
                st = json.loads(h.attrs["run_stats"]) if "run_stats" in h.attrs else None
                nan = 0
                for k in g:
                    if g[k].dtype.kind != "f" or k in PLUG or k in ("eta_stresslet", "N1", "N2", "shear_rate"):
                        continue  # ratios and fits may be NaN by definition (empty layer, dU = 0)
                    nan += not np.all(np.isfinite(g[k][...]))
                a = np.array(sc["spheres"]["radii"], float)
                H, L = float(sc["walls"]["height"]), float(sc["walls"]["period"])
                x = g["positions"][...]
                cell = SlitCell(H, L)
                gp = gw = np.inf
                for xt in x[:: max(1, len(x) // 400)]:
                    *_, xi = near_pairs(xt, a, 0.5, L)
                    if len(xi):
                        gp = min(gp, float(xi.min()))
                    gw = min(gw, float(np.min(cell.wall_gaps(xt, a) / a[:, None])))
                t = g["time"][...]
                wv = g["wall_velocities"][...]
                strain = float(strain_history(t, wv[:, 1, 0] - wv[:, 0, 0], H)[-1])
            for grp in mine:
                grp.runs += 1
                grp.steps += n_steps
                grp.nan += nan
                if m.get("status") == "failed":
                    grp.failed += 1
                    grp.t_fail.append(float(t[-1]))
                if st is not None:
                    grp.rejected += st.get("rejected_error", 0) + st.get("rejected_overlap", 0)
                    grp.counted += 1
                grp.gap_pair, grp.gap_wall = min(grp.gap_pair, gp), min(grp.gap_wall, gw)
                if m.get("wall_time") and strain > 0 and m.get("status") != "failed":
                    grp.per_strain.append(m["wall_time"] / strain)
    for grp in groups.values():
        print(grp.line())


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
            line = ax.errorbar(phi, m, yerr=e, marker=styles.get(grp[0], "x"),
                               ls=ls if grp[2] == "set velocity" else ":", capsize=2,
                               label=f"{grp[0]}, {grp[1]}, {grp[2]}")
            for x0, p in zip(phi, sel):  # each seed's own mean, small and faint
                ax.plot([x0] * len(p["per_seed"]), p["per_seed"], ".", ms=3, alpha=0.5,
                        color=line.lines[0].get_color())
        if any(p["repulsion"] == "none" and p["H"] == H and p["seeds"] == 0 for p in pts):
            ax.text(0.98, 0.55, "no repulsion: every run stops early\n(a pair gap reaches the floor 1e-10 a)",
                    transform=ax.transAxes, ha="right", fontsize=7)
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
    ap.add_argument("--per-seed", action="store_true", help="add each seed's plug shear rate to the table")
    args = ap.parse_args()
    pts = points(args.dirs)
    table(pts, args.per_seed)
    print()
    if not args.no_soak:
        soak(args.dirs)
    if args.figure:
        figure(pts, args.figure)
    if args.force_toml:
        force_toml(pts, args.force_toml)


if __name__ == "__main__":
    main()
