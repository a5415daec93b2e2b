"""Time reversibility of Stokes flow: shear forward, then backward by the same strain, and every
sphere returns to its start (no repulsion, so the equations of motion are exactly reversible;
what is left is the time-integration error, which the tolerance controls)."""

import dataclasses

import numpy as np

from wallsd.experiments.couette import couette_cell
from wallsd.dynamics.simulation import Simulation


def test_forward_then_backward_shear_returns_every_sphere():
    # phi_A = 0.2 monolayer, 5 strain units each way (t = 5 H / dU), lubrication with the walls on
    H = 8.0
    sc = couette_cell(4, 0.2, height=H, seed=11, duration=5 * H, dt=1.0, tolerance=1e-4, patch_size=2.0,
                      patch_growth=1.6, min_gap=0.3, wall_gap=0.3)
    fwd = Simulation(sc).run()
    moved = np.abs(fwd.positions - sc.spheres.positions).max()
    back = sc.replace(walls=dataclasses.replace(sc.walls, top_velocity=-np.asarray(sc.walls.top_velocity)),
                      spheres=dataclasses.replace(sc.spheres, positions=fwd.positions))
    end = Simulation(back).run()
    d = end.positions - sc.spheres.positions
    L = float(sc.walls.period)
    d[:, 0] -= L * np.round(d[:, 0] / L)
    assert moved > 1.0  # the spheres did move (by several radii)
    # measured 6.3e-4 a with tolerance 1e-4 a per step (4e-6 a with 1e-5: the error is the
    # integrator's, and it shrinks with the tolerance)
    assert np.abs(d).max() < 1.5e-3
