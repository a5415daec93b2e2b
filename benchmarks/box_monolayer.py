"""The unbounded sheared monolayer (issue 29; Brady & Bossis, J. Fluid Mech. 155, 1985; the review
Brady & Bossis 1988, Figures 5 and 8): a monolayer at area fraction phi_A = 0.4 in the plane of
shear, periodic in x and y (Lees-Edwards), unbounded in z (``[box] monolayer = true``,
`wallsd.scene.box`).

    PYTHONPATH=. .venv/bin/python benchmarks/box_monolayer.py convergence [--docs]
    PYTHONPATH=. .venv/bin/python benchmarks/box_monolayer.py run [--out DIR] [--jobs 2] [--strain 30]
                                                                  [--rates hydro 1 10 100 1000 10000] [--seeds 1 2 3]
    PYTHONPATH=. .venv/bin/python benchmarks/box_monolayer.py summary [--out DIR] [--skip 10] [--docs]

``convergence``: the layer is solved as a box with a long Lz; one start (N = 25, phi_A = 0.4,
lubrication, simple shear) at Lz / L = 1 .. 5 against Lz / L = 6: the velocities' difference split
into its uniform part (a translation of the whole layer: the box's zero-flux frame, which moves
with Lz) and the rest (the coupling of the layer's images across z, which falls like
exp(-2 pi Lz / L)), the angular velocities and the viscosity per slab 2a.

``run``: one scene per member (condition, seed) in DIR, ``wallsd run`` on each (``--jobs`` at a time,
one thread each, resumable). N = ``--n`` (25) equal spheres, random starts at phi_A = 0.4
(`wallsd.experiments.suspensions.box_monolayer_scene`, Lz = 3 L), simple shear gammadot = 1 (the
strain is the time), pair lubrication (cutoff 2), Heun with error control (tolerance 1e-3 a,
largest step 0.02), a frame every 5 steps. The conditions: ``hydro`` (pure hydrodynamics, no
interparticle force: the overlap policy keeps the spheres apart) and the repulsion of Brady &
Bossis, F = F0 tau exp(-tau h) / (1 - exp(-tau h)), tau = 227 (h the gap [a]), at the dimensionless
shear rates gammadot* = 6 pi mu a^2 gammadot / F0 of ``--rates``.

``summary``: per condition the relative viscosity per slab 2a (eta_r = 1 + Pi_xy V / (mu gammadot
Lx Ly 2a), the walls' monolayer convention: dilute 1 + (5/3) phi_A) after ``--skip`` strain units,
block averaged per run, mean +- standard error over seeds; g(r) over the same frames
(`wallsd.analysis.pairs.plane_pair_correlation`); ``--docs`` writes the table into docs/physics.md
(between ``<!-- box_monolayer -->`` markers) and the figure docs/box_monolayer.png.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from _members import block_stats, launch, member_command, over_seeds, run_parser, scene_file  # noqa: E402

PHI_A = 0.4
N = 25
TAU = 227.0
RATES = ("1", "10", "100", "1000", "10000", "100000", "1000000", "hydro")
SEEDS = (1, 2, 3)
DT = 0.02
KEYS = ("eta_stresslet",)


def side(n) -> float:
    return math.sqrt(n * math.pi / PHI_A)


def name(rate, seed, n) -> str:
    return f"{rate}_n{n}_seed{seed}"


def scene_dict(rate, seed, n, strain):
    from wallsd.experiments.suspensions import box_monolayer_scene

    L = side(n)
    rep = None if rate == "hydro" else (6.0 * math.pi / float(rate), TAU)
    d = box_monolayer_scene(PHI_A, (L, L), n=n, seed=seed, repulsion=rep).to_dict()
    d["name"] = f"monolayer phi_A={PHI_A:g} N={n} {rate} seed={seed} (benchmarks/box_monolayer.py)"
    d["numerics"] = {"preset": "default"}
    d["run"] = {"dt": DT, "integrator": "rk2", "duration": float(strain), "output_every": 5,
                "output": f"{name(rate, seed, n)}.h5"}
    return d


def layer_solutions(factors):
    """One start (N = 25 at phi_A = 0.4, seed 1) solved in boxes of Lz = f L for each f of
    ``factors`` (lubrication, simple shear, the layer at z = Lz / 2: the full 11 unknowns per
    sphere): (L, [(f, velocities, angular velocities, eta_r per slab 2a, seconds), ...])."""
    import wallsd
    from wallsd.analysis.rheology import box_observables
    from wallsd.experiments.suspensions import random_box_monolayer
    from wallsd.scene import Scene

    pos, radii, (L, _, _) = random_box_monolayer(PHI_A, (side(N), side(N)), n=N, seed=1)
    rows = []
    for f in factors:
        p = pos.copy()
        p[:, 2] = 0.5 * f * L
        sc = Scene.from_dict({"spheres": {"positions": p.tolist(), "radii": radii.tolist()},
                              "box": {"lengths": [L, L, f * L], "shear_rate": 1.0, "monolayer": f >= 2},
                              "lubrication": {"cutoff": 2.0}})
        t = time.perf_counter()
        m = wallsd.Model(sc)
        s = m.solve()
        dt = time.perf_counter() - t
        eta = box_observables(m, s)["eta_stresslet"]
        if f < 2:  # per slab by hand below the product's Lz rule
            eta = 1.0 + (eta - 1.0) * f * L / 2.0
        rows.append((f, s.velocities, s.angular_velocities, eta, dt))
    return L, rows


def convergence(args) -> None:
    import numpy as np

    L, rows = layer_solutions((1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0))
    _, U, W, E, _ = rows[-1]
    lines = [f"(benchmarks/box_monolayer.py convergence, {time.strftime('%Y-%m-%d')}: N = {N}, phi_A = {PHI_A}, "
             f"L = {L:.3f} a, lubrication, gammadot = 1; against Lz = 6 L; solve: one Model build and solve)", "",
             "| Lz / L | velocities: uniform part | the rest | angular velocities | eta_r (slab 2a) | diff | solve [s] |",
             "|---|---|---|---|---|---|---|"]
    for f, u, w, eta, dt in rows[:-1]:
        d = u - U
        mean = d.mean(axis=0)
        lines.append(f"| {f:g} | {np.abs(mean).max():.1e} | {np.abs(d - mean).max():.1e} | {np.abs(w - W).max():.1e} | "
                     f"{eta:.9f} | {eta - E:.1e} | {dt:.2f} |")
    lines.append(f"| 6 | | | | {E:.9f} | | {rows[-1][4]:.2f} |")
    text = "\n".join(lines)
    print(text)
    if args.docs:
        from _docs import write_between

        write_between("docs/physics.md", "box_monolayer_lz", text)


def run(args) -> None:
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cmds = []
    for rate in args.rates:
        for seed in args.seeds:
            toml = out / f"{name(rate, seed, args.n)}.toml"
            scene_file(toml, lambda: scene_dict(rate, seed, args.n, args.strain), float(args.strain))
            c = member_command(toml, toml.with_suffix(".h5"), float(args.strain))
            if c is None:
                print("finished before", toml.with_suffix(".h5").name, flush=True)
            else:
                cmds.append(c)
    launch(cmds, args.jobs)


def member(path, skip, r_max, bins):
    import numpy as np

    from wallsd.analysis.pairs import plane_pair_correlation
    from wallsd.io.runfile import read_checkpoint, read_run

    r = read_run(path)
    obs = r.observables
    strain = np.asarray(obs["strain"])
    keep = strain >= skip
    out = {"N": r.n_spheres, "L": r.box.lengths[0], "strain": float(read_checkpoint(path)[1]), "frames": int(keep.sum())}
    if keep.sum() < 2:  # a short run (pure hydrodynamics stalls): its last two strain units as they are
        eta = np.asarray(obs["eta_stresslet"])
        end = strain[-1]
        out["last"] = (float(eta[strain > end - 1].mean()), float(eta[(strain > end - 2) & (strain <= end - 1)].mean()))
        idx = np.nonzero(strain >= 1.0)[0]
        if len(idx):
            pc = plane_pair_correlation(np.asarray(r.positions)[idx], [r.cell_at(int(k)) for k in idx], r_max, bins)
            out["g"] = (pc.r, pc.pairs, pc.expected)
        return out
    out.update(block_stats(obs, keep, KEYS))
    idx = np.nonzero(keep)[0]
    pc = plane_pair_correlation(np.asarray(r.positions)[idx], [r.cell_at(int(k)) for k in idx], r_max, bins)
    out["g"] = (pc.r, pc.pairs, pc.expected)
    return out


def summary(args) -> None:
    import numpy as np

    out = Path(args.out)
    rows = {}
    r_max = 0.5 * side(N) * 0.999  # below half the period: the uniform reference is exact
    bins = np.concatenate([[0.0, 1.95], np.arange(2.0, 2.5, 0.025), np.arange(2.5, r_max, 0.1), [r_max]])
    for h5 in sorted(out.glob("*_n*_seed*.h5")):
        rows.setdefault(h5.stem.split("_")[0], []).append((h5.stem, member(h5, args.skip, r_max, bins)))
    order = [c for c in RATES if c in rows] + sorted(set(rows) - set(RATES))
    lines = [f"Block averages after {args.skip:g} strain units; mean over seeds +- standard error over seeds; "
             f"eta_r per slab 2a (dilute: 1 + (5/3) phi_A = {1 + 5 / 3 * PHI_A:.3f}); g(r) peak: the largest g and its r.",
             "",
             "| condition | gammadot* | seeds | N | strain | eta_r | g(r) peak |",
             "|---|---|---|---|---|---|---|"]
    result, gs, short = {}, {}, []
    for c in order:
        ms = [m for _, m in rows[c] if "eta_stresslet" in m]
        short += [f"{s} (strain {m['strain']:.3g}: eta_r {m['last'][0]:.2f} over its last strain unit, "
                  f"{m['last'][1]:.2f} over the one before)" for s, m in rows[c] if "eta_stresslet" not in m]
        if not ms:
            part = [m for _, m in rows[c] if "g" in m]
            if part:  # g(r) of the short runs from strain 1 to their stop
                gs[c] = (part[0]["g"][0], sum(m["g"][1] for m in part) / sum(m["g"][2] for m in part))
            continue
        eta = over_seeds(ms, "eta_stresslet")
        r = ms[0]["g"][0]
        g = sum(m["g"][1] for m in ms) / sum(m["g"][2] for m in ms)
        gs[c] = (r, g)
        k = int(np.argmax(g))
        result[c] = {"eta": eta, "n_seeds": len(ms), "strain": min(m["strain"] for m in ms), "g_peak": (r[k], g[k])}
        label = "pure hydrodynamics" if c == "hydro" else f"repulsion, tau = {TAU:g}"
        rate = "inf" if c == "hydro" else c
        lines.append(f"| {label} | {rate} | {len(ms)} | {ms[0]['N']} | {result[c]['strain']:.3g} | "
                     f"{eta[0]:.3f} +- {eta[1]:.3f} | {g[k]:.2f} at {r[k]:.2f} a |")
    if short:
        lines += ["", "No frames beyond the skip (the run stopped before it): " + "; ".join(short) + "."]
    text = "\n".join(lines)
    print(text)
    if args.json:
        Path(args.json).write_text(json.dumps({c: {k: (list(v) if isinstance(v, tuple) else v) for k, v in d.items()}
                                               for c, d in result.items()}, indent=1, default=float))
    if args.docs:
        from _docs import commit, write_between

        stamp = f"(benchmarks/box_monolayer.py summary --docs, {time.strftime('%Y-%m-%d')}, commit {commit()})"
        write_between(ROOT / "docs" / "physics.md", "box_monolayer", stamp + "\n\n" + text)
        figure(gs, result, ROOT / "docs" / "box_monolayer.png")


def figure(gs, result, path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for c in ("hydro", "1", "1000", "1000000"):
        if c in gs:
            a.plot(*gs[c], label="pure hydrodynamics (strain 1 to the stall)" if c == "hydro" and c not in result else
                   "pure hydrodynamics" if c == "hydro" else f"repulsion, gammadot* = {c}")
    a.axhline(1.0, color="0.6", lw=0.8)
    a.set_xlabel("r / a")
    a.set_ylabel("g(r)")
    a.set_xlim(1.5, None)
    a.legend(fontsize=8)
    a.set_title(f"unbounded monolayer, phi_A = {PHI_A}")
    rates = [c for c in result if c != "hydro"]
    x = [float(c) for c in rates]
    b.errorbar(x, [result[c]["eta"][0] for c in rates], [result[c]["eta"][1] for c in rates], fmt="o-",
               label=f"repulsion, tau = {TAU:g}")
    if "hydro" in result:
        b.axhline(result["hydro"]["eta"][0], color="C3", ls="--", label="pure hydrodynamics")
    b.set_xscale("log")
    b.set_xlabel("gammadot* = 6 pi mu a^2 gammadot / F0")
    b.set_ylabel("eta_r (slab 2a)")
    b.legend(fontsize=8)
    from _docs import save_figure

    save_figure(fig, path)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    sub.add_parser("convergence").add_argument("--docs", action="store_true")
    r = run_parser(sub, "box_monolayer_runs", SEEDS, N)
    r.add_argument("--rates", nargs="+", default=list(RATES))
    s = sub.add_parser("summary")
    s.add_argument("--out", default="box_monolayer_runs")
    s.add_argument("--skip", type=float, default=10.0)
    s.add_argument("--json", default=None)
    s.add_argument("--docs", action="store_true")
    a = p.parse_args(argv)
    {"convergence": convergence, "run": run, "summary": summary}[a.cmd](a)


if __name__ == "__main__":
    main()
