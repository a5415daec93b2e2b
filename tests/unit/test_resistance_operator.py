"""The resistance route without a dense M^-1 (wallsd/hydro/resistance.py, issue 16).

* `SchurInverse`: its dense form and its products equal numpy's inverse of the same mobility
  (full 3D FTS, the monolayer FTS reduction, FT where there are no stresslet entries) to 1e-10;
  a mobility that is not positive definite is refused with a SolverError, whether the failure
  is in the stresslet block or in the force-torque Schur complement.
* `NearField` (sparse) equals the dense pair lubrication and particle-wall corrections.
* `Model.solve` on the resistance route equals an independent dense computation of the same
  problem (numpy's inverse of the far-field mobility plus the dense near field, the mixed
  problem solved with numpy) to 1e-9: free, mixed (fixed spheres), between walls with
  particle-wall lubrication, set velocity and set force.
* `PartitionedSolver` reuses its factor for a second right-hand side with the same answer as a
  fresh solver.
* `retain_freed_memory` honours its opt-out.
"""

import os
import subprocess
import sys

import numpy as np
import pytest

import wallsd
from tests.conftest import random_spheres
from wallsd.dofs import DofMap
from wallsd.errors import SolverError
from wallsd.hydro.linalg import PartitionedSolver
from wallsd.hydro.lubrication import lubrication_correction, lubrication_pairs
from wallsd.hydro.mobility import mobility_matrix
from wallsd.hydro.resistance import NearField, SchurInverse
from wallsd.walls.lubrication import wall_blocks, wall_correction


def split(dofs):
    ft = dofs.mask([0, 1, 2, 3, 4, 5])
    return np.nonzero(ft)[0], np.nonzero(~ft)[0]


def rel(a, b):
    return np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(b).max()


@pytest.mark.parametrize("level,symmetry", [("FTS", "none"), ("FTS", "monolayer"), ("FT", "none")])
def test_schur_inverse_is_the_inverse(level, symmetry, rng):
    pos, radii = random_spheres(9, rng, ratio=2.0, monolayer=symmetry == "monolayer", min_gap=0.1)
    d = DofMap(9, level, symmetry)
    M = mobility_matrix(pos, radii, d)
    f, s = split(d)
    inv = SchurInverse(M, f, s, "M")
    ref = np.linalg.inv(M)
    assert rel(inv.dense(), ref) < 1e-10
    assert rel(inv.ff, ref[np.ix_(f, f)]) < 1e-10
    x = rng.normal(size=d.size)
    assert rel(inv.apply(x), ref @ x) < 1e-10
    D = inv.dense()
    assert np.abs(D - D.T).max() <= 1e-13 * np.abs(D).max()
    if len(s):  # U_c is the stresslet block's clean upper factor
        assert np.array_equal(inv.Uc, np.triu(inv.Uc)) and rel(inv.Uc.T @ inv.Uc, M[np.ix_(s, s)]) < 1e-12


def test_schur_inverse_refuses_a_matrix_that_is_not_positive_definite(rng):
    pos, radii = random_spheres(4, rng, min_gap=0.2)
    d = DofMap(4, "FTS", "none")
    M = mobility_matrix(pos, radii, d)
    f, s = split(d)
    bad_s = M.copy()
    bad_s[s[0], s[0]] = -1.0  # the stresslet block fails
    with pytest.raises(SolverError, match="stresslet block"):
        SchurInverse(bad_s, f, s, "the test mobility")
    bad_f = M.copy()
    bad_f[f[0], f[0]] = -1.0  # the stresslet block is fine, the Schur complement fails
    with pytest.raises(SolverError, match="Schur complement"):
        SchurInverse(bad_f, f, s, "the test mobility")


def test_schur_inverse_on_the_tiled_route_equals_numpys_inverse(rng, monkeypatch):
    """The BLAS guard's tiled route (the stresslet block factored tile by tile, the Schur
    complement's inverse by column tiles), forced at a small size: the same M^-1 as numpy's
    inverse, and a failure still says which block failed."""
    from wallsd.hydro import linalg

    pos, radii = random_spheres(8, rng, min_gap=0.2)
    d = DofMap(8, "FTS", "none")
    M = mobility_matrix(pos, radii, d)
    f, s = split(d)
    monkeypatch.setenv("WALLSD_SAFE_DENSE_N", "20")
    monkeypatch.setattr(linalg, "TILE", 16)
    assert linalg.tiled_for(len(f)) and linalg.tiled_for(M.shape[0])
    inv = SchurInverse(M, f, s, "the test mobility")
    ref = np.linalg.inv(M)
    assert rel(inv.dense(), ref) < 1e-10
    C = M[np.ix_(s, s)]  # U_c is the stresslet block's clean upper factor
    assert np.array_equal(inv.Uc, np.triu(inv.Uc)) and rel(inv.Uc.T @ inv.Uc, C) < 1e-12
    x = rng.normal(size=M.shape[0])
    assert rel(inv.apply(x), ref @ x) < 1e-10
    for k, block in ((s[3], "stresslet block"), (f[30], "force-torque Schur complement")):
        bad = M.copy()
        bad[k, k] = -1.0
        with pytest.raises(SolverError, match=block):
            SchurInverse(bad, f, s, "the test mobility")


def walls_scene(fixed=(), set_force=False):
    pos = [[2.0, 1.08, 0.0], [4.15, 1.3, 0.0], [6.0, 4.0, 0.0], [8.1, 5.9, 0.0], [10.2, 6.9, 0.0]]
    w = {"height": 8.0, "period": 12.0, "patch_size": 1.0, "patch_growth": 1.4}
    if set_force:
        w["shear_stress"] = 0.8
    else:
        w["top_velocity"] = [1.0, 0.0, 0.0]
    d = {"spheres": {"positions": pos, "radii": [1.0, 0.8, 1.0, 1.1, 0.9],
                     "forces": [[0.0] * 3 if k in fixed else [0.3, -0.2, 0.0] for k in range(5)]},
         "walls": w, "lubrication": {"cutoff": 2.0}}
    if fixed:
        d["spheres"]["fixed"] = list(fixed)
        d["spheres"]["velocities"] = [[0.1 * k, -0.05, 0.0] if k in fixed else [0.0] * 3 for k in range(5)]
    return wallsd.Scene.from_dict(d)


def test_near_field_equals_the_dense_corrections():
    sc = walls_scene()
    model = wallsd.Model(sc)
    x = np.asarray(sc.spheres.positions)
    M = model.far_field_matrix(x)
    d, lub = model.dofs, sc.lubrication
    near = NearField(model.n_spheres, d.per_sphere)
    near.add_pairs(*lubrication_pairs(x, model.radii, d, lub.cutoff, model.period))
    near.add_diagonal(*wall_blocks(x, model.radii, 8.0, lub.wall_cutoff, d))
    dense = lubrication_correction(x, model.radii, d, lub.cutoff, model.period)
    wall_correction(x, model.radii, 8.0, lub.wall_cutoff, d, out=dense)
    assert np.abs(dense).max() > 1.0  # close pairs and a sphere near a wall: not empty
    assert np.abs(near.dense() - dense).max() <= 1e-14 * np.abs(dense).max()
    # the block kernels against numpy on the dense matrix: products and a principal block
    v = np.random.default_rng(3).normal(size=d.size)
    assert np.abs(near.matvec(v) - dense @ v).max() <= 1e-13 * np.abs(dense @ v).max()
    Q = np.nonzero(~model._known_velocities())[0]
    sub = near.add_principal(np.zeros((len(Q), len(Q))), Q)
    assert np.abs(sub - dense[np.ix_(Q, Q)]).max() <= 1e-14 * np.abs(dense).max()


def dense_reference(model, x, V, P, known_V):
    """The mixed resistance problem solved independently: R = inv(M) + near field, dense."""
    d, lub = model.dofs, model.scene.lubrication
    M = model.far_field_matrix(x)
    R = np.linalg.inv(M)
    lubrication_correction(x, model.radii, d, lub.cutoff, model.period, out=R)
    wall_correction(x, model.radii, float(model.cell.height), lub.wall_cutoff, d, out=R)
    Q, K = np.nonzero(~known_V)[0], np.nonzero(known_V)[0]
    V, P = V.copy(), P.copy()
    V[Q] = np.linalg.solve(R[np.ix_(Q, Q)], P[Q] - R[np.ix_(Q, K)] @ V[K])
    P[K] = R[K] @ V
    return V, P


@pytest.mark.parametrize("fixed", [(), (1, 3)])
def test_resistance_operator_solve_equals_the_dense_problem(fixed, rng):
    sc = walls_scene(fixed)
    model = wallsd.Model(sc)
    x = np.asarray(sc.spheres.positions)
    op = model.resistance_operator(x)
    known = model._known_velocities()
    V = np.where(known, rng.normal(size=known.size), 0.0)
    P = np.where(known, 0.0, rng.normal(size=known.size))
    V1, P1, diag = PartitionedSolver(op, known, "R").solve(V, P)
    V0, P0 = dense_reference(model, x, V, P, known)
    assert rel(V1, V0) < 1e-9 and rel(P1, P0) < 1e-9
    assert diag["residual"] < 1e-12 and 0 < diag["rcond"] <= 1
    assert diag["factored_size"] == int((~known).sum())
    assert rel(op.dense(), model.resistance_matrix(x)) < 1e-14


@pytest.mark.parametrize("set_force", [False, True])
def test_model_solve_matches_the_dense_resistance_route(set_force):
    """The whole solve (ambient Couette flow, forces, set velocity or set force) against the same
    solve through `partitioned_solve` of the dense R (`Model.resistance_matrix`)."""
    sc = walls_scene((2,), set_force)
    model = wallsd.Model(sc)
    x = np.asarray(sc.spheres.positions)
    fast = model.solve(x)
    R = model.resistance_matrix(x)  # dense, checked against the independent route above
    dense = wallsd.Model(sc)
    dense._solver = lambda pos: PartitionedSolver(R, dense._known_velocities(), "dense R")
    ref = dense.solve(x)
    for a, b in ((fast.velocities, ref.velocities), (fast.stresslets, ref.stresslets),
                 (fast.forces, ref.forces), (fast.wall_forces[:, [0, 2]], ref.wall_forces[:, [0, 2]])):
        assert rel(a, b) < 1e-10
    if set_force:
        assert fast.wall_velocities[1, 0] == pytest.approx(ref.wall_velocities[1, 0], rel=1e-10)


def test_partitioned_solver_reuses_its_factor(rng):
    A = rng.normal(size=(30, 30))
    A = A @ A.T + 30 * np.eye(30)
    known = np.zeros(30, bool)
    known[::3] = True
    s = PartitionedSolver(A, known, "A")
    for _ in range(2):
        x = np.where(known, rng.normal(size=30), 0.0)
        y = np.where(known, 0.0, rng.normal(size=30))
        x1, y1, _ = s.solve(x, y)
        x2, y2, _ = PartitionedSolver(A, known, "A").solve(x, y)
        assert np.abs(A @ x1 - y1).max() < 1e-12 * np.abs(y1).max()
        assert rel(x1, x2) < 1e-14 and rel(y1, y2) < 1e-14


@pytest.mark.parametrize("env,expected", [("0", "False"), ("default", "False")])
def test_retain_freed_memory_opt_out(env, expected):
    code = "from wallsd.hydro.linalg import retain_freed_memory as r; print(r())"
    out = subprocess.run([sys.executable, "-c", code], env={**os.environ, "WALLSD_MALLOC": env},
                         capture_output=True, text=True, check=True).stdout.strip()
    assert out == expected


def test_retain_freed_memory_on_linux_glibc():
    code = "from wallsd.hydro.linalg import retain_freed_memory as r; print(r(), r())"
    env = {k: v for k, v in os.environ.items() if k != "WALLSD_MALLOC"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()
    assert out[0] == out[1]  # once per process, the same answer
    if sys.platform.startswith("linux") and os.confstr("CS_GNU_LIBC_VERSION"):
        assert out[0] == "True"
