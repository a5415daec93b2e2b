"""The on-disk cache of factored patch systems (wallsd.slit.cache_dir)."""

import numpy as np

from wallsd.dofs import DofMap
from wallsd.slit import graded_walls, wall_corrected_mobility


def _M(walls):
    x = np.array([[3.0, 2.0, 0.0], [7.0, 4.5, 0.0]])
    return wall_corrected_mobility(x, np.ones(2), DofMap(2, "FTS", "monolayer"), walls)


def test_cache_hit_gives_the_same_matrix_and_survives_a_broken_file(tmp_path, monkeypatch):
    monkeypatch.setenv("WALLSD_CACHE_DIR", str(tmp_path))
    a = _M(graded_walls(6.0, 10.0, 12.0, 1.0, 1.5))  # builds, factors, writes
    files = list(tmp_path.glob("patch_mirror_*.npz"))
    assert len(files) == 1
    b = _M(graded_walls(6.0, 10.0, 12.0, 1.0, 1.5))  # a fresh SlitWalls: read from disk
    assert np.array_equal(a, b)
    files[0].write_bytes(b"broken")
    c = _M(graded_walls(6.0, 10.0, 12.0, 1.0, 1.5))  # unreadable entry: rebuilt and rewritten
    assert np.array_equal(a, c)
    other = _M(graded_walls(6.0, 10.0, 12.0, 0.8, 1.5))  # other walls: another key
    assert len(list(tmp_path.glob("patch_mirror_*.npz"))) == 2
    assert not np.allclose(other, a)


def test_cache_off(tmp_path, monkeypatch):
    monkeypatch.setenv("WALLSD_CACHE_DIR", "off")
    _M(graded_walls(6.0, 10.0, 12.0, 1.0, 1.5))
    assert not list(tmp_path.iterdir())
