"""What one Heun step costs, by part, in real runs (issue 30): the classic cell's settings at
N = 49, 200, 400 and 1000 spheres, in ms per step and as ratios to one Cholesky of the 6N
particle block measured in the same run and the same conditions.

Cells: phi_A = 0.4 monolayers, the default run's numerics (`wallsd.experiments.couette.default_scene`:
patch edge 1 a growing by 1.4, the wall correction tabulated, two-sphere and particle-wall
lubrication, the weak repulsion, adaptive Heun steps dt <= 1 with tolerance 1e-3 a, the far field
refreshed every 0.1 a: the default multiple time stepping). N = 49 is the default scene itself
(L = H = 19.6 a); N = 200 and 400 keep H = 19.6 a with the period growing (L = 80.1, 160.3 a);
N = 1000 is square (L = H = 88.6 a). Each row: a run of a few steps to warm up (the kernels,
the wall table from the on-disk cache or built), then ``--steps`` steps of a `Simulation` with
its run file written (`wallsd.io.hdf5.H5Writer`), timed by part:

* far field: the far-field builds (the tabulated wall-corrected mobility), inverse: its Schur
  inverse (both once per build; builds per step in their own column);
* near field: pair lubrication and the particle-wall corrections, solve: the partitioned
  Cholesky solve, forces: the repulsion and the applied forces, checks: the configuration's
  checks and its pair search, output: the run file and the observables it records;
* integrator: the rest (the Heun step's error estimate, overlap policy, wrapping, Python);
* pair searches per configuration solved (one search serves the checks, the repulsion, the
  lubrication and the integrator's overlap checks).

``--load``: the same with one CPU-bound process (``python -c "while True: pass"``) on the
machine, started before the row and killed after it; the Cholesky baseline is then timed under
the same load. Threads as ``wallsd run`` chooses them (`wallsd._threads.choose`), printed.

Usage: python benchmarks/step_cost.py [--n 49 200 400 1000] [--steps K] [--load] [--threads T] [--json F]
"""

from __future__ import annotations

import argparse
import datetime
import os
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import wallsd  # noqa: F401  (first, before numpy: OpenBLAS's spin time)
import numpy as np

from _timing import cholesky_baseline, cpu_load
from wallsd import _threads, geometry
from wallsd.dynamics.simulation import Simulation
from wallsd.experiments.couette import couette_cell, default_scene
from wallsd.io.hdf5 import H5Writer

PARTS = (("far field", ("far_field",)), ("inverse", ("inverse",)),
         ("near field", ("lubrication", "wall_lubrication")), ("solve", ("solve",)), ("forces", ("forces",)),
         ("checks", ("checks",)), ("output", ("output",)))
STEPS = {49: 200, 200: 20, 400: 6, 1000: 3}


def scene(n: int):
    """The row's scene: the default scene at 49, its numerics at other N (module docstring)."""
    if n == 49:
        return default_scene()
    height = 88.6 if n == 1000 else 19.6
    return couette_cell(n, 0.4, height=height, seed=1, dt=1.0, far_field_refresh=0.1, repulsion=(0.01, 227.0),
                        far_field="tabulated", duration=None, steps=10**6, name=f"step-cost n={n}")


def run_steps(model, steps: int, path: str, state=None):
    """Time ``steps`` steps of a run (with its run file) from ``state`` (None: the scene's start):
    (timings by phase incl. total, counts, the state reached)."""
    sc = model.scene
    model.scene = sc.replace(run=replace(sc.run, duration=None, steps=10**9))
    sim = Simulation(model, [H5Writer(path, model)], state=state)
    s0 = getattr(geometry, "SEARCH_COUNT", [0])[0]
    sim.run(steps)
    counts = dict(sim.stats)
    counts["searches"] = getattr(geometry, "SEARCH_COUNT", [0])[0] - s0
    model.scene = sc
    return sim.stats["timings"], counts, sim.state


#: Steps run before the timed ones: the kernels, the wall table, the first builds; at N = 49 also
#: the suspension's development (t ~ 250: the structure of a run's later steps, more close pairs
#: and spheres near the walls than the random start has).
WARM = {49: 600}


def row(n: int, steps: int, tmp: str, repeat: int) -> dict:
    model = wallsd.Model(scene(n))
    t0 = time.perf_counter()
    _, _, state = run_steps(model, WARM.get(n, 2), os.path.join(tmp, f"warm{n}.h5"))
    warm = time.perf_counter() - t0
    best = None
    for k in range(repeat):  # the fastest of ``repeat`` blocks of steps from the same state (noise)
        tim, counts, _ = run_steps(model, steps, os.path.join(tmp, f"run{n}-{k}.h5"), state)
        if best is None or tim["total"] < best[0]["total"]:
            best = (tim, counts)
    tim, counts = best
    cho = cholesky_baseline(6 * n, 20 if n <= 200 else 5)
    per = {}
    for name, keys in PARTS:
        per[name] = sum(tim.get(k, 0.0) for k in keys) / steps
    per["integrator"] = tim["total"] / steps - sum(per.values())
    return {"n": n, "L": float(model.cell.period), "total": tim["total"] / steps, "parts": per, "cho": cho,
            "builds": counts["far_field_builds"] / steps, "searches": counts["searches"] / max(counts["solves"], 1),
            "warm": warm, "t": float(state.time)}


def table(rows, conditions: str) -> str:
    names = [p[0] for p in PARTS] + ["integrator"]
    head = ("| N | L / a | from t | Heun step ms | step / cho | " + " | ".join(f"{p} ms (/ cho)" for p in names)
            + " | far-field builds per step | pair searches per solve | cho(6N) ms |")
    lines = [f"Conditions: {conditions}", "", head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        c = r["cho"]
        cells = [f"{r['n']}", f"{r['L']:.1f}", f"{r['t']:.0f}", f"{1e3 * r['total']:.3g}", f"{r['total'] / c:.2f}"]
        cells += [f"{1e3 * r['parts'][p]:.3g} ({r['parts'][p] / c:.2f})" for p in names]
        cells += [f"{r['builds']:.2f}", f"{r['searches']:.2f}", f"{1e3 * c:.3g}"]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[49, 200, 400, 1000])
    ap.add_argument("--steps", type=int, default=None, help="steps timed per row (default: by N)")
    ap.add_argument("--load", action="store_true", help="one CPU-bound process beside the run")
    ap.add_argument("--threads", type=int, default=None,
                    help="compute with this many threads (default: as `wallsd run` chooses)")
    ap.add_argument("--repeat", type=int, default=3, help="timed blocks per row, the fastest reported")
    ap.add_argument("--json", default=None, help="also write the rows to this JSON file")
    a = ap.parse_args(argv)
    rows = []
    with cpu_load(a.load), tempfile.TemporaryDirectory() as tmp:
        n_threads, why = (a.threads, "--threads") if a.threads else _threads.choose()
        _threads.apply(n_threads)
        for n in a.n:
            rows.append(row(n, a.steps or STEPS.get(n, 5), tmp, a.repeat))
            print(f"# N = {n} done ({rows[-1]['warm']:.1f} s warm-up)", file=sys.stderr, flush=True)
    cond = (f"{datetime.date.today()}, {os.cpu_count()} cores, {'one CPU-bound process beside' if a.load else 'quiet'}"
            f", {n_threads} thread(s) ({why})")
    print(table(rows, cond))
    if a.json:
        import json

        Path(a.json).write_text(json.dumps({"conditions": cond, "threads": n_threads, "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
