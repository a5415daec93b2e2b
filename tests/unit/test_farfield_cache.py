"""Multiple time stepping: the model's far-field cache (wallsd.model.model.FarFieldCache)."""

import numpy as np

import wallsd


def _model(x, refresh):
    return wallsd.Model(wallsd.Scene.from_dict({
        "spheres": {"positions": x, "radius": 1.0}, "flow": {"shear_rate": 1.0},
        "lubrication": {"cutoff": 2.0}, "numerics": {"far_field_refresh": refresh}}))


X = np.array([[0.0, 0.0, 0.0], [2.3, 0.4, 0.0], [-2.5, -0.6, 0.0]])


def test_refresh_zero_builds_once_per_solve():
    m = _model(X, 0.0)
    for k in range(3):
        m.solve(X + 0.01 * k)
    assert m.far.builds == m.far.calls == 3


def test_reuse_within_the_displacement_and_rebuild_beyond():
    m = _model(X, 0.1)
    s0 = m.solve(X)
    # a common translation does not count (and changes nothing in this flow: along x);
    # a relative move of 0.05 reuses the far field
    s1 = m.solve(X + np.array([1.7, 0.0, 0.0]))
    assert m.far.builds == 1
    assert np.allclose(s1.velocities - s0.velocities, 0.0, atol=1e-12)
    Y = X.copy()
    Y[1, 0] += 0.05
    s2 = m.solve(Y)
    assert m.far.builds == 1
    exact = _model(Y, 0.0).solve(Y)
    err = np.abs(s2.velocities - exact.velocities).max()
    assert 0 < err < 0.05 * np.abs(exact.velocities).max()  # the cost of the reuse: small, not zero
    Y[1, 0] += 0.2
    m.solve(Y)
    assert m.far.builds == 2


def test_state_dict_restores_the_cached_far_field():
    """A checkpoint carries the far-field reference configuration; a new model loaded from it
    gives the same (reused, not rebuilt) answer as the model that wrote it."""
    m = _model(X, 0.1)
    m.solve(X)
    Y = X.copy()
    Y[1, 0] += 0.05
    a = m.solve(Y)
    m2 = _model(X, 0.1)
    m2.load_state_dict(m.state_dict())
    b = m2.solve(Y)
    assert m2.far.builds == 1 and np.array_equal(a.velocities, b.velocities)
    assert _model(X, 0.0).state_dict() == {"far_ref": None}
