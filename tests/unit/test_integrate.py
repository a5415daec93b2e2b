"""The overlap policy of the Euler step (wallsd.integrate), on synthetic velocity fields."""

import numpy as np
import pytest

from wallsd.errors import OverlapError
from wallsd.dynamics.integrate import GAP_FLOOR, State, euler_step


def closing(k):
    """Two unit spheres on the x axis approaching at a relative speed k * gap (lubrication-like)."""
    def vel(x, t=None):
        gap = np.linalg.norm(x[1] - x[0]) - 2.0
        v = np.zeros_like(x)
        v[0, 0] = 0.5 * k * gap
        v[1, 0] = -0.5 * k * gap
        return v
    return vel


def test_full_step_accepted_when_safe():
    x0 = np.array([[0.0, 0, 0], [2.5, 0, 0]])
    vel = closing(1.0)
    new, U0 = euler_step(vel, State(x0), np.ones(2), 0.1)
    assert np.allclose(new.positions, x0 + 0.1 * vel(x0))
    assert new.time == pytest.approx(0.1) and new.step == 1


def test_overshooting_step_is_split_and_time_still_advances_by_dt():
    """k dt = 1.5: a full Euler step would cross contact (gap (1 - 1.5) < 0); two half steps
    give gap (1 - 0.75)^2 > 0 and are accepted."""
    x0 = np.array([[0.0, 0, 0], [2.4, 0, 0]])
    vel = closing(15.0)
    dt = 0.1
    new, _ = euler_step(vel, State(x0, 1.0, 3), np.ones(2), dt)
    half = x0 + dt / 2 * vel(x0)
    expect = half + dt / 2 * vel(half)
    assert np.allclose(new.positions, expect, atol=1e-14)
    assert new.time == pytest.approx(1.0 + dt) and new.step == 4
    gap = np.linalg.norm(new.positions[1] - new.positions[0]) - 2
    assert gap == pytest.approx(0.4 * 0.25**2, rel=1e-12)


def test_rapid_shrink_is_resolved():
    """k dt = 0.95 keeps the gap positive (0.05 of its value) but shrinks it 20-fold: rejected and
    split until each sub-step shrinks it less than 10-fold."""
    x0 = np.array([[0.0, 0, 0], [2.4, 0, 0]])
    new, _ = euler_step(closing(9.5), State(x0), np.ones(2), 0.1)
    gap = np.linalg.norm(new.positions[1] - new.positions[0]) - 2
    assert gap == pytest.approx(0.4 * (1 - 0.95 / 2) ** 2, rel=1e-12)


def test_unresolvable_step_names_the_pair():
    x0 = np.array([[0.0, 0, 0], [2.2, 0, 0], [9.0, 0, 0]])

    def crash(x, t=None):
        v = np.zeros_like(x)
        v[0, 0], v[1, 0] = 1e6, -1e6
        return v

    with pytest.raises(OverlapError, match="spheres 0 and 1") as exc:
        euler_step(crash, State(x0), np.ones(3), 1.0, advice="reduce dt")
    assert "reduce dt" in str(exc.value)
    assert GAP_FLOOR > 0
