"""A stiff run: a dense monolayer (phi_A = 0.6) with the short-range repulsion tau = 227
(Brady & Bossis 1988) and lubrication with spheres and walls, sheared for one strain unit: no
overlap, no wall contact, no NaN, and the two viscosity routes agree at every step."""

import numpy as np

from wallsd.experiments.couette import couette_cell, shear
from wallsd.forces import near_pairs


def test_dense_repulsive_run_has_no_overlap_and_no_nan():
    sc = couette_cell(16, 0.6, height=10.0, seed=3, duration=10.0, dt=0.25, repulsion=(1.0, 227.0),
                      patch_size=1.5, patch_growth=1.5)
    res = shear(sc)
    a = res.arrays()
    assert a["time"][-1] == 10.0
    for k in ("eta_wall", "eta_stresslet", "N1", "N2", "wall_normal_stress", "positions", "velocities"):
        assert np.all(np.isfinite(a[k])), k
    H, L, r = float(sc.walls.height), float(sc.walls.period), sc.spheres.radii
    for x in a["positions"]:
        *_, xi = near_pairs(x, r, 1.0, L)
        assert xi.min() > 0
        assert (x[:, 1] - r).min() > 0 and (H - x[:, 1] - r).min() > 0
    assert np.abs(a["eta_wall"] - a["eta_stresslet"]).max() <= 1e-10 * a["eta_wall"].max()
    assert a["eta_wall"].min() > 1.5  # a dense monolayer is several times more viscous than the solvent
