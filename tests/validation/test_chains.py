"""Chains of nearly touching spheres (gap 1e-5 a) move like slender bodies (seed: Brady &
Bossis 1988, fig. 2; Durlofsky, Brady & Bossis 1987).

References: slender-body theory for a straight circular cylinder of half-length l = N a and
radius R0 = a, eps = 1/ln(2l/R0) (wallsd.chains):
* axial translation F = 4 pi mu l U eps (1 + 0.807 eps + 0.829 eps^2) (Batchelor 1970,
  J. Fluid Mech. 44, 419);
* stresslet in a pure strain along the rod, S = (4 pi mu l^3/3) f(eps) (p.E.p)(pp - I/3),
  f = eps (1 + 0.64 eps)/(1 - 1.5 eps) + 1.659 eps^3 (Batchelor 1971, J. Fluid Mech. 46, 813).
SD with lubrication follows the slender-body trend (ratios within 0.7..1.3, settling as N
grows); far-field-only SD does not keep the chain rigid and falls away from it.
"""

import numpy as np
import pytest

import wallsd
from wallsd.experiments.chains import chain_axial_scene, chain_strain_scene, sbt_axial_velocity, sbt_stresslet_xy

GAP = 1e-5


@pytest.fixture(scope="module")
def ratios():
    out = {}
    for n in (5, 10, 20):
        sol = wallsd.solve(chain_axial_scene(n, GAP))
        far = wallsd.solve(chain_axial_scene(n, GAP, lubrication=False))
        usb = sbt_axial_velocity(n, 1.0)
        out[n] = (sol.velocities[:, 0].mean() / usb, far.velocities[:, 0].mean() / usb, sol)
    return out


def test_axial_velocity_follows_slender_body_theory(ratios):
    for n, (r, _, _) in ratios.items():
        assert 0.7 < r < 1.3, (n, r)
    # the trend: the ratio settles (changes less and less with N)
    assert abs(ratios[20][0] - ratios[10][0]) < abs(ratios[10][0] - ratios[5][0])


def test_lubricated_chain_is_rigid(ratios):
    sol = ratios[20][2]
    u = sol.velocities[:, 0]
    assert (u.max() - u.min()) / u.mean() < 1e-2


def test_far_field_only_departs_from_the_trend(ratios):
    """Without lubrication the chain is not rigid and its mean velocity falls away from SBT
    as N grows (the seed's point: pairwise far-field mobilities miss it)."""
    lub = np.array([ratios[n][0] for n in (5, 10, 20)])
    far = np.array([ratios[n][1] for n in (5, 10, 20)])
    assert np.all(np.diff(far) < 0)
    assert abs(far[-1] - 1) > 2 * abs(lub[-1] - 1)


@pytest.fixture(scope="module")
def stress_ratios():
    out = {}
    for n in (5, 10, 20):
        s = wallsd.solve(chain_strain_scene(n, GAP, e_xy=0.5)).stresslets[:, 0, 1].sum()
        sf = wallsd.solve(chain_strain_scene(n, GAP, e_xy=0.5, lubrication=False)).stresslets[:, 0, 1].sum()
        ref = sbt_stresslet_xy(n, 0.5)
        out[n] = (s / ref, sf / ref)
    return out


def test_stresslet_follows_slender_body_theory(stress_ratios):
    for n, (r, _) in stress_ratios.items():
        assert 0.7 < r < 1.3, (n, r)
    assert abs(stress_ratios[20][0] - stress_ratios[10][0]) < abs(stress_ratios[10][0] - stress_ratios[5][0])


def test_far_field_only_loses_the_chain_stresslet(stress_ratios):
    far = [stress_ratios[n][1] for n in (5, 10, 20)]
    assert far[0] > far[1] > far[2] and far[2] < 0.3
