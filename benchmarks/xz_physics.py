"""Sheared 3D suspensions between the walls (issue 28, the physics must-show): phi = 0.3 in the
cell periodic in x and z at H / a = 6, 10, 20, three seeds each, on the fast route.

    PYTHONPATH=. .venv/bin/python benchmarks/xz_physics.py run [--out DIR] [--jobs 2] [--strain 50]
    PYTHONPATH=. .venv/bin/python benchmarks/xz_physics.py summary [--out DIR] [--skip 10] [--figure PNG] [--docs]

``run`` writes one scene per member (H, seed) into DIR and runs ``wallsd run`` on each (``--jobs``
at a time, one thread each; a member whose file exists is resumed, a finished one is skipped), so
an interrupted study continues where it stopped. ``summary`` reads the run files and prints one
table: per H the relative viscosity by the wall-force route (``eta_wall``: the top wall's shear
stress over mu U / H) and by the stresslet route (``eta_stresslet``: 1 + the particle shear stress
from the stresslets per cell volume), N1 and N2 of the particle stress and the particles' normal
stress on the walls (``wall_normal_stress``, per wall area Lx Lz), each over mu gammadot, with
gammadot = U / H the wall shear rate; block averages (Flyvbjerg & Petersen) over the frames after
``--skip`` strain units per run, then the mean over seeds +- the standard error over seeds; and
the layering: the peaks of the volume-fraction profile next to each wall. ``--figure``: eta_r
against a / H and the concentration profiles. ``--docs``: the table, dated, into docs/physics.md
between its ``<!-- xz_physics -->`` markers and the figure to docs/xz_physics.png.

The scenes (`wallsd.experiments.suspensions.suspension_scene`): random starts (min gap 0.01 a),
requested periods Lx = Lz = 12 a at H = 6 and 10 a, 8.5 a at H = 20 a (about 60, 100 and 100 spheres;
scaled to reach phi exactly; ``--heights 40``: 6 a at H = 40 a, about 100 spheres, a narrow cell
for the approach to the bulk at the same cost), the top wall at unit speed,
pair and sphere-wall lubrication (cutoff 2), ``[walls] far_field = "tabulated"`` (the continuous
walls), the default numerics preset (multiple time stepping, far-field refresh 0.1 a), Heun with
error control (largest step 0.02 H: a strain of 0.02), and the short-range repulsion of Sierou &
Brady (J. Fluid Mech. 448, 2001; J. Rheol. 46, 2002): F = F0 tau exp(-tau h) / (1 - exp(-tau h)),
tau = 1000, at the dimensionless shear rate 6 pi mu a^2 gammadot / F0 = 1000, between the spheres
and between each sphere and each wall.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
from _docs import commit, write_between
from _members import block_stats, launch, member_command, over_seeds, run_parser, scene_file

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

PHI = 0.3
HEIGHTS = (6.0, 10.0, 20.0)
SEEDS = (1, 2, 3)
PERIODS = {6.0: 12.0, 10.0: 12.0, 20.0: 8.5, 40.0: 6.0}  # requested Lx = Lz: about 60, 100, 100, 100 spheres
TAU = 1000.0
SHEAR_NUMBER = 1000.0  # 6 pi mu a^2 gammadot / F0


def name(H, seed) -> str:
    return f"H{H:g}_seed{seed}"


def scene_dict(H, seed, strain):
    from wallsd.experiments.suspensions import suspension_scene

    d = suspension_scene(PHI, H, (PERIODS[H], PERIODS[H]), seed=seed).to_dict()
    gammadot = 1.0 / H
    d["name"] = f"phi={PHI} H={H:g} seed={seed} (benchmarks/xz_physics.py)"
    d["walls"]["far_field"] = "tabulated"
    d["interparticle"] = {"kind": "repulsion", "F0": 6 * math.pi * gammadot / SHEAR_NUMBER, "tau": TAU, "walls": True}
    d["lubrication"] = {"cutoff": 2.0}
    d["numerics"] = {"preset": "default"}
    d["run"] = {"dt": 0.02 * H, "integrator": "rk2", "duration": strain * H, "output_every": 10,
                "output": f"{name(H, seed)}.h5"}
    return d


def run(args):
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cmds = []
    for H in sorted(args.heights, reverse=True):  # the tallest cells first: they take longest
        for seed in SEEDS:
            toml = out / f"{name(H, seed)}.toml"
            scene_file(toml, lambda: scene_dict(H, seed, args.strain), args.strain * H)
            c = member_command(toml, toml.with_suffix(".h5"), args.strain * H)
            if c is not None:
                cmds.append(c)
    prebuild(out, args.heights)
    launch(cmds, args.jobs)


def _cell_of(toml):
    import tomllib

    d = tomllib.loads(Path(toml).read_text())
    Lx, Lz = d["walls"]["period"]
    return float(d["walls"]["height"]), float(Lx), float(Lz), np.asarray(d["spheres"]["positions"]), \
        np.asarray(d["spheres"]["radii"])


def prebuild(out, heights=HEIGHTS):
    """Build (or load) each cell's tables once, here, before the members start (all seeds of one H
    share the cell: the count, hence the periods' scale, follows from phi alone)."""
    from wallsd.walls.slitfast import Grids, cached_far_field

    done = set()
    for toml in sorted(out.glob("H*_seed*.toml")):
        H, Lx, Lz, _, rad = _cell_of(toml)
        if H not in heights:
            continue
        if (H, Lx, Lz) not in done:
            t0 = time.perf_counter()
            _, loaded = cached_far_field(H, Lx, Lz, np.unique(rad), Grids())
            print(f"tables H = {H:g}, L = {Lx:.4g}: {'loaded' if loaded else 'built'} in {time.perf_counter() - t0:.0f} s",
                  flush=True)
            done.add((H, Lx, Lz))


def accuracy(args):
    """The fast route's interpolation error in each study cell (the first seed's start): the largest
    |table - direct evaluation| of 40 random 11 x 11 blocks, in units of 1 / (6 pi) (benchmarks/xz_fast.py)."""
    from xz_fast import interpolation_error

    from wallsd.walls.slitfast import Grids, cached_far_field, table_shape

    print("| H / a | Lx = Lz | V heights | interpolation error / (1 / 6 pi) |")
    print("|---|---|---|---|")
    for H in HEIGHTS:
        H_, Lx, Lz, pos, rad = _cell_of(Path(args.out) / f"{name(H, SEEDS[0])}.toml")
        f, _ = cached_far_field(H_, Lx, Lz, np.unique(rad), Grids())
        nv = table_shape(H_, Lx, Lz, rad, Grids())[4]
        print(f"| {H:g} | {Lx:.3f} | {nv} | {interpolation_error(f, pos, rad, pairs=40):.2g} |", flush=True)


def member_stats(path, skip_strain, bins):
    """One run's block averages after ``skip_strain`` and its time-averaged volume-fraction profile;
    without them when fewer than 4 frames lie beyond the skip."""
    from wallsd.analysis.profiles import concentration_profile
    from wallsd.io.runfile import read_run

    r = read_run(path)
    H = r.height
    keep = r.time >= skip_strain * H
    obs = r.observables
    out = {"N": r.n_spheres, "H": H, "Lx": r.periods[0], "Lz": r.periods[1], "strain": float(r.time[-1] / H),
           "frames": int(keep.sum())}
    if keep.sum() < 4:  # not yet beyond the skip: left out of the averages (listed below the table)
        return out
    out.update(block_stats(obs, keep, ("eta_wall", "eta_stresslet", "N1", "N2", "wall_normal_stress")))
    prof = concentration_profile(r.positions[keep][:, :, 1], r.radii, H, bins, cell=r.cell)
    out["profile"] = np.asarray(prof.volume_fraction).tolist()
    out["centres"] = np.asarray(prof.centres).tolist()
    return out


def summary(args):

    from wallsd.analysis.profiles import layer_peaks

    out = Path(args.out)
    rows, short = {}, []
    for H in PERIODS:  # every height with run files (40: the narrow approach to the bulk)
        for seed in SEEDS:
            h5 = out / f"{name(H, seed)}.h5"
            if h5.exists():
                m = member_stats(h5, args.skip, int(round(H / 0.25)))
                if "eta_wall" in m:
                    rows.setdefault(H, []).append(m)
                else:
                    short.append(f"{h5.stem} (strain {m['strain']:.3g})")
    lines = ["| H / a | seeds | N | Lx = Lz | strain | eta_r (wall) | eta_r (stresslet) | N1 | N2 | wall normal | "
             "bottom layers y/a (phi) | top layers (H - y)/a (phi) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    result = {}
    for H, ms in rows.items():
        prof = np.mean([m["profile"] for m in ms], axis=0)
        centres = np.array(ms[0]["centres"])
        pk = layer_peaks(centres, prof, H)
        bottom = ", ".join(f"{y:.2f} ({h:.2f})" for y, h in pk.bottom[:3])
        top = ", ".join(f"{H - y:.2f} ({h:.2f})" for y, h in pk.top[:3])
        vals = {k: over_seeds(ms, k) for k in ("eta_wall", "eta_stresslet", "N1", "N2", "wall_normal_stress")}
        result[H] = {"vals": vals, "profile": prof.tolist(), "centres": centres.tolist(), "n_seeds": len(ms)}
        cells = " | ".join(f"{m:.3f} +- {s:.3f}" for m, s in vals.values())
        lines.append(f"| {H:g} | {len(ms)} | {ms[0]['N']} | {ms[0]['Lx']:.2f} | {min(m['strain'] for m in ms):.0f} | "
                     f"{cells} | {bottom} | {top} |")
    if args.bulk:
        from box_shear import member_stats as box_member

        bskip = args.skip if args.bulk_skip is None else args.bulk_skip
        bm = [m for m in (box_member(h5, bskip) for h5 in sorted(Path(args.bulk).glob(f"phi{PHI:g}_n*_seed*.h5")))
              if "eta_stresslet" in m]
        if bm:
            vals = {k: over_seeds(bm, k) for k in ("eta_stresslet", "N1", "N2")}
            result["bulk"] = {"vals": {"eta_wall": vals["eta_stresslet"], **vals}, "n_seeds": len(bm)}
            cells = " | ".join(f"{m:.3f} +- {s:.3f}" for m, s in (vals["eta_stresslet"], vals["eta_stresslet"],
                                                                  vals["N1"], vals["N2"]))
            lines.append(f"| bulk (box) | {len(bm)} | {bm[0]['N']} | {bm[0]['L']:.2f} (cube) | "
                         f"{min(m['strain'] for m in bm):.0f} | {cells} | | | |")
    head = (f"Measured {time.strftime('%Y-%m-%d')} (commit {commit()}; `benchmarks/xz_physics.py summary --skip "
            f"{args.skip:g}`): phi = {PHI}, block averages after {args.skip:g} strain units, mean over seeds +- the "
            "standard error over seeds; N1, N2 (particle stress) and the wall-normal stress (the particles' push "
            "on the walls per area Lx Lz, positive apart) over mu gammadot, gammadot = U / H; layers: the peaks "
            "of the time-averaged local volume fraction (bins of a / 4) next to each wall, position (height)."
            + (" The bulk row: the periodic box at the same phi and repulsion without walls "
               f"(`benchmarks/box_shear.py`, stresslet route, gammadot = 1; averaged after strain {bskip:g})."
               if "bulk" in result else ""))
    table = "\n".join(lines)
    if short:
        table += "\n\nNot yet beyond the skip (left out): " + ", ".join(short)
    print(f"\n## Sheared 3D suspensions in the cell periodic in x and z\n\n{head}\n\n{table}")
    if args.docs:
        write_between("docs/physics.md", "xz_physics", f"{head}\n\n{table}")
        args.figure = args.figure or str(ROOT / "docs" / "xz_physics.png")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1))
    if args.figure:
        figure(result, args.figure)


def figure(result, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    Hs = sorted(H for H in result if H != "bulk")
    for key, lab, mk in (("eta_wall", "wall force", "o"), ("eta_stresslet", "stresslets", "s")):
        m = [result[H]["vals"][key][0] for H in Hs]
        e = [result[H]["vals"][key][1] for H in Hs]
        ax.errorbar([1 / H for H in Hs], m, yerr=e, marker=mk, capsize=3, label=lab)
    if "bulk" in result:
        m, e = result["bulk"]["vals"]["eta_stresslet"]
        ax.errorbar([0.0], [m], yerr=[e], marker="D", color="k", capsize=3, label="bulk (periodic box)")
    ax.set_xlabel("a / H")
    ax.set_ylabel("relative viscosity eta_r")
    ax.set_xlim(-0.01, None)
    ax.legend()
    ax.set_title(f"phi = {PHI}, cell periodic in x and z")
    for H in Hs:
        c = result[H]["centres"]
        bx.plot([y / H for y in c], result[H]["profile"], label=f"H = {H:g} a")
    bx.axhline(PHI, color="k", lw=0.5)
    bx.set_xlabel("y / H")
    bx.set_ylabel("local volume fraction")
    bx.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    r = run_parser(sub, "xz_physics_runs")
    r.add_argument("--heights", type=float, nargs="+", default=list(HEIGHTS), choices=tuple(PERIODS))
    s = sub.add_parser("summary")
    s.add_argument("--out", default="xz_physics_runs")
    s.add_argument("--skip", type=float, default=10.0)
    s.add_argument("--figure", default=None)
    s.add_argument("--json", default=None)
    s.add_argument("--docs", action="store_true")
    s.add_argument("--bulk", default=None, help="box_shear.py's run folder: the bulk row at the same phi")
    s.add_argument("--bulk-skip", type=float, default=None, help="the bulk runs' skip [strain] (default --skip)")
    c = sub.add_parser("accuracy")
    c.add_argument("--out", default="xz_physics_runs")
    a = p.parse_args(argv)
    {"run": run, "summary": summary, "accuracy": accuracy}[a.cmd](a)


if __name__ == "__main__":
    main()
