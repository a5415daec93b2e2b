"""Multiple time stepping: the far-field cache (wallsd.model.solve.FarFieldCache)."""

import numpy as np

import wallsd
from wallsd.model.solve import FarFieldCache


def _scene(x):
    return wallsd.Scene.from_dict({"spheres": {"positions": x, "radius": 1.0}, "flow": {"shear_rate": 1.0},
                                   "lubrication": {"cutoff": 2.0}})


X = np.array([[0.0, 0.0, 0.0], [2.3, 0.4, 0.0], [-2.5, -0.6, 0.0]])


def test_refresh_zero_builds_once_per_solve():
    far = FarFieldCache(0.0)
    for k in range(3):
        wallsd.solve(_scene(X + 0.01 * k), far=far)
    assert far.builds == far.calls == 3


def test_reuse_within_the_displacement_and_rebuild_beyond():
    far = FarFieldCache(0.1)
    s0 = wallsd.solve(_scene(X), far=far)
    # a common translation does not count (and changes nothing in this flow: along x);
    # a relative move of 0.05 reuses the far field
    s1 = wallsd.solve(_scene(X + np.array([1.7, 0.0, 0.0])), far=far)
    assert far.builds == 1
    assert np.allclose(s1.velocities - s0.velocities, 0.0, atol=1e-12)
    Y = X.copy()
    Y[1, 0] += 0.05
    s2 = wallsd.solve(_scene(Y), far=far)
    assert far.builds == 1
    exact = wallsd.solve(_scene(Y))
    err = np.abs(s2.velocities - exact.velocities).max()
    assert 0 < err < 0.05 * np.abs(exact.velocities).max()  # the cost of the reuse: small, not zero
    Y[1, 0] += 0.2
    wallsd.solve(_scene(Y), far=far)
    assert far.builds == 2
