"""What multiple time stepping costs and saves in the classic cell (issue 30): the error of a
far field left from an earlier configuration, where that error sits, and the default run to
t = 1000 at several refresh distances.

Part 1 (`staleness`): from a developed suspension (the default scene, 600 steps: t ~ 240), 40
steps are recorded. For start configurations x_s and lags k, the solve at x_{s+k} with the far
field (and its inverse) of x_s is compared with the solve with its own far field (lubrication,
forces and the particle-wall terms are always those of x_{s+k}): the largest error of any
sphere's velocity or rotation (units of the wall speed dU = 1), the largest error of the wall
forces (relative to their largest component), against the displacement that
``far_field_refresh`` measures (the largest displacement of a sphere relative to the mean one,
`wallsd.model.FarFieldCache`) and the largest wall-normal displacement. "fresh within r" keeps
the old far field but replaces the blocks of every pair closer than r (centre to centre, and
each sphere's own block) by those of x_{s+k}: whether a refresh rule per pair could rebuild a
few blocks instead of all.

Part 2 (`runs`): the default run (`wallsd run`, the classic cell to t = 1000) with
``--set numerics.far_field_refresh=r`` for each r (and the fast preset's numerics: refresh
0.25 a, tolerance 1e-2 a), one after the other on a quiet machine: wall
time, steps, solves, steps rejected by the error control, far-field builds per step, the mean
eta_r with its block-averaged error bar (the run's own summary), and the time as a ratio to one
Cholesky of the 6N block measured in the same run.

Usage: python benchmarks/far_refresh.py [--part staleness runs] [--runs 0 0.1 0.25:1e-2 ...] [--docs]
"""

from __future__ import annotations

import argparse
import datetime
import os
import sys
import tempfile
from pathlib import Path

import wallsd  # noqa: F401  (first, before numpy: OpenBLAS's spin time)
import numpy as np

from _docs import commit, publish
from _timing import cholesky_baseline
from speed_mustshow import ROOT, classic
from step_cost import run_steps
from wallsd.experiments.couette import default_scene

LAGS = (1, 2, 4, 8)
STARTS = tuple(range(0, 30, 6))
RADII = (4.0, 6.0)
#: refresh distances, or refresh:tolerance (the last: the fast preset's numerics, `wallsd.scene.presets`)
RUNS = ("0", "0.1", "0.2", "0.3", "0.5", "1", "0.25:1e-2")


def _solve_with(model, M, x):
    """The solve at ``x`` with the far-field matrix ``M`` (its inverse formed from it)."""
    far = model.far
    far.reference, far.refresh = None, np.inf
    far.matrix(x, lambda _: M)
    s = model.solve(x)
    return np.hstack([s.velocities[:, :2], s.angular_velocities[:, 2:]]), np.asarray(s.wall_forces, float).ravel()


def staleness(tmp: str) -> list[dict]:
    model = wallsd.Model(default_scene())
    _, _, state = run_steps(model, 600, os.path.join(tmp, "develop.h5"))
    traj = []
    for k in range(max(STARTS) + max(LAGS) + 1):
        traj.append(model.cell.wrap(np.array(state.positions)))
        _, _, state = run_steps(model, 1, os.path.join(tmp, f"s{k}.h5"), state)
    refresh0 = model.far.refresh
    L = float(model.cell.periods[0])
    m = model.dofs.per_sphere
    built = {}

    def build(k):  # each configuration's far field once
        if k not in built:
            built[k] = model.far_field_matrix(traj[k], check=False)
        return built[k]

    rows = []
    for lag in LAGS:
        for s0 in STARTS:
            ref, x = traj[s0], traj[s0 + lag]
            d = x - ref
            d[:, 0] -= L * np.round(d[:, 0] / L)
            rel = d - d.mean(axis=0)
            Mf, Ms = build(s0 + lag), build(s0)
            uf, wf = _solve_with(model, Mf, x)
            us, ws = _solve_with(model, Ms, x)
            row = {"lag": lag, "start": s0, "moved": float(np.linalg.norm(rel, axis=1).max()),
                   "normal": float(np.abs(rel[:, 1]).max()), "u": float(np.abs(us - uf).max()),
                   "wf": float(np.abs(ws - wf).max() / np.abs(wf).max())}
            r = x[:, None, :] - x[None, :, :]
            r[..., 0] -= L * np.round(r[..., 0] / L)
            dist = np.linalg.norm(r, axis=2)
            for rc in RADII:
                near = np.kron(dist < rc, np.ones((m, m), bool))
                Ma = np.where(near, Mf, Ms)
                ua, wa = _solve_with(model, Ma, x)
                row[f"u{rc:g}"] = float(np.abs(ua - uf).max())
                row[f"wf{rc:g}"] = float(np.abs(wa - wf).max() / np.abs(wf).max())
            rows.append(row)
    model.far.refresh = refresh0
    return rows


def staleness_table(rows) -> str:
    keys = [("moved", "displacement rel. to the mean (a)"), ("normal", "wall-normal displacement (a)"),
            ("u", "velocity error"), ("wf", "wall-force error")]
    keys += [(f"u{rc:g}", f"velocity error, fresh within {rc:g} a") for rc in RADII]
    keys += [(f"wf{rc:g}", f"wall-force error, fresh within {rc:g} a") for rc in RADII]
    head = "| steps since the build | " + " | ".join(k[1] for k in keys) + " |"
    lines = [f"Median (max) over {len(STARTS)} start configurations.", "", head, "|" + "---|" * (len(keys) + 1)]
    for lag in LAGS:
        sel = [r for r in rows if r["lag"] == lag]
        cells = [f"{np.median([r[k] for r in sel]):.2g} ({max(r[k] for r in sel):.2g})" for k, _ in keys]
        lines.append(f"| {lag} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def one_run(case: str, tmp: str) -> dict:
    """The default run with ``case`` = "refresh" or "refresh:tolerance" set (`speed_mustshow.classic`)."""
    refresh, _, tol = case.partition(":")
    sets = (f"numerics.far_field_refresh={float(refresh)}",) + ((f"run.tolerance={float(tol)}",) if tol else ())
    r = classic(ROOT, Path(tmp), sets=sets)
    return {"refresh": float(refresh), "tolerance": float(tol) if tol else 1e-3, "wall": r["wall"], "eta": r["eta"],
            "err": r["err"], **r["stats"]}


def runs_table(rows, cho: float) -> str:
    base = next((r for r in rows if r["refresh"] == 0), None)
    head = ("| refresh (a) | tolerance (a) | wall s | / refresh 0 | steps | solves | rejected (error) | builds per step | "
            "ms per step | / cho(6N) | mean eta_r | eta_r - eta_r(refresh 0) |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        ms = 1e3 * r["wall"] / r["steps"]
        rel = f"{r['wall'] / base['wall']:.2f}" if base else "-"
        de = f"{r['eta'] - base['eta']:+.3f} (+- {np.hypot(r['err'], base['err']):.3f})" if base else "-"
        lines.append(f"| {r['refresh']:g} | {r['tolerance']:g} | {r['wall']:.1f} | {rel} | {r['steps']} | {r['solves']} | "
                     f"{r['rejected_error']} | {r['far_field_builds'] / r['steps']:.2f} | {ms:.1f} | "
                     f"{ms / (1e3 * cho):.0f} | {r['eta']:.3f} +- {r['err']:.3f} | {de} |")
    lines += ["", f"cho(6N): one Cholesky of 294 unknowns, {1e3 * cho:.3f} ms in this run; wall s includes the "
              "start-up of each `wallsd run` (about 1 s: imports, the wall table from the on-disk cache)."]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", nargs="+", default=["staleness", "runs"], choices=["staleness", "runs"])
    ap.add_argument("--runs", nargs="+", default=list(RUNS), help="refresh or refresh:tolerance per run")
    ap.add_argument("--docs", action="store_true", help="write the tables into docs/accuracy-and-speed.md")
    a = ap.parse_args(argv)
    stamp = (f"(benchmarks/far_refresh.py, {datetime.date.today()}, commit {commit()}, {os.cpu_count()} cores, "
             "quiet)")
    with tempfile.TemporaryDirectory() as tmp:
        if "staleness" in a.part:
            publish(stamp, staleness_table(staleness(tmp)), "far_refresh_staleness", docs=a.docs,
                    page="docs/accuracy-and-speed.md")
        if "runs" in a.part:
            cho = cholesky_baseline(294, 50)
            rows = []
            for case in a.runs:
                rows.append(one_run(case, tmp))
                print(f"# {case}: {rows[-1]['wall']:.1f} s", file=sys.stderr, flush=True)
            cho = min(cho, cholesky_baseline(294, 50))
            publish(stamp, runs_table(rows, cho), "far_refresh_runs", docs=a.docs, page="docs/accuracy-and-speed.md")


if __name__ == "__main__":
    main()
