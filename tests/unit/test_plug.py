"""Plug-flow observables (wallsd/analysis/plug.py): the middle-half shear rate and the wall
slips, on synthetic profiles with known answers and on tracers in the engine's Couette flow."""

import numpy as np
import pytest

import wallsd
from wallsd.analysis.plug import plug_observables
from wallsd.analysis.rheology import observables

H = 10.0


def cloud(n=40, seed=0):
    rng = np.random.default_rng(seed)
    y = np.concatenate([[1.2, 1.5, H - 1.3, H - 1.6], rng.uniform(1.1, H - 1.1, n)])
    return np.c_[rng.uniform(0, 10, len(y)), y, np.zeros(len(y))]


def test_couette_profile_gives_one_and_the_layers_their_couette_slip():
    x = cloud()
    ub, ut = 0.3, 1.8
    u = np.c_[ub + (ut - ub) * x[:, 1] / H, np.zeros((len(x), 2))]
    p = plug_observables(x, u, 1.0, H, ub, ut)
    assert p["plug_shear_rate"] == pytest.approx(1.0, abs=1e-12)
    bot, top = x[:, 1] < 2.0, x[:, 1] > H - 2.0
    assert p["slip_bottom"] == pytest.approx(x[bot, 1].mean() / H, rel=1e-12)
    assert p["slip_top"] == pytest.approx(1 - x[top, 1].mean() / H, rel=1e-12)


def test_a_plug_gives_zero_and_half_slip_at_each_wall():
    x = cloud(seed=1)
    u = np.c_[np.full(len(x), 0.5), np.zeros((len(x), 2))]
    p = plug_observables(x, u, 1.0, H, 0.0, 1.0)
    assert p["plug_shear_rate"] == pytest.approx(0.0, abs=1e-12)
    assert p["slip_bottom"] == pytest.approx(0.5) and p["slip_top"] == pytest.approx(0.5)


def test_undefined_cases_are_nan():
    x = np.array([[1.0, 1.5, 0.0], [2.0, 5.0, 0.0]])  # one sphere in the middle half, none at the top
    u = np.zeros((2, 3))
    p = plug_observables(x, u, 1.0, H, 0.0, 1.0)
    assert np.isnan(p["plug_shear_rate"]) and np.isnan(p["slip_top"]) and p["slip_bottom"] == 0.0
    assert all(np.isnan(v) for v in plug_observables(x, u, 1.0, H, 1.0, 1.0).values())  # walls at rest


def test_tracers_in_the_engine_follow_the_couette_profile():
    ys = [0.0015, 3.0, 4.2, 5.1, 6.4, 9.9985]
    sc = wallsd.Scene.from_dict({"spheres": {"positions": [[1.0 + k, y, 0.0] for k, y in enumerate(ys)], "radius": 1e-3},
                                 "walls": {"height": H, "period": H, "top_velocity": [1.0, 0.0, 0.0],
                                           "patch_size": 2.0, "patch_growth": 1.6}})
    model = wallsd.Model(sc)
    ob = observables(model, model.solve())
    assert ob["plug_shear_rate"] == pytest.approx(1.0, abs=1e-6)
    assert ob["slip_bottom"] == pytest.approx(0.0015 / H, abs=1e-6)
    assert ob["slip_top"] == pytest.approx(1 - 9.9985 / H, abs=1e-6)
