"""Runs in the Lees-Edwards sheared box (issue 29 item 2): a sphere crossing the y faces, a dilute
pair passing in simple shear against the unbounded pair, and the exact resume."""

import numpy as np
import pytest

from tests.conftest import assert_split_run_resumes_exactly
from wallsd.dynamics.simulation import Simulation
from wallsd.geometry import PeriodicBox
from wallsd.model.model import Driving
from wallsd.scene import Scene


def test_a_sphere_sedimenting_across_the_y_faces_follows_the_lees_edwards_images():
    """One sphere under a force -F e_y in the box's shear gamma crosses the y face y = 0. The
    reference is integrated here in unwrapped coordinates by classical RK4 (steps of 0.02): the
    velocity of the unwrapped point x is the solve at the Lees-Edwards-wrapped point at strain
    gamma t plus gamma (y - y_wrapped) e_x (an image one layer up moves with gamma Ly). The run's
    wrapped Heun positions must be the reference wrapped at the final strain."""
    L, g, x0 = (9.0, 6.0, 7.0), 0.7, np.array([[2.0, 0.8, 3.0]])
    d = {"spheres": {"positions": x0.tolist(), "forces": [[0.0, -6 * 6 * np.pi, 0.0]]},
         "box": {"lengths": list(L), "shear_rate": g}, "run": {"dt": 0.1, "duration": 1.2, "tolerance": 1e-3}}
    sim = Simulation(Scene.from_dict(d))
    model = sim.model

    def u(x, t):
        w = PeriodicBox(L, g * t).wrap(x)
        return model.solve(w, Driving(strain=g * t)).velocities + np.array([g * (x[0, 1] - w[0, 1]), 0.0, 0.0])

    x, t, h = x0.copy(), 0.0, 0.02
    for _ in range(60):
        k1 = u(x, t)
        k2 = u(x + 0.5 * h * k1, t + 0.5 * h)
        k3 = u(x + 0.5 * h * k2, t + 0.5 * h)
        k4 = u(x + h * k3, t + h)
        x, t = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + h
    assert x[0, 1] < -1.0  # crossed y = 0
    sim.run()
    assert sim.state.time == pytest.approx(1.2)
    want = PeriodicBox(L, g * 1.2).wrap(x)
    assert np.abs(sim.state.positions - want).max() < 1e-4


def _pair_run(box_length, duration):
    """The relative vector x2 - x1 after ``duration`` of two force-free spheres passing in simple
    shear, in a box of side ``box_length`` (the pair straddling the y face) or unbounded (None)."""
    r1 = np.array([0.0, 0.0, 0.0])
    r2 = np.array([-6.0, 2.0, 0.8])
    c = np.array([3.0, -0.9, 4.0])
    d = {"spheres": {"positions": [(c + r1).tolist(), (c + r2).tolist()]},
         "run": {"dt": 0.1, "duration": duration, "integrator": "euler"}}
    if box_length is None:
        d["flow"] = {"shear_rate": 1.0}
    else:
        d["box"] = {"lengths": [box_length] * 3, "shear_rate": 1.0}
    sim = Simulation(Scene.from_dict(d))
    sim.run()
    x = sim.state.positions
    rel = x[1] - x[0]
    return rel if box_length is None else sim.model.box.minimum_image(rel)


def test_a_dilute_pair_in_the_sheared_box_passes_like_the_unbounded_pair():
    """Far-field (FTS) pair in shear (forward Euler, dt = 0.1 a/(gamma a), the same steps in the
    box and unbounded, so that the difference is the box's): the box's relative trajectory tends to
    the unbounded one at least as fast as (a/L)^3. Measured |difference| of the relative vector
    after t = 6 (the pair passed, x from -6 to +6): 2.0e-3 a at L = 24, 1.3e-4 a at L = 36,
    2.2e-5 a at L = 48 (L^-6.5; with Heun at tolerance 1e-7: 2.2e-3, 2.2e-4, 3.0e-5)."""
    free = _pair_run(None, 6.0)
    assert free[0] > 5.0  # it passed
    diff = {L: float(np.linalg.norm(_pair_run(L, 6.0) - free)) for L in (24.0, 48.0)}
    assert diff[48.0] < 1e-4 and diff[24.0] / diff[48.0] > 8.0, diff


def test_a_sheared_box_run_resumes_bit_for_bit(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    scene = """
name = "sheared"
[spheres]
positions = [[1.0, 0.5, 1.0], [3.5, 6.3, 1.4], [5.0, 4.0, 6.0]]
forces = [[0.0, -150.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
radius = 1.0
[box]
lengths = [8.0, 7.0, 8.0]
shear_rate = 1.0
[interparticle]
F0 = 1.0
tau = 50.0
[numerics]
far_field_refresh = 0.05
[run]
dt = 0.05
steps = 10
output = "box.h5"
"""
    full, resumed = assert_split_run_resumes_exactly(tmp_path, scene, "box.h5")  # far_field_refresh: ignored
    import h5py

    with h5py.File(full) as f:
        y = f["frames/positions"][:, 0, 1]
        assert (np.diff(y) > 0).any()  # sphere 0 crossed the y face (y jumps up by Ly)


@pytest.mark.parametrize("strain", [0.5, 2.5, -1.5])
def test_a_step_across_the_offset_wrap_keeps_each_image(strain):
    """The reduced Lees-Edwards offset jumps from +Lx/2 to -Lx/2 at gamma_t Ly = (k + 1/2) Lx; a
    step that straddles that strain must follow each pair's image continuously (regression: the
    reduced lattice's integers named an image Lx away, so a close pair across the y faces "touched"
    on its swept path and the run stalled at the wrap, issue 29). Reference: the minimum image of
    the new box, which is the same image for a pair this close."""
    from wallsd.dynamics.integrate import _swept_overlap

    L = 10.0
    b0, b1 = PeriodicBox((L, L, L), strain - 1e-9), PeriodicBox((L, L, L), strain + 1e-9)
    assert abs(b0.offset - b1.offset) > 0.99 * L  # the representation wraps here
    x_old = np.array([[5.0, 9.0, 5.0], [5.0 - b0.offset, 1.0 + 1e-6, 5.0]])  # 1e-6 apart across the y faces
    raw = x_old[1] - x_old[0]
    d0 = b0.minimum_image(raw)
    assert 0 < np.linalg.norm(d0) - 2.0 < 2e-6
    got = b0.same_image(d0[None], raw[None], raw[None], b1)[0]
    assert np.allclose(got, b1.minimum_image(raw), atol=1e-12)
    x_new = x_old + np.array([[0.0, 0.0, 0.0], [1e-12, 0.0, 0.0]])
    assert _swept_overlap(x_old, x_new, np.ones(2), cell=b1, cell_old=b0) is None
