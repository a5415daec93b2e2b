"""The model layer: a scene built once, solved at many configurations (wallsd.model.model)."""

import numpy as np
import pytest

import wallsd
from wallsd.errors import OverlapError, SceneError
from wallsd.model.model import Driving

CELL = {
    "spheres": {"positions": [[3.0, 2.5, 0.0], [7.0, 5.5, 0.0]], "radius": 1.0},
    "walls": {"height": 9.0, "period": 10.0, "top_velocity": [1.0, 0.0, 0.0], "patch_size": 1.5,
              "patch_growth": 1.6},
    "lubrication": {"cutoff": 2.0},
    "interparticle": {"F0": 0.5, "tau": 20.0},
}


def _scene(positions=None, **walls):
    d = {k: (dict(v) if isinstance(v, dict) else v) for k, v in CELL.items()}
    if positions is not None:
        d["spheres"] = dict(d["spheres"], positions=np.asarray(positions).tolist())
    d["walls"] = dict(d["walls"], **walls)
    return wallsd.Scene.from_dict(d)


def test_one_model_many_configurations_equals_one_scene_each():
    """model.solve(x) is the solve of the scene with its spheres at x (to round-off: the same
    arithmetic), and the walls are built once and kept."""
    m = wallsd.Model(_scene())
    walls = m.walls
    rng = np.random.default_rng(3)
    for _ in range(3):
        x = np.array(CELL["spheres"]["positions"]) + rng.normal(scale=0.3, size=(2, 3)) * [1, 1, 0]
        a = m.solve(x)
        b = wallsd.solve(_scene(x))
        for f in ("velocities", "angular_velocities", "stresslets", "forces", "wall_forces"):
            assert np.allclose(getattr(a, f), getattr(b, f), rtol=1e-13, atol=1e-14, equal_nan=True), f
        assert np.array_equal(a.positions, x)
        assert m.walls is walls
    assert m.far.builds == 3


def test_driving_per_solve_equals_the_scene_that_sets_it():
    m = wallsd.Model(_scene())
    a = m.solve(driving=Driving(top_velocity=(2.5, 0.0, 0.0)))
    b = wallsd.solve(_scene(top_velocity=[2.5, 0.0, 0.0]))
    assert np.allclose(a.velocities, b.velocities, rtol=1e-13, atol=1e-14)
    # set force through a Driving: the wall speed found gives back the stress (Couette + excess)
    s = m.solve(driving=Driving(shear_stress=0.2))
    U = s.wall_velocities[1, 0]
    back = m.solve(driving=Driving(top_velocity=(U, 0.0, 0.0)))
    L, W, H = 10.0, 2.0, 9.0
    assert U / H + back.wall_forces[1, 0] / (L * W) == pytest.approx(0.2, rel=1e-10)


@pytest.mark.parametrize("bad, err, match", [
    ([[3.0, 2.5, 0.0], [4.5, 2.5, 0.0]], OverlapError, "spheres 0 and 1 touch or overlap"),
    ([[3.0, 0.5, 0.0], [7.0, 5.5, 0.0]], OverlapError, "sphere 0 .* touches or crosses the bottom"),
    ([[0.3, 2.5, 0.0], [9.6, 2.5, 0.0]], OverlapError, "spheres 0 and 1 touch or overlap"),  # across x = 0 / L
    ([[3.0, 2.5, np.nan], [7.0, 5.5, 0.0]], SceneError, "entry \\(0, 2\\) is nan"),
    ([[3.0, 2.5, 0.0]], SceneError, "expected shape \\(2, 3\\), got \\(1, 3\\)"),
    ([[3.0, 2.5, 0.0], [7.0, 5.5, 80.0]], SceneError, "beyond the wall near region"),
])
def test_bad_configurations_are_rejected_at_the_boundary(bad, err, match):
    m = wallsd.Model(_scene())
    with pytest.raises(err, match=match):
        m.solve(np.array(bad, float))


def test_timings_belong_to_the_model():
    a, b = wallsd.Model(_scene()), wallsd.Model(_scene())
    a.solve()
    assert a.timings.get("far_field", 0) > 0 and "solve" in a.timings
    assert not b.timings


def test_counted_slab_is_the_spheres_z_extent_and_scales_the_excess_stress():
    """Issue 26: a 3D layer between walls is counted over its own thickness, not a monolayer's
    2a. Without ``[walls] slab`` the model counts W = max(z + a) - min(z - a) of the start (2 a_max
    for a monolayer, as before); the wall route's eta_r - 1 is the excess wall force over L W, so
    it equals that of the same scene with that slab given, and doubling W halves it."""
    from wallsd.analysis.rheology import observables

    mono = wallsd.Model(_scene())
    assert mono.slab == pytest.approx(2.0, abs=1e-15)
    x3 = [[3.0, 2.5, -1.5], [7.0, 5.5, 1.0]]
    m3 = wallsd.Model(_scene(x3))
    assert m3.slab == pytest.approx((1.0 + 1.0) - (-1.5 - 1.0), abs=1e-15)  # 4.5
    assert "slab W = 4.5" in str(m3.plan)
    sol = m3.solve(np.array(x3))
    eta = observables(m3, sol)["eta_wall"]
    m_given = wallsd.Model(_scene(x3, slab=4.5))
    m_double = wallsd.Model(_scene(x3, slab=9.0))
    eta_given = observables(m_given, m_given.solve(np.array(x3)))["eta_wall"]
    eta_double = observables(m_double, m_double.solve(np.array(x3)))["eta_wall"]
    assert eta > 1.0
    assert eta_given == pytest.approx(eta, rel=1e-12)
    assert eta_double - 1.0 == pytest.approx(0.5 * (eta - 1.0), rel=1e-12)


def test_plan_time_estimate_ranks_a_3d_slab_above_the_monolayer():
    """Issue 26: `wallsd plan` estimated less work for a 30-sphere 3D slab on the dense route than
    for the 49-sphere monolayer default run, whose steps are ~8 times cheaper (measured,
    benchmarks/plan_estimate.py: 0.21 against 0.026 CPU s per step then, 0.21 against 0.0084 on 2026-12-25). The estimate per step must
    rank them so, and a build at every solve (refresh 0) must cost more than multiple time stepping."""
    from dataclasses import replace

    from wallsd.experiments.couette import default_scene

    mono = default_scene()
    rng = np.random.default_rng(3)
    pos = []
    while len(pos) < 30:
        p = np.array([rng.uniform(0, 14.0), rng.uniform(1.1, 12.9), rng.uniform(-2.1, 2.1)])
        if all(np.linalg.norm([(p[0] - q[0] + 7.0) % 14.0 - 7.0, p[1] - q[1], p[2] - q[2]]) > 2.1 for q in pos):
            pos.append(p)
    slab = wallsd.Scene.from_dict({
        "spheres": {"positions": np.array(pos).tolist(), "radius": 1.0},
        "walls": {"height": 14.0, "period": 14.0, "top_velocity": [1.0, 0.0, 0.0], "patch_size": 1.0,
                  "patch_growth": 1.4},
        "lubrication": {}, "numerics": {"far_field_refresh": 0.1}, "run": {"dt": 1.0}})  # the default run's dt
    e_mono, e_slab = wallsd.make_plan(mono).est_seconds, wallsd.make_plan(slab).est_seconds
    assert e_slab["step"] > 4 * e_mono["step"]
    assert "per step" in str(wallsd.make_plan(slab)) and "MiB" in str(wallsd.make_plan(slab))
    every = mono.replace(numerics=replace(mono.numerics, far_field_refresh=0.0))
    assert wallsd.make_plan(every).est_seconds["step"] > e_mono["step"]
