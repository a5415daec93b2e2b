"""Random start configurations (wallsd.experiments.packings.random_monolayer)."""

import math

import numpy as np
import pytest

from wallsd.experiments.packings import CLUSTER_FRACTIONS, HEX_PACKING, cluster_monolayer, random_monolayer
from wallsd.errors import SceneError


def brute_force_gaps(pos, radii, L):
    """Smallest surface gap over every pair and every periodic image (n = -2..2), self images
    included: independent of the minimum-image code under test."""
    best = math.inf
    for shift in (-2, -1, 0, 1, 2):
        d = pos[None, :, :2] + np.array([shift * L, 0.0]) - pos[:, None, :2]
        g = np.linalg.norm(d, axis=-1) - radii[None, :] - radii[:, None]
        if shift == 0:
            np.fill_diagonal(g, np.inf)
        best = min(best, float(g.min()))
    return best


def check_config(pos, radii, L, H, n, min_gap, wall_gap):
    assert pos.shape == (n, 3) and radii.shape == (n,)
    assert np.all(pos[:, 2] == 0.0)
    assert np.all(pos[:, 0] >= 0.0) and np.all(pos[:, 0] < L)
    gap = brute_force_gaps(pos, radii, L)
    assert gap >= min_gap and gap > 0.0
    assert np.all(pos[:, 1] - radii >= wall_gap)
    assert np.all(H - pos[:, 1] - radii >= wall_gap)


@pytest.mark.parametrize("n,phi,H", [(25, 0.4, 14.0), (49, 0.6, 19.6), (25, 0.7, 14.0), (49, 0.7, 19.6),
                                     (25, 0.7, 19.6), (36, 0.7, 10.0)])
def test_valid_and_fraction_exact(n, phi, H):
    pos, radii, L = random_monolayer(n, phi, H, seed=3)
    check_config(pos, radii, L, H, n, 1e-2, 1e-2)
    assert abs(np.sum(np.pi * radii**2) / (L * H) - phi) < 1e-12


def test_dense_over_many_seeds():
    """phi_area = 0.7 must not depend on a lucky seed."""
    for seed in range(15):
        pos, radii, L = random_monolayer(25, 0.7, 19.6, seed=seed, mc_sweeps=0)
        check_config(pos, radii, L, 19.6, 25, 1e-2, 1e-2)


def test_larger_gaps_respected():
    pos, radii, L = random_monolayer(40, 0.6, 14.0, min_gap=0.2, wall_gap=0.3, seed=1)
    check_config(pos, radii, L, 14.0, 40, 0.2, 0.3)


def test_zero_gaps_still_strictly_apart():
    pos, radii, L = random_monolayer(30, 0.7, 12.0, min_gap=0.0, wall_gap=0.0, seed=2)
    check_config(pos, radii, L, 12.0, 30, 0.0, 0.0)
    assert np.all(pos[:, 1] - radii > 0) and np.all(12.0 - pos[:, 1] - radii > 0)


def test_deterministic_per_seed():
    a = random_monolayer(30, 0.65, 14.0, seed=7)
    b = random_monolayer(30, 0.65, 14.0, seed=7)
    c = random_monolayer(30, 0.65, 14.0, seed=8)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]) and a[2] == b[2]
    assert not np.allclose(a[0], c[0])


def test_monte_carlo_removes_contact_excess():
    """The relaxation leaves many pairs at exactly the contact distance; the hard-disk sweeps
    spread them out (fewer pairs within 0.003 of min_gap)."""

    def near_contacts(sweeps):
        total = 0
        for seed in range(4):
            pos, radii, L = random_monolayer(49, 0.7, 19.6, seed=seed, mc_sweeps=sweeps)
            d = pos[None, :, :2] - pos[:, None, :2]
            d[..., 0] -= L * np.round(d[..., 0] / L)
            g = np.linalg.norm(d, axis=-1) - 2.0
            total += int(np.sum(np.triu(g < 0.013, 1)))
        return total

    assert near_contacts(50) < 0.7 * near_contacts(0)


def test_polydisperse_and_radius_array():
    pos, radii, L = random_monolayer(40, 0.6, 16.0, polydisperse=(1.5, 0.25), seed=4)
    assert np.sum(radii == 1.5) == 10 and np.sum(radii == 1.0) == 30
    check_config(pos, radii, L, 16.0, 40, 1e-2, 1e-2)
    assert abs(np.sum(np.pi * radii**2) / (L * 16.0) - 0.6) < 1e-12
    r = np.linspace(0.8, 1.2, 20)
    pos, radii, L = random_monolayer(20, 0.5, 12.0, radius=r, seed=5)
    assert np.array_equal(radii, r)
    check_config(pos, radii, L, 12.0, 20, 1e-2, 1e-2)


def test_given_period():
    L = 20.0
    pos, radii, L2 = random_monolayer(30, None, 12.0, period=L, seed=0)
    assert L2 == L
    check_config(pos, radii, L, 12.0, 30, 1e-2, 1e-2)
    phi = 30 * np.pi / (L * 12.0)
    random_monolayer(30, phi, 12.0, period=L, seed=0)  # consistent: accepted
    with pytest.raises(SceneError, match="disagrees"):
        random_monolayer(30, 0.5, 12.0, period=L)


def test_infeasible_requests():
    with pytest.raises(SceneError, match="close packing"):
        random_monolayer(49, 0.95, 19.6)
    with pytest.raises(SceneError, match="close packing"):  # below HEX only without the gap
        random_monolayer(49, HEX_PACKING - 1e-3, 19.6, min_gap=0.05)
    with pytest.raises(SceneError, match="could not reach phi_area = 0.86"):
        random_monolayer(25, 0.86, 14.0)  # below HEX_PACKING, but far above jamming
    with pytest.raises(SceneError, match="no room"):
        random_monolayer(10, 0.3, 2.01)
    with pytest.raises(SceneError, match="period L"):
        random_monolayer(4, 0.7, 19.6)  # L = 0.92 a: a sphere would meet its own image
    with pytest.raises(SceneError, match="n: expected"):
        random_monolayer(0, 0.5, 10.0)
    with pytest.raises(SceneError, match="phi_area or period"):
        random_monolayer(10, None, 10.0)
    with pytest.raises(SceneError, match="polydisperse"):
        random_monolayer(10, 0.3, 10.0, polydisperse=(1.5,))


# ----------------------------------------------------------------------------- cluster start


@pytest.mark.parametrize("n, phi, H", [(21, 0.5, 11.44), (25, 0.6, 11.44), (61, 0.5, 19.6)])
def test_cluster_start_is_compact_and_valid(n, phi, H):
    """The compact-cluster start (issue 18): valid gaps, the requested overall fraction, and the
    spheres packed at about CLUSTER_FRACTIONS[0] in a patch centred in the cell, so that the
    occupied box is smaller than the cell and the local fraction above the overall one."""
    pos, radii, L = cluster_monolayer(n, phi, H, min_gap=0.05, wall_gap=0.05, seed=2)
    check_config(pos, radii, L, H, n, 0.05, 0.05)
    assert math.pi * np.sum(radii**2) / (L * H) == pytest.approx(phi, rel=1e-12)
    x, y = pos[:, 0], pos[:, 1]
    box = (np.ptp(x) + 2) * (np.ptp(y) + 2)           # bounding box of the discs
    local = math.pi * np.sum(radii**2) / box
    assert phi < local <= CLUSTER_FRACTIONS[0] + 0.05
    # centred: the empty margins on either side agree (within a sphere diameter)
    assert abs((y.min() - 1) - (H - 1 - y.max())) < 2.0
    assert abs((x.min() - 1) - (L - 1 - x.max())) < 2.0


def test_cluster_start_of_a_dense_cell_is_the_whole_cell():
    """At phi_A above the cluster fraction the cluster fills the cell (a random start)."""
    pos, radii, L = cluster_monolayer(31, 0.75, 11.44, min_gap=0.05, wall_gap=0.05, seed=1)
    check_config(pos, radii, L, 11.44, 31, 0.05, 0.05)
    assert np.ptp(pos[:, 1]) > 11.44 - 2 - 0.5


def test_couette_cell_start_and_repulsion_choices():
    from wallsd.experiments.couette import couette_cell

    rand = np.asarray(couette_cell(25, 0.6, height=11.44, seed=3).spheres.positions)
    clus = couette_cell(25, 0.6, height=11.44, seed=3, start="cluster", repulsion="none")
    assert np.ptp(np.asarray(clus.spheres.positions)[:, 1]) < np.ptp(rand[:, 1]) - 1.0
    assert clus.interparticle is None
    with pytest.raises(SceneError, match="start must be one of"):
        couette_cell(25, 0.6, height=11.44, start="lattice")
    with pytest.raises(SceneError, match="repulsion must be"):
        couette_cell(25, 0.6, height=11.44, repulsion="soft")
