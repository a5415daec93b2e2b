"""Each numerical preset meets the static errors it claims (wallsd.scene.PRESET_CLAIMS, measured
by benchmarks/report.py). References: Swan & Brady 2010 (two-wall far field at mid-channel,
H = 10 a: 6 pi mu a M_normal = 1 - 2.90314/H + 6.32610/H^3 - 7.06805/H^5) and, for the image
sums, the same computation with 8 explicit images before the Gauss tail (the sums are exact since
issue 16, so the claim is 1e-10 for every preset). The dynamic eta_r claim is measured by the report (a converged reference run takes minutes)."""

import numpy as np
import pytest

import wallsd
from wallsd.scene import PRESET_CLAIMS, PRESETS


@pytest.mark.parametrize("preset", list(PRESETS))
def test_preset_meets_its_mid_channel_claim(preset):
    H, L = 10.0, 20.0
    nor = 1 - 2.90314 / H + 6.32610 / H**3 - 7.06805 / H**5
    sc = wallsd.Scene.from_dict({"spheres": {"positions": [[L / 2, H / 2, 0.0]], "radius": 1.0},
                                 "walls": {"height": H, "period": L},
                                 "numerics": {"preset": preset, "symmetry": "monolayer"}})
    M = wallsd.grand_mobility(sc).matrix
    assert abs(6 * np.pi * M[1, 1] / nor - 1) <= PRESET_CLAIMS[preset]["mid_channel_normal"]


def _forced(preset, images=None):
    w = {"height": 10.0, "period": 10.0}
    if images is not None:
        w["images"] = images
    return wallsd.Scene.from_dict({
        "spheres": {"positions": [[5.0, 3.0, 0.0]], "radius": 1.0, "forces": [[1.0, 0.0, 0.0]]},
        "walls": w, "numerics": {"preset": preset},
    })


@pytest.mark.parametrize("preset", list(PRESETS))
def test_preset_meets_its_image_count_claim(preset):
    u = wallsd.solve(_forced(preset)).velocities[0, 0]
    ref = wallsd.solve(_forced(preset, images=8)).velocities[0, 0]  # same patches, 8 explicit images
    assert abs(u / ref - 1) <= PRESET_CLAIMS[preset]["images"]


def test_explicit_keys_win_over_the_preset():
    sc = _forced("fast", images=3)
    assert sc.walls.images == 3 and sc.walls.patch_size == PRESETS["fast"]["walls"]["patch_size"]
    assert sc.numerics.far_field_refresh == PRESETS["fast"]["numerics"]["far_field_refresh"]
