"""The normal force on each wall (issue 17): the reciprocal theorem with the squeeze flow
(wallsd/model/reciprocal.py), independent of the wall numerics.

The point-force limit (derived here): a point force F e_y at height y0 between plates y = 0 and
y = H. The reciprocal theorem with any auxiliary Stokes flow u' that vanishes on the bottom plate
and moves the top plate with unit velocity e_y gives (force of the top plate on the fluid)_y =
-F u'_y(y0), for every such u' whose surface terms far along z vanish. The squeeze flow
u'_y = g(y/H), u'_z = -z g'(y/H)/H is one (div u' = 0; lap u'_z = d_z p', lap u'_y = d_y p' for
g'''' = 0; u' = 0 on y = 0 and u' = e_y on y = H need g(0) = g'(0) = g'(1) = 0, g(1) = 1):
g = 3 eta^2 - 2 eta^3. So the top plate carries the fraction g(y0/H) of a normal point force
(0.15625 at y0 = H/4) and the bottom one 1 - g; a sphere differs by its size (Faxen terms,
O(a^2/H^2)) and its wall-induced stresslet, both vanishing as H/a grows.
"""

import numpy as np
import pytest

import wallsd
from wallsd.model.reciprocal import squeeze_moments


def push(y, H, L=None, F=(0.0, 1.0, 0.0), walls=None, top=(0.0, 0.0, 0.0), symmetry="auto"):
    L = 2 * H if L is None else L
    w = {"height": H, "period": L, "top_velocity": list(top), "patch_size": 1.0, "patch_growth": 1.4}
    w.update(walls or {})
    sc = wallsd.Scene.from_dict({"spheres": {"positions": [[0.3 * L, y, 0.0]], "radius": 1.0, "forces": [list(F)]},
                                 "walls": w, "numerics": {"symmetry": symmetry}})
    return wallsd.solve(sc)


def g(eta):
    return 3 * eta**2 - 2 * eta**3


def test_squeeze_flow_is_a_stokes_flow_with_the_wall_motion():
    """The auxiliary field itself: divergence free, the plate velocities on the plates, and its
    averages at a sphere are the Faxen forms of its polynomials (finite-difference check)."""
    H = 7.0
    y = np.array([0.0, H, 2.1, 5.3])
    z = np.array([0.0, 0.0, 1.7, -2.2])
    pos = np.c_[np.zeros(4), y, z]
    u, w, E = squeeze_moments(H, pos, np.zeros(4))  # a -> 0: the point values
    assert np.allclose(u[0], 0) and np.allclose(u[1], [0, 1, 0])
    assert np.allclose(np.trace(E, axis1=1, axis2=2), 0, atol=1e-15)  # incompressible

    def field(p):  # u' at points p (K, 3)
        e = p[:, 1] / H
        return np.c_[np.zeros(len(p)), g(e), -p[:, 2] * (6 * e - 6 * e**2) / H]

    h = 1e-5
    for k in (2, 3):
        J = np.array([(field(pos[k:k + 1] + h * np.eye(3)[j]) - field(pos[k:k + 1] - h * np.eye(3)[j]))[0] / (2 * h)
                      for j in range(3)]).T  # J[i, j] = d_j u_i
        assert np.allclose(E[k], 0.5 * (J + J.T), atol=1e-8)
        assert np.allclose(w[k], 0.5 * np.array([J[2, 1] - J[1, 2], J[0, 2] - J[2, 0], J[1, 0] - J[0, 1]]),
                           atol=1e-8)
    # Faxen: the surface average of u' over a sphere of radius a, by quadrature
    a, c = 0.9, pos[3]
    th, wt = np.polynomial.legendre.leggauss(24)
    ph = np.linspace(0, 2 * np.pi, 48, endpoint=False)
    T, P = np.meshgrid(np.arccos(th), ph, indexing="ij")
    n = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], -1).reshape(-1, 3)
    wts = np.repeat(wt, len(ph)) / (2 * len(ph))
    avg = (field(c + a * n) * wts[:, None]).sum(axis=0)
    ua, _, _ = squeeze_moments(H, c[None], [a])
    assert np.allclose(ua[0], avg, atol=1e-12)


def test_mid_channel_each_wall_carries_half():
    """By the mirror symmetry y -> H - y of a sphere pushed normal at mid-channel."""
    sol = push(5.0, 10.0)
    assert sol.wall_forces[1, 1] == pytest.approx(-0.5, abs=1e-10)
    assert sol.wall_forces[0, 1] == pytest.approx(-0.5, abs=1e-10)


def test_off_centre_split_tends_to_the_point_force_limit():
    """At y = H/4 the top wall's share -> g(1/4) = 0.15625 as H/a grows, the excess falling like
    (a/H)^2 or faster."""
    errs = []
    for H in (8.0, 16.0, 32.0):
        sol = push(H / 4, H)
        share = -sol.wall_forces[1, 1]
        assert sol.wall_forces.sum(axis=0)[1] == pytest.approx(-1.0, abs=1e-12)  # both carry all
        errs.append(abs(share - g(0.25)))
    assert errs[2] < 0.01 and errs[1] < errs[0] / 3 and errs[2] < errs[1] / 3, errs


def test_normal_force_independent_of_the_wall_numerics():
    """The reciprocal value depends on the wall numerics only through the sphere's F, L, S (here a
    sphere pushed normal off centre and sheared by the top wall, so the stresslet terms count):
    the image count not at all (exact sums), the patch size and the near-region width only as much
    as the sphere's own motion does (the patch model's discretisation, converging with the patch
    edge). Measured 2026-12-18: patch edge 1 -> 0.8 / 0.6 / 0.5: 1.1e-5 / 4.04e-5 / 4.13e-5;
    half_width 24 -> 30: 2.8e-5 (the velocities change by 1.7e-5); images 0 -> 2: 3e-17. The
    direct patch sums it replaces changed by a factor 2 with half_width (issue 17)."""
    kw = dict(F=(0.2, 1.0, 0.0), top=(1.0, 0.0, 0.0))
    base = push(3.0, 12.0, **kw)
    assert abs(push(3.0, 12.0, walls={"images": 2}, **kw).wall_forces[1, 1] - base.wall_forces[1, 1]) < 1e-12
    f6 = push(3.0, 12.0, walls={"patch_size": 0.6}, **kw)
    f5 = push(3.0, 12.0, walls={"patch_size": 0.5}, **kw)
    d6 = abs(f6.wall_forces[1, 1] - base.wall_forces[1, 1])
    d5 = abs(f5.wall_forces[1, 1] - f6.wall_forces[1, 1])
    assert d6 < 1e-4 and d5 < 0.1 * d6  # converging with the patch edge
    wide = push(3.0, 12.0, walls={"half_width": 30.0}, **kw)
    dn = abs(wide.wall_forces[1, 1] - base.wall_forces[1, 1])
    du = np.abs(wide.velocities - base.velocities).max()
    assert dn < 5e-5 and dn < 5 * du  # no more sensitive than the sphere's own motion


def test_monolayer_reduction_gives_the_same_normal_force():
    full = push(3.0, 12.0, F=(0.2, 1.0, 0.0), top=(1.0, 0.0, 0.0), symmetry="none")
    red = push(3.0, 12.0, F=(0.2, 1.0, 0.0), top=(1.0, 0.0, 0.0), symmetry="monolayer")
    assert np.allclose(red.wall_forces, full.wall_forces, atol=1e-10)


def test_direct_patch_sum_agrees_with_the_reciprocal_normal_force():
    """The direct sum of the patch forces (momentum balance, an independent route through the
    patch tractions) against the reciprocal value, each wall. Measured 2026-12-18 (H = 20, L = 40,
    y = H/4, edge 1): 3.5e-4 / 1.3e-4 / 2.2e-4 of the force for half_width 20 / 40 / 80 (before
    the exact image sums: 0.193 / 0.277 / 0.449 against 0.156); the classic cell's start:
    1.5e-5 at edge 1, 9.1e-6 at edge 0.5 (benchmarks/wall_normal.py)."""
    from wallsd.analysis.rheology import wall_forces_direct

    sc = wallsd.Scene.from_dict({"spheres": {"positions": [[7.0, 3.0, 0.0]], "radius": 1.0, "forces": [[0.2, 1.0, 0.0]]},
                                 "walls": {"height": 12.0, "period": 24.0, "top_velocity": [1.0, 0.0, 0.0],
                                           "patch_size": 1.0, "patch_growth": 1.4}})
    sol = wallsd.solve(sc)
    d = wall_forces_direct(sc, sol)
    assert np.abs(d[:, 1] - sol.wall_forces[:, 1]).max() < 5e-4  # measured 1.3e-4
    assert np.allclose(d.sum(axis=0), sol.wall_forces.sum(axis=0), atol=1e-8)
