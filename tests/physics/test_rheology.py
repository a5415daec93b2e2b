"""Couette-cell rheology: the wall route and the stresslet route, and the dilute limit."""

import dataclasses

import numpy as np
import pytest

import wallsd
from wallsd.analysis.rheology import observables, particle_stress


def _cell(positions, H, L, **kw):
    d = {
        "spheres": {"positions": positions, "radius": 1.0},
        "walls": {"height": H, "period": L, "top_velocity": [1.0, 0.0, 0.0], "patch_size": 1.0,
                  "patch_growth": 1.4},
        "lubrication": {"cutoff": 2.0},
    }
    for k, v in kw.items():
        d.setdefault(k, {}).update(v)
    return wallsd.Scene.from_dict(d)


@pytest.mark.parametrize("extra", [{}, {"interparticle": {"F0": 2.0, "tau": 10.0}},
                                   {"spheres": {"forces": [[0.3, -0.2, 0.0], [0, 0, 0], [-0.1, 0.4, 0.0]]}}])
def test_wall_route_equals_stresslet_route(extra):
    # three spheres, two of them close (lubrication, repulsion), applied forces on some: the
    # reciprocal-theorem wall force and the volume-averaged particle stress are two codes for
    # the same identity, so they agree to round-off
    pos = [[3.0, 4.0, 0.0], [5.1, 4.3, 0.0], [8.0, 6.5, 0.0]]
    sc = _cell(pos, 10.0, 12.0, **extra)
    sol = wallsd.solve(sc)
    ob = observables(sc, sol)
    assert ob["eta_wall"] > 1.0
    assert ob["eta_stresslet"] == pytest.approx(ob["eta_wall"], rel=1e-12, abs=1e-12)


def test_set_force_routes_agree():
    pos = [[3.0, 4.0, 0.0], [5.1, 4.3, 0.0]]
    sc = wallsd.Scene.from_dict({
        "spheres": {"positions": pos, "radius": 1.0},
        "walls": {"height": 10.0, "period": 12.0, "shear_stress": 0.2, "patch_size": 1.0, "patch_growth": 1.4},
    })
    sol = wallsd.solve(sc)
    ob = observables(sc, sol)
    assert ob["sigma_xy"] == pytest.approx(0.2, rel=1e-10)
    assert ob["eta_stresslet"] == pytest.approx(ob["eta_wall"], rel=1e-12)


@pytest.mark.parametrize("H", [20.0, 40.0, 80.0])
def test_one_sphere_mid_channel_dilute_limit(H):
    # Einstein for a monolayer slab of thickness 2a: eta_r - 1 = (5/3) phi_A with
    # phi_A = pi a^2 / (L H); the walls raise it by O((a/H)^3) at mid-channel
    L = H
    ps = H / 20  # patches scale with the distance to the walls (measured: ps = H/40 changes < 2e-7)
    sc = wallsd.Scene.from_dict({
        "spheres": {"positions": [[L / 2, H / 2, 0.0]], "radius": 1.0},
        "walls": {"height": H, "period": L, "top_velocity": [1.0, 0.0, 0.0], "patch_size": ps,
                  "patch_growth": 1.4},
    })
    sol = wallsd.solve(sc)
    ob = observables(sc, sol)
    phi = np.pi / (L * H)
    ratio = (ob["eta_wall"] - 1) / phi
    # measured 1.00098, 1.00012, 1.000015 x 5/3 for H = 20, 40, 80: the wall effect ~ (a/H)^3
    assert ratio == pytest.approx(5 / 3, rel=0.2 * (20 / H) ** 3 * 1e-2)
    assert ratio > 5 / 3
    assert ob["eta_stresslet"] == pytest.approx(ob["eta_wall"], rel=1e-12)
    # mid-channel: the sphere moves with the local fluid velocity (symmetry) and N1, N2 vanish
    assert sol.velocities[0, 0] == pytest.approx(0.5, abs=1e-8)
    assert abs(ob["N1"]) < 1e-10 and abs(ob["N2"]) < 1e-10


def test_particle_stress_needs_stresslets():
    sc = _cell([[3.0, 4.0, 0.0]], 10.0, 12.0)
    sol = dataclasses.replace(wallsd.solve(sc), stresslets=None)
    with pytest.raises(ValueError, match="FTS"):
        particle_stress(sc, sol)
