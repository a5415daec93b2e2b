"""Sheared bulk suspensions in the triply periodic box (issue 29, the physics must-show): the
relative viscosity and the normal stress differences against the volume fraction, beside Sierou
& Brady (J. Rheol. 46, 2002) and Stokesian dynamics of the bulk in general.

    PYTHONPATH=. .venv/bin/python benchmarks/box_shear.py run [--out DIR] [--jobs 2] [--strain 50] [--phi 0.3 ...]
                                                              [--seeds 1 2 3] [--n 100]
    PYTHONPATH=. .venv/bin/python benchmarks/box_shear.py summary [--out DIR] [--skip 10] [--json FILE] [--docs]

``--docs`` writes the table into docs/physics.md (between ``<!-- box_shear -->`` markers) and the
figure docs/box_shear.png, with the dilute guide of Batchelor & Green (J. Fluid Mech. 56, 1972)
eta_r = 1 + 5/2 phi + 5.2 phi^2 beside it (their O(phi^2) coefficient for simple shear, which
rests on an assumption about the closed pair orbits and ignores the repulsion; a guide at phi = 0.1,
not a reference beyond).

What it measures: per volume fraction phi (default 0.1, 0.2, 0.3, 0.4, 0.45) the relative
viscosity eta_r = 1 + Pi_xy / (mu gammadot) (the stresslet route with the box volume:
`wallsd.analysis.rheology.box_observables`, ``eta_stresslet`` in the run file) and the normal
stress differences N1 = Pi_xx - Pi_yy and N2 = Pi_yy - Pi_zz of the particle stress, each over
mu gammadot; block averages (Flyvbjerg & Petersen, `wallsd.analysis.statistics.block_average`)
over the frames after ``--skip`` strain units per run, then the mean over seeds +- the standard
error over seeds (one seed: its block-average error).

Conditions: ``run`` writes one scene per member (phi, seed) into DIR and runs ``wallsd run SCENE -o
FILE --quiet`` on each (``--jobs`` at a time, WALLSD_THREADS=1 each; a member whose file exists is
resumed, a finished one is skipped; a larger ``--strain`` extends the runs). The scenes
(`wallsd.experiments.suspensions.box_suspension_scene`): N = ``--n`` (100) equal spheres, random
starts (min gap 0.01 a) in a cube of side L = (N 4 pi a^3 / 3 phi)^(1/3) (9.8 a at phi = 0.45, 16 a
at 0.1), simple shear at gammadot = 1 (so the strain is the time) on the Lees-Edwards lattice,
the Ewald-summed far field (tol 1e-12) with pair lubrication (cutoff 2; the far field is rebuilt at
every solve, as the lattice moves), the default numerics preset, Heun with error control (rk2,
tolerance 1e-3 a, largest step dt = 0.02: a strain of 0.02), and the short-range repulsion of
Sierou & Brady (J. Fluid Mech. 448, 2001; J. Rheol. 46, 2002): F = F0 tau exp(-tau h) / (1 -
exp(-tau h)), tau = 1000, at the dimensionless shear rate 6 pi mu a^2 gammadot / F0 = 1000 (as
benchmarks/xz_physics.py, without walls). A frame every 10 steps.

Cost (2026-12-24, one thread, the 2-core machine shared with six other runs, load about 7): a Heun step at
N = 100, phi = 0.3 is two solves, each with its own Ewald build (the lattice moves at every solve;
multiple time stepping is off in a sheared box): 0.5-1.1 s per step, per solve the Ewald build
0.11 s, the far field's inverse 0.08-0.24 s, lubrication 0.04 s, the mixed solve 0.02-0.09 s.
Error control and the overlap policy gave 123 steps and 265 solves (34 trial points rejected for
an overlap) over 2 strain units, 51 s in all; a member of 50 strain units is then about 3,000 steps,
20 minutes at that rate and up to an hour on a busier machine.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from _members import block_stats, launch, member_command, over_seeds, run_parser, scene_file  # noqa: E402

PHIS = (0.1, 0.2, 0.3, 0.4, 0.45)
SEEDS = (1, 2, 3)
N = 100
SHEAR_RATE = 1.0
TAU = 1000.0
SHEAR_NUMBER = 1000.0  # 6 pi mu a^2 gammadot / F0
DT = 0.02  # the largest step (a strain of 0.02 at gammadot = 1)
KEYS = ("eta_stresslet", "N1", "N2")


def name(phi, seed, n) -> str:
    return f"phi{phi:g}_n{n}_seed{seed}"


def side(phi, n) -> float:
    """The cube's side [a] that holds n unit spheres at phi (the start then needs no scaling)."""
    return (n * 4.0 * math.pi / 3.0 / phi) ** (1.0 / 3.0)


def scene_dict(phi, seed, n, strain):
    from wallsd.experiments.suspensions import box_suspension_scene

    L = side(phi, n)
    F0 = 6.0 * math.pi * SHEAR_RATE / SHEAR_NUMBER
    d = box_suspension_scene(phi, (L, L, L), n=n, shear_rate=SHEAR_RATE, seed=seed, repulsion=(F0, TAU)).to_dict()
    d["name"] = f"phi={phi:g} N={n} seed={seed} (benchmarks/box_shear.py)"
    d["lubrication"] = {"cutoff": 2.0}
    d["numerics"] = {"preset": "default"}
    d["run"] = {"dt": DT, "integrator": "rk2", "duration": strain / SHEAR_RATE, "output_every": 10,
                "output": f"{name(phi, seed, n)}.h5"}
    return d


def run(args):
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cmds = []
    for phi in sorted(args.phi, reverse=True):  # the densest first: they take longest
        for seed in args.seeds:
            toml = out / f"{name(phi, seed, args.n)}.toml"
            scene_file(toml, lambda: scene_dict(phi, seed, args.n, args.strain), args.strain / SHEAR_RATE)
            c = member_command(toml, toml.with_suffix(".h5"), args.strain / SHEAR_RATE)
            if c is None:
                print("finished before", toml.with_suffix(".h5").name, flush=True)
            else:
                cmds.append(c)
    launch(cmds, args.jobs)


def member_stats(path, skip_strain):
    """One run's block averages after ``skip_strain``; None when no frame lies beyond it."""
    import numpy as np

    from wallsd.io.runfile import read_checkpoint, read_run

    r = read_run(path)
    obs = r.observables
    strain = np.asarray(obs["strain"])
    keep = strain >= skip_strain
    reached = float(read_checkpoint(path)[1]) * r.box.shear_rate  # the run's end (the last frame may be before it)
    out = {"N": r.n_spheres, "L": r.box.lengths[0], "strain": reached, "frames": int(keep.sum())}
    if keep.sum() < 2:
        return out
    out.update(block_stats(obs, keep, KEYS))
    return out


def summary(args):
    import numpy as np

    out = Path(args.out)
    rows = {}
    for h5 in sorted(out.glob("phi*_n*_seed*.h5")):
        phi = float(h5.stem.split("_")[0][3:])
        rows.setdefault(phi, []).append((h5.stem, member_stats(h5, args.skip)))
    lines = [f"Block averages after {args.skip:g} strain units; mean over seeds +- standard error over seeds (one seed: "
             "its block-average error); N1, N2 over mu gammadot; Batchelor & Green: 1 + 5/2 phi + 5.2 phi^2 (a dilute guide). "
             "Members without frames beyond the skip are left out (listed below the table).", "",
             "| phi | seeds | N | L / a | strain | eta_r | Batchelor & Green | N1 / (mu gammadot) | N2 / (mu gammadot) |",
             "|---|---|---|---|---|---|---|---|---|"]
    result, short = {}, []
    for phi in sorted(rows):
        ms = [m for _, m in rows[phi] if "eta_stresslet" in m]
        short += [f"{s} (strain {m['strain']:.3g})" for s, m in rows[phi] if "eta_stresslet" not in m]
        if not ms:
            continue

        vals = {k: over_seeds(ms, k) for k in KEYS}
        result[phi] = {"vals": vals, "n_seeds": len(ms), "N": ms[0]["N"], "L": ms[0]["L"],
                       "strain": min(m["strain"] for m in ms)}
        cells = [f"{m:.3f} +- {s:.3f}" for m, s in vals.values()]
        bg = 1 + 2.5 * phi + 5.2 * phi**2
        lines.append(f"| {phi:g} | {len(ms)} | {ms[0]['N']} | {ms[0]['L']:.2f} | {result[phi]['strain']:.3g} | {cells[0]} | "
                     f"{bg:.3f} | {cells[1]} | {cells[2]} |")
    if short:
        lines += ["", "No frames beyond the skip: " + ", ".join(short)]
    text = "\n".join(lines)
    print("\n## Sheared suspensions in the periodic box (benchmarks/box_shear.py)\n")
    print(text)
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1))
    if args.docs:
        import time

        from _docs import commit, write_between

        stamp = f"(benchmarks/box_shear.py summary --docs, {time.strftime('%Y-%m-%d')}, commit {commit()})"
        write_between("docs/physics.md", "box_shear", stamp + "\n\n" + text)
        figure(result, ROOT / "docs" / "box_shear.png")


def figure(result, path) -> None:
    import matplotlib
    import numpy as np

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    phis = sorted(result)
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    m = [result[p]["vals"]["eta_stresslet"] for p in phis]
    a.errorbar(phis, [v[0] for v in m], [v[1] for v in m], fmt="o-", label="wallsd SD, periodic box (N = 100)")
    f = np.linspace(0, 0.25, 50)
    a.plot(f, 1 + 2.5 * f + 5.2 * f**2, "k:", label="Batchelor & Green 1972 (dilute)")
    a.set_xlabel("phi")
    a.set_ylabel("eta_r")
    a.legend(fontsize=8)
    a.set_title("random suspensions in simple shear")
    for k, lab in (("N1", "N1"), ("N2", "N2")):
        v = [result[p]["vals"][k] for p in phis]
        b.errorbar(phis, [x[0] for x in v], [x[1] for x in v], fmt="o-", label=lab)
    b.axhline(0, color="0.6", lw=0.8)
    b.set_xlabel("phi")
    b.set_ylabel("normal stress difference / (mu gammadot)")
    b.legend(fontsize=8)
    from _docs import save_figure

    save_figure(fig, path)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    r = run_parser(sub, "box_shear_runs", SEEDS, N)
    r.add_argument("--phi", type=float, nargs="+", default=list(PHIS))
    s = sub.add_parser("summary")
    s.add_argument("--out", default="box_shear_runs")
    s.add_argument("--skip", type=float, default=10.0)
    s.add_argument("--json", default=None)
    s.add_argument("--docs", action="store_true")
    a = p.parse_args(argv)
    (run if a.cmd == "run" else summary)(a)


if __name__ == "__main__":
    main()
