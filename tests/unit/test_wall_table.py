"""The tabulated wall correction of monolayers (wallsd.walls.table, issue 16 item 3).

Reference: the dense route (`wall_corrected_mobility`, assembled couplings and eliminated
patches) averaged over 16 common shifts of the configuration within one patch column, which is
what the table represents (the phase average over the pair's position relative to the columns)."""

from __future__ import annotations

import numpy as np
import pytest

import wallsd
from wallsd.dofs import DofMap
from wallsd.errors import SceneError
from wallsd.walls.slit import graded_walls, wall_corrected_mobility
from wallsd.walls.table import TabulatedWalls, tabulated_mobility

H, L = 8.0, 6.0


@pytest.fixture(scope="module")
def walls():
    return graded_walls(H, L, 2 * H, 0.75, 1.5)  # 8 columns of 0.75


def _phase_average(pos, rad, d, walls, shifts=16):
    h = L / walls.columns.n
    out = 0.0
    for s in range(shifts):
        moved = pos.copy()
        moved[:, 0] = (moved[:, 0] + s * h / shifts) % L
        out = out + wall_corrected_mobility(moved, rad, d, walls) / shifts
    return out


POS = np.array([[0.4, 1.2, 0.0], [2.9, 4.2, 0.0], [4.7, 6.7, 0.0], [1.9, 2.6, 0.0]])


@pytest.mark.parametrize("level", ["FTS", "FT"])
def test_table_equals_the_phase_averaged_dense_route(walls, level):
    rad = np.ones(len(POS))
    d = DofMap(len(POS), level, "monolayer")
    tab = tabulated_mobility(POS, rad, d, TabulatedWalls(walls, rad, level))
    ref = _phase_average(POS, rad, d, walls)
    assert np.abs(tab - ref).max() < 1e-4 * np.abs(ref).max()
    assert np.array_equal(tab, tab.T) and np.linalg.eigvalsh(tab).min() > 0


def test_two_radii_use_one_table_per_pair_of_radii(walls):
    rad = np.array([1.0, 0.6, 1.0, 0.6])
    d = DofMap(len(POS), "FTS", "monolayer")
    tw = TabulatedWalls(walls, rad)
    tab = tabulated_mobility(POS, rad, d, tw)
    assert len(tw._combined) == 4
    ref = _phase_average(POS, rad, d, walls)
    assert np.abs(tab - ref).max() < 1e-4 * np.abs(ref).max()


def test_table_is_invariant_under_any_translation(walls):
    """The table depends on x_i - x_j only: any common shift, not just whole columns."""
    rad = np.ones(len(POS))
    d = DofMap(len(POS), "FTS", "monolayer")
    tw = TabulatedWalls(walls, rad)
    a = tabulated_mobility(POS, rad, d, tw)
    moved = POS.copy()
    moved[:, 0] = (moved[:, 0] + 0.3137) % L
    assert np.abs(tabulated_mobility(moved, rad, d, tw) - a).max() < 1e-12 * np.abs(a).max()


def _scene(pos, **walls):
    return wallsd.Scene.from_dict({"spheres": {"positions": pos, "forces": [[1.0, 0.5, 0.0]] * len(pos)},
                                   "walls": dict({"height": H, "period": L, "patch_size": 0.75, "patch_growth": 1.5,
                                                  "far_field": "tabulated"}, **walls)})


def test_model_uses_the_table_and_refuses_scenes_it_cannot_serve():
    model = wallsd.Model(_scene(POS[:2].tolist()))
    assert model.wall_table is not None and any("tabulated" in t for t in model.plan.terms)
    sol = model.solve(POS[:2])
    dense = wallsd.Model(_scene(POS[:2].tolist(), far_field="dense")).solve(POS[:2])
    assert np.abs(sol.velocities - dense.velocities).max() < 2e-2 * np.abs(dense.velocities).max()
    off_plane = POS[:2].copy()
    off_plane[1, 2] = 0.5
    with pytest.raises(SceneError, match="not solved as a monolayer"):
        wallsd.Model(_scene(off_plane.tolist()))
    with pytest.raises(SceneError, match="far_field"):
        _scene(POS[:2].tolist(), far_field="table")


def test_spheres_own_blocks_equal_the_exact_sums(walls):
    """On the tabulated route the spheres' periodic free-space blocks are the minimum image plus an
    interpolated remainder; they must equal the exact sums of the dense route (1e-6 of the largest
    entry; measured 8e-8 in the classic cell), also for two radii."""
    from wallsd.walls.slit import sphere_sphere_block

    for rad in (np.ones(len(POS)), np.array([1.0, 0.6, 1.0, 0.6])):
        d = DofMap(len(POS), "FTS", "monolayer")
        tw = TabulatedWalls(walls, rad)
        ref = sphere_sphere_block(POS, rad, d, walls)
        assert np.abs(tw.sphere_blocks(POS, rad, d) - ref).max() < 1e-6 * np.abs(ref).max()


def test_tables_are_cached_on_disk(tmp_path, monkeypatch, walls):
    """A second set of tables for the same walls and radii is read from the cache folder and is
    the same; other radii make another entry."""
    monkeypatch.setenv("WALLSD_CACHE_DIR", str(tmp_path))
    rad = np.ones(len(POS))
    a = TabulatedWalls(walls, rad).table(0, 0)
    files = list(tmp_path.glob("patch_table_*.npz"))
    assert len(files) == 1
    b = TabulatedWalls(walls, rad).table(0, 0)
    assert np.array_equal(a.values, b.values) and np.array_equal(a.ys, b.ys)
    TabulatedWalls(walls, 0.9 * rad).table(0, 0)
    assert len(list(tmp_path.glob("patch_table_*.npz"))) == 2
