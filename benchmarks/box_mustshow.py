"""The periodic bulk (issue 29): its numerical must-shows in one table from one run, and the speed
of a sheared-box Heun step against one Cholesky of the 11 N block measured in the same run.

    PYTHONPATH=. .venv/bin/python benchmarks/box_mustshow.py [--no-speed] [--docs] [--label TEXT]

Rows (each: what, measured, target, the reference):

* the Ewald sums' independence of the splitting parameter: 8 spheres of radii 0.5-1.2 in a
  6 x 7 x 8.5 box, tol 1e-13, xi L = 1.5, 2.5, 4, 6 against each other, the largest difference of
  any entry relative to the largest entry (target 1e-10);
* against brute-force lattice sums where one converges absolutely (`tests/reference/lattice_sums.py`:
  the free-space blocks over a fourth-difference stencil of emitters, extrapolated in the window
  radius): a pair row and the row through the self term (target 1e-8);
* Hasimoto's dilute simple cubic sedimentation (J. Fluid Mech. 5, 1959), U/U0 = 1 - 1.7601 phi^(1/3)
  + phi - 1.5593 phi^2 at phi = 1e-3 (target 1e-4);
* the sheared box at strain 0 equals the strained fixed array (the same stresslet), and the
  Lees-Edwards box at the offset +Lx/2 equals the one at -Lx/2 (the same lattice in two bases, where
  the offset wraps): velocities;
* the unbounded monolayer's images across z at Lz = 3 L against Lz = 6 L (`benchmarks/box_monolayer.py
  convergence` in full): velocities beyond a uniform translation, the viscosity per slab;
* speed: random suspensions (`box_suspension_scene`, phi = 0.3, lubrication, the repulsion of
  benchmarks/box_shear.py), N = 100 and 500: a Heun step (dt 0.02, the far field rebuilt at every
  solve as the lattice moves) and its parts, as a ratio to one `cho_factor` of a random SPD matrix
  of 11 N unknowns in the same run (`_timing.cholesky_baseline`).
"""

from __future__ import annotations

import argparse
import math
import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import wallsd  # noqa: E402,F401  (first, before numpy: OpenBLAS spin time)
import numpy as np  # noqa: E402


def xi_independence():
    from wallsd.dofs import DofMap
    from wallsd.geometry import PeriodicBox
    from wallsd.hydro.ewald import EwaldMobility

    rng = np.random.default_rng(5)
    box = PeriodicBox((6.0, 7.0, 8.5))
    radii = rng.uniform(0.5, 1.2, 8)
    pos = None
    while pos is None:  # random non-overlapping centres (minimum image)
        p = rng.uniform(0, 1, (8, 3)) * np.array(box.lengths)
        i, j = np.triu_indices(8, 1)
        d = np.linalg.norm(box.minimum_image(p[j] - p[i]), axis=1)
        if (d - radii[i] - radii[j]).min() > 0.1:
            pos = p
    Ms = [EwaldMobility(box, radii, tol=1e-13, xi=x / box.volume ** (1 / 3)).matrix(pos, DofMap(8)) for x in
          (1.5, 2.5, 4.0, 6.0)]
    scale = np.abs(Ms[0]).max()
    return max(np.abs(A - B).max() for A in Ms for B in Ms) / scale


def brute_force():
    from tests.physics.test_periodic_box import AB, BOX, CENTRE, H, RADII_R, U, stencil_row
    from tests.reference.lattice_sums import STENCIL, extrapolated
    from wallsd.dofs import DofMap
    from wallsd.geometry import PeriodicBox
    from wallsd.hydro.ewald import EwaldMobility

    box = PeriodicBox(BOX)
    v = np.cross(U, [0.0, 0.0, 1.0])
    xa = CENTRE + 0.8 * v / np.linalg.norm(v)
    pos = np.array([xa] + [CENTRE + s * H * U for s in range(-2, 3)])
    ew = stencil_row(EwaldMobility(box, np.array([0.45] + [AB] * 5)).matrix(pos, DofMap(6)), 0, range(1, 6))
    bf, _ = extrapolated(BOX, xa, 0.45, CENTRE, U, H, AB, RADII_R)
    pair = np.abs(bf - ew).max() / np.abs(ew).max()
    pos = np.array([CENTRE + s * H * U for s in range(-2, 3)])
    ew = stencil_row(EwaldMobility(box, [AB] * 5).matrix(pos, DofMap(5)), 2, range(5))
    bf, _ = extrapolated(BOX, CENTRE, AB, CENTRE, U, H, AB, RADII_R, self_weight=STENCIL[2])
    return pair, np.abs(bf - ew).max() / np.abs(ew).max()


def hasimoto():
    from wallsd.scene import Scene

    phi = 1e-3
    L = (4 * math.pi / 3 / phi) ** (1 / 3)
    sc = Scene.from_dict({"spheres": {"positions": [[1.0, 2.0, 3.0]], "forces": [[0.0, 0.0, -6 * math.pi]]},
                          "box": {"lengths": [L] * 3}})
    u = -wallsd.solve(sc).velocities[0, 2]
    return u, 1 - 1.7601 * phi ** (1 / 3) + phi - 1.5593 * phi**2


def shear_checks():
    from wallsd.experiments.suspensions import random_box_suspension
    from wallsd.geometry import PeriodicBox
    from wallsd.scene import Scene

    i, j = np.triu_indices(10, 1)
    for seed in range(100):  # the first start with no near pair at strain 0 and at the offset Lx/2: both valid
        pos, radii, L = random_box_suspension(0.1, (8.0, 8.0, 8.0), n=10, seed=seed)
        if min((np.linalg.norm(PeriodicBox(L, e).minimum_image(pos[j] - pos[i]), axis=1) - 2).min()
               for e in (0.0, 0.5 * L[0] / L[1])) > 0.05:
            break
    base = {"spheres": {"positions": pos.tolist(), "radii": radii.tolist()}, "lubrication": {"cutoff": 2.0}}
    sh = wallsd.solve(Scene.from_dict({**base, "box": {"lengths": list(L), "shear_rate": 1.0}}))
    E = [[0.0, 0.5, 0.0], [0.5, 0.0, 0.0], [0.0, 0.0, 0.0]]
    st = wallsd.solve(Scene.from_dict({**base, "box": {"lengths": list(L)}, "flow": {"strain": E}}))
    d_strain = np.abs(sh.stresslets - st.stresslets).max() / np.abs(sh.stresslets).max()
    m = wallsd.Model(Scene.from_dict({**base, "box": {"lengths": list(L), "shear_rate": 1.0}}))
    half = 0.5 * L[0] / L[1]  # the offset +Lx/2; a hair beyond it -Lx/2: one lattice in two bases
    assert PeriodicBox(L, half).offset > 0 > PeriodicBox(L, half * (1 + 1e-13)).offset
    from wallsd.model.model import Driving

    s0 = m.solve(pos, Driving(strain=half))
    s1 = m.solve(pos, Driving(strain=half * (1 + 1e-13)))
    s2 = m.solve(pos, Driving(strain=0.0))
    assert np.abs(s2.velocities - s0.velocities).max() > 1e-3 * np.abs(s0.velocities).max()  # the strain matters
    d_period = np.abs(s1.velocities - s0.velocities).max() / np.abs(s0.velocities).max()
    return d_strain, d_period


def monolayer():
    from box_monolayer import layer_solutions

    _, ((_, u3, _, e3, _), (_, u6, _, e6, _)) = layer_solutions((3.0, 6.0))
    d = u3 - u6
    return np.abs(d - d.mean(axis=0)).max(), abs(e3 - e6)


def speed(n, steps):
    from _timing import cholesky_baseline
    from wallsd.dynamics.simulation import Simulation
    from wallsd.experiments.suspensions import box_suspension_scene
    from wallsd.scene import Scene

    L = (n * 4 * math.pi / 3 / 0.3) ** (1 / 3)
    d = box_suspension_scene(0.3, (L, L, L), n=n, seed=1, repulsion=(6 * math.pi / 1000, 1000.0)).to_dict()
    d["numerics"] = {"preset": "default"}
    d["run"] = {"dt": 0.02, "integrator": "rk2"}
    sc = Scene.from_dict(d)
    chol = cholesky_baseline(11 * n, 3 if n < 500 else 2)
    m = wallsd.Model(sc)
    sim = Simulation(m)
    sim.run(1)
    m.timings.clear()
    t0 = time.perf_counter()
    sim.run(steps)
    step = (time.perf_counter() - t0) / steps
    parts = {k: v / steps for k, v in m.timings.items()}
    return {"N": n, "L": L, "chol": chol, "step": step, "parts": parts,
            "rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--no-speed", action="store_true")
    p.add_argument("--docs", action="store_true")
    p.add_argument("--label", default="")
    a = p.parse_args(argv)
    t_all = time.perf_counter()
    rows = []
    e = xi_independence()
    rows.append(("Ewald: four splitting parameters (xi L = 1.5-6) against each other, 8 unequal spheres",
                 f"{e:.1e}", "1e-10", "the sums are exact for any xi"))
    pair, own = brute_force()
    rows.append(("Ewald against brute-force lattice sums (fourth-difference stencil, absolutely convergent): pair row",
                 f"{pair:.1e}", "1e-8", "tests/reference/lattice_sums.py"))
    rows.append(("the same through the self term", f"{own:.1e}", "1e-8", "tests/reference/lattice_sums.py"))
    u, h = hasimoto()
    rows.append(("dilute simple cubic sedimentation at phi = 1e-3: U/U0", f"{u:.7f} vs {h:.7f} ({u - h:+.1e})", "1e-4",
                 "Hasimoto 1959"))
    d_strain, d_period = shear_checks()
    rows.append(("sheared box at strain 0 = the strained fixed box (10 spheres, lubrication): stresslets", f"{d_strain:.1e}",
                 "1e-12", "the same linear flow"))
    rows.append(("Lees-Edwards box at the offset +Lx/2 and -Lx/2 (one lattice, two bases): velocities", f"{d_period:.1e}",
                 "1e-12", "the lattice is the same"))
    rest, deta = monolayer()
    rows.append(("unbounded monolayer, Lz = 3 L against 6 L: velocities beyond a translation / eta_r per slab",
                 f"{rest:.1e} / {deta:.1e}", "1e-5 / 1e-6", "exp(-2 pi Lz / L) decay"))
    lines = [f"# box_mustshow {time.strftime('%Y-%m-%d')}{' ' + a.label if a.label else ''}", "",
             "| check | measured | target | reference |", "|---|---|---|---|"]
    lines += [f"| {w} | {m} | {t} | {r} |" for w, m, t, r in rows]
    if not a.no_speed:
        keys = ("far_field", "inverse", "lubrication", "solve")
        lines += ["", "| N | L / a | Heun step [s] | Cholesky of 11N [s] | ratio | " + " | ".join(keys) + " | the rest | "
                  "peak RSS [GiB] |", "|---|---|---|---|---|" + "---|" * (len(keys) + 2)]
        for n, steps in ((100, 5), (500, 2)):
            s = speed(n, steps)
            rest = s["step"] - sum(s["parts"].values())
            cells = " | ".join(f"{s['parts'].get(k, 0.0):.3g} s ({s['parts'].get(k, 0.0) / s['chol']:.2f})" for k in keys)
            lines.append(f"| {n} | {s['L']:.2f} | {s['step']:.3g} | {s['chol']:.3g} | {s['step'] / s['chol']:.2f} | "
                         f"{cells} | {rest:.3g} s | {s['rss']:.2f} |")
        lines += ["", "Per Heun step (two solves, each with its own Ewald build: the lattice moves), in seconds and (in "
                  "brackets) in Choleskys of the 11N block; the parts are the model's own timers (" +
                  ", ".join(sorted(s["parts"])) + "), the rest the pair searches, the overlap checks, the "
                  "repulsion and the integrator."]
    lines.append(f"\n(one run, {time.perf_counter() - t_all:.0f} s)")
    text = "\n".join(lines)
    print(text)
    if a.docs:
        from _docs import commit, write_between

        write_between("docs/accuracy-and-speed.md", "box_mustshow",
                      f"(benchmarks/box_mustshow.py --docs, commit {commit()})\n\n{text}")


if __name__ == "__main__":
    main()
