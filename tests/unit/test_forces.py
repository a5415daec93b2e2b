"""The Brady & Bossis (1985) repulsion F0 tau exp(-tau xi)/(1 - exp(-tau xi))."""

import numpy as np
import pytest

from wallsd.errors import OverlapError
from wallsd.forces import repulsion_forces


def test_pair_force_formula_and_newton_third_law():
    F0, tau = 2.0, 50.0
    pos = np.array([[0.0, 0, 0], [2.02, 0.0, 0.0], [10.0, 0, 0]])
    radii = np.ones(3)
    f = repulsion_forces(pos, radii, F0, tau)
    xi = 0.02
    mag = F0 * tau * np.exp(-tau * xi) / (1 - np.exp(-tau * xi))
    assert f[1, 0] == pytest.approx(mag, rel=1e-13)
    assert f[0, 0] == pytest.approx(-mag, rel=1e-13)
    assert np.allclose(f.sum(0), 0, atol=1e-12)
    assert np.all(f[2] == 0)


def test_unequal_radii_scaled_gap():
    pos = np.array([[0.0, 0, 0], [0, 3.1, 0]])
    radii = np.array([1.0, 2.0])
    f = repulsion_forces(pos, radii, 1.0, 10.0)
    xi = 0.1 / 1.5
    assert f[1, 1] == pytest.approx(10 * np.exp(-10 * xi) / (1 - np.exp(-10 * xi)), rel=1e-13)


def test_overlap_is_an_error():
    with pytest.raises(OverlapError, match="spheres 0 and 1"):
        repulsion_forces(np.array([[0.0, 0, 0], [1.9, 0, 0]]), np.ones(2), 1.0, 10.0)


def test_wall_repulsion_pushes_away_from_each_wall():
    from wallsd.forces import wall_repulsion_forces

    x = np.array([[1.0, 1.01, 0.0], [2.0, 8.98, 0.0], [5.0, 5.0, 0.0]])
    f, fb, ft = wall_repulsion_forces(x, np.ones(3), 10.0, 1.0, 100.0)
    xi = 0.01
    assert f[0, 1] == pytest.approx(100 * np.exp(-100 * xi) / (1 - np.exp(-100 * xi)), rel=1e-12)
    assert f[1, 1] == pytest.approx(-100 * np.exp(-2.0) / (1 - np.exp(-2.0)), rel=1e-12)
    assert f[2, 1] == 0.0 and np.all(f[:, [0, 2]] == 0)
    assert fb[1] == 0 and ft[0] == 0
