"""Cost of the tabulated wall route against N, as ratios to one Cholesky of the 6N particle block
measured in the same run (issue 16's must-shows), one table.

Cells: phi_A = 0.4 monolayers, H = 19.6 a with the period growing with N (L = N pi / (phi_A H)),
or (``N:square``) L = H; patch edge 1 a, growth 1.4, exact image sums, the wall correction
tabulated (`[walls] far_field = "tabulated"`); lubrication with spheres and walls, the weak
repulsion of the default run. Columns:

* table s: the wall table and the spheres' remainder, once per cell (no disk cache);
* build: the far-field mobility of one configuration as the resistance route builds it (its
  positive definiteness is proven by the inverse that follows, not by a second Cholesky);
* inverse: the far-field inverse of the resistance route, in Schur form on the force-torque and
  stresslet entries (`wallsd.hydro.resistance.SchurInverse`); full inverse: potrf + potri of the
  whole M (the route before 2026-12-18), for comparison;
* solve, cached far field: lubrication, particle-wall lubrication and the partitioned solve;
* Heun step: two solves, with the far field rebuilt at both stages (refresh 0: every solve
  builds and inverts) and with refresh 0.1 a (the default run: one build per step or fewer);
  measured over whole steps (the solve at the state, then the integrator's step: what one
  iteration of `Simulation.run` does, without writers), after one warm-up step; with refresh
  0.1 a the far-field builds per step are given;
* peak GiB: the process's maximum resident set after the row (includes the tables).

Usage: python benchmarks/walls_scaling.py [N | N:square ...]   (default 49 200 400)
"""

import os

os.environ.setdefault("WALLSD_CACHE_DIR", "off")

import resource
import sys
import time
from dataclasses import replace

import wallsd  # noqa: F401  (first: OpenBLAS spin time)
import numpy as np

from _timing import best, cholesky_baseline
from wallsd.dynamics.simulation import Simulation
from wallsd.experiments.couette import couette_cell
from wallsd.hydro.linalg import spd_inverse
from wallsd.hydro.resistance import SchurInverse

HEADER = ("| N | L / a | table s (once) | build ms | build / cho | inverse / cho | full inverse / cho | "
          "cached solve / cho | Heun step, refresh 0: ms | / cho | Heun step, refresh 0.1 a: ms | / cho | "
          "cho(6N) ms | peak GiB |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")


def step_time(sc, refresh, steps, tables):
    """Seconds per Heun step: what one iteration of `Simulation.run` computes (the solve at the
    state, then the integrator's step with its predictor solve), without writers."""
    sc = sc.replace(numerics=replace(sc.numerics, far_field_refresh=refresh),
                    run=replace(sc.run, duration=None, steps=10**6, dt=0.1))
    model = wallsd.Model(sc)
    model.wall_table = tables  # built once per row
    sim = Simulation(model)

    def velocity(p, t):
        return model.solve(p).velocities

    def one(state):
        sol = model.solve(state.positions)
        return sim.integrator.step(velocity, state, sol.velocities, until=None)[0]

    state = one(sim.state)  # warm-up
    builds = model.far.builds
    t0 = time.perf_counter()
    for _ in range(steps):
        state = one(state)
    return (time.perf_counter() - t0) / steps, (model.far.builds - builds) / steps


def row(spec):
    n, square = (int(spec.split(":")[0]), spec.endswith(":square"))
    height = float(np.sqrt(n * np.pi / 0.4)) if square else 19.6
    sc = couette_cell(n, 0.4, height=height, seed=2, repulsion=(0.01, 227.0), far_field="tabulated")
    model = wallsd.Model(sc)
    pos = np.asarray(sc.spheres.positions)
    t0 = time.perf_counter()
    M = model.far_field_matrix(pos, check=False)  # builds the tables
    t_table = time.perf_counter() - t0
    reps = 5 if n <= 200 else 2
    t_build = best(lambda: model.far_field_matrix(pos, check=False), reps)
    ft = model.dofs.mask([0, 1, 2, 3, 4, 5])
    f, s = np.nonzero(ft)[0], np.nonzero(~ft)[0]
    t_inv = best(lambda: SchurInverse(M, f, s, "M"), reps)
    t_full = best(lambda: spd_inverse(M, "M"), reps)
    cached = wallsd.Model(sc.replace(numerics=replace(sc.numerics, far_field_refresh=1e9)))
    cached.wall_table = model.wall_table  # the same tables
    cached.solve(pos)  # builds once
    t_cached = best(lambda: cached.solve(pos), reps)  # then the far field and its inverse are cached
    cho = cholesky_baseline(6 * n, 7 if n <= 400 else 3)
    tables = model.wall_table
    M = model = cached = None  # free the dense matrices before the runs
    steps = 10 if n <= 200 else 3
    h0, _ = step_time(sc, 0.0, steps, tables)
    h1, b1 = step_time(sc, 0.1, steps, tables)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20
    L = sc.walls.period
    return (f"| {n} | {L:.1f} | {t_table:.1f} | {t_build * 1e3:.1f} | {t_build / cho:.1f} | {t_inv / cho:.1f} | "
            f"{t_full / cho:.1f} | {t_cached / cho:.1f} | {h0 * 1e3:.0f} | {h0 / cho:.1f} | {h1 * 1e3:.0f} ({b1:.1f} builds) | {h1 / cho:.1f} | "
            f"{cho * 1e3:.2f} | {peak:.1f} |")


def main(specs):
    print(f"# walls_scaling, {time.strftime('%Y-%m-%d')}\n")
    print(HEADER)
    for s in specs:
        print(row(s), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:] or ["49", "200", "400"])
