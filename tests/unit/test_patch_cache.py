"""The on-disk cache of factored patch systems (wallsd.diskcache, used by wallsd.slit for the
dense route: meshes that are not uniform columns in x; the block-circulant route of uniform
columns factors in a fraction of a second and is not cached)."""

import dataclasses

import numpy as np
import pytest

from wallsd.dofs import DofMap
from wallsd.walls import slit


def graded_walls(*args, **kw):
    """Generated walls on the dense (cached) route."""
    return dataclasses.replace(slit.graded_walls(*args, **kw), structured=False)


wall_corrected_mobility = slit.wall_corrected_mobility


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


def _entry(folder, name, size, mtime):
    import os

    p = folder / f"patch_{name}.npz"
    p.write_bytes(b"x" * size)
    os.utime(p, (mtime, mtime))
    return p


def test_prune_removes_least_recently_used_first_and_keeps_other_files(tmp_path):
    from wallsd.walls import cache as diskcache

    a = _entry(tmp_path, "a", 1000, 100.0)
    b = _entry(tmp_path, "b", 1000, 200.0)
    c = _entry(tmp_path, "c", 1000, 300.0)
    other = tmp_path / "notes.txt"
    other.write_bytes(b"y" * 5000)
    diskcache.touch(a)  # a read now: the most recently used
    removed = diskcache.prune(tmp_path, limit=2000)
    assert removed == [b]
    assert a.exists() and c.exists() and not b.exists() and other.exists()
    assert diskcache.prune(tmp_path, limit=2000) == []  # fits: nothing more
    # the entry just written is never removed, even when it alone exceeds the bound
    assert set(diskcache.prune(tmp_path, limit=0, keep=a)) == {c}
    assert a.exists()


def test_clear_and_info(tmp_path, monkeypatch):
    from wallsd.walls import cache as diskcache

    monkeypatch.setenv("WALLSD_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("WALLSD_CACHE_MAX_MB", "1.5")
    _entry(tmp_path, "a", 700, 1.0)
    _entry(tmp_path, "b", 300, 2.0)
    inf = diskcache.info()
    assert (inf.folder, inf.n_entries, inf.total_bytes, inf.limit_bytes) == (tmp_path, 2, 1000, int(1.5 * 2**20))
    assert "2 factored patch systems" in str(inf)
    assert diskcache.clear() == (2, 1000)
    assert diskcache.info().n_entries == 0
    monkeypatch.setenv("WALLSD_CACHE_MAX_MB", "lots")
    import pytest

    from wallsd.errors import SceneError

    with pytest.raises(SceneError, match="WALLSD_CACHE_MAX_MB: expected a number"):
        diskcache.max_bytes()


def test_cache_bound_applies_when_walls_are_factored(tmp_path, monkeypatch):
    # a bound below one entry: the factors are not written at all (the run only loses speed)
    monkeypatch.setenv("WALLSD_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("WALLSD_CACHE_MAX_MB", "0.001")
    _M(graded_walls(6.0, 10.0, 12.0, 1.0, 1.5))
    assert not list(tmp_path.glob("patch_*.npz"))
    # room for one entry: a second set of walls evicts the first
    monkeypatch.setenv("WALLSD_CACHE_MAX_MB", "100")
    _M(graded_walls(6.0, 10.0, 12.0, 1.0, 1.5))
    (first,) = tmp_path.glob("patch_*.npz")
    monkeypatch.setenv("WALLSD_CACHE_MAX_MB", str(1.5 * first.stat().st_size / 2**20))
    _M(graded_walls(6.0, 10.0, 12.0, 1.0, 1.5, images=3))  # same size, another key
    left = list(tmp_path.glob("patch_*.npz"))
    assert len(left) == 1 and left[0] != first


def test_patch_system_cholesky_route_equals_saddle_point_lu():
    """`PatchSystem` eliminates the patches and the neutrality multiplier through the Cholesky
    factor of the SPD patch block; it must equal the direct LU solve of the saddle-point matrix
    K = [[W, B], [B^T, 0]] (used as the fallback) for both operations."""
    import scipy.linalg as sla

    from wallsd.walls.slit import PatchSystem

    rng = np.random.default_rng(4)
    n, k, ns = 40, 3, 7
    A = rng.normal(size=(n, n))
    W = A @ A.T + n * np.eye(n)
    B = np.zeros((n, k))
    for c in range(k):
        B[c::k, c] = 1.0
    K = np.block([[W, B], [B.T, np.zeros((k, k))]])
    chol = PatchSystem(W, B)
    lu = PatchSystem(None, B, ("lu",) + sla.lu_factor(K))
    assert chol.method == "chol" and lu.method == "lu"
    Gp, Bs = rng.normal(size=(ns, n)), rng.normal(size=(ns, k))
    G = np.hstack([Gp, Bs])
    ref = G @ np.linalg.solve(K, G.T)
    for ps in (chol, lu):
        assert np.allclose(ps.eliminate(Gp, Bs), ref, rtol=1e-11, atol=1e-12 * np.abs(ref).max())
    b, c = rng.normal(size=n), rng.normal(size=k)
    x = np.linalg.solve(K, np.r_[b, c])[:n]
    for ps in (chol, lu):
        assert np.allclose(ps.solve(b, c), x, rtol=1e-11, atol=1e-12)
    # a patch block that is not positive definite falls back to the LU of K
    Wbad = W - 2 * np.abs(np.linalg.eigvalsh(W)).max() * np.eye(n) * (np.arange(n) == 0)
    assert PatchSystem(Wbad, B).method == "lu"


def test_mirror_projection_by_index_equals_dense_basis():
    """The even-mode patch block T^T W T gathered through `SlitWalls.mirror_pairs` equals the
    dense product with `mirror_basis` (which is orthonormal)."""
    w = graded_walls(6.0, 5.0, 3.0, 1.0, 1.5)
    T = w.mirror_basis
    assert np.allclose(T.T @ T, np.eye(T.shape[1]), atol=1e-14)
    W = w.patch_matrix
    assert np.allclose(w._mirror_project(W), T.T @ W @ T, rtol=1e-13, atol=1e-15 * np.abs(W).max())


def test_mirror_reduction_rows_equal_the_even_mode_projection():
    """For spheres in the plane z = 0 the monolayer rows coupled to one patch per mirror pair
    (`SlitWalls.mirror_reduction`) give exactly ``M_sp @ mirror_basis`` of the full patch set."""
    from wallsd.walls.slit import sphere_patch_coupling

    w = graded_walls(6.0, 5.0, 3.0, 1.0, 1.5)
    pos = np.array([[1.0, 1.3, 0.0], [3.2, 4.1, 0.0]])
    d = DofMap(2, "FTS", "monolayer")
    _, full = sphere_patch_coupling(pos, np.ones(2), d, w)
    reps, cols, scale = w.mirror_reduction
    _, half = sphere_patch_coupling(pos, np.ones(2), d, w, patches=reps)
    ref = full @ w.mirror_basis
    assert len(reps) <= 0.6 * w.n_patches  # 3 of 5 z-strips here (the middle one is its own mirror)
    assert np.allclose(half[:, cols] * scale, ref, rtol=1e-13, atol=1e-15 * np.abs(ref).max())


def test_large_factorisations_are_tiled_and_give_the_same_factor(monkeypatch):
    """Dense Cholesky factorisations of SAFE_DENSE_N unknowns or more are done in tiles (the
    wheels' OpenBLAS segfaults in one potrf of ~15,000 unknowns on this machine; measured
    2026-12-18). The decision, and the tiled factor against LAPACK's on small matrices with small
    tiles (a unit test, not a 2 GB matrix; the large case is the slow test below)."""
    from wallsd.hydro import linalg
    from wallsd.walls.slit import PatchSystem

    assert not linalg.tiled_for(linalg.SAFE_DENSE_N - 1) and linalg.tiled_for(linalg.SAFE_DENSE_N)
    assert linalg.SAFE_DENSE_N < 14000 and linalg.TILE < 14000  # 14,000 worked, 15,250 crashed
    rng = np.random.default_rng(0)
    for n, tile in ((60, 16), (61, 7), (50, 50), (40, 64)):
        A = rng.normal(size=(n, n))
        A = A @ A.T + n * np.eye(n)
        U = linalg.cholesky_upper(A, tile=tile)
        assert np.allclose(U, np.linalg.cholesky(A).T, rtol=1e-12, atol=1e-12)
        assert np.array_equal(U, np.triu(U))
    bad = -np.eye(30)
    import pytest

    with pytest.raises(np.linalg.LinAlgError):
        linalg.cholesky_upper(bad, tile=8)
    # the tiled routes through the solver give the same numbers
    monkeypatch.setenv("WALLSD_SAFE_DENSE_N", "40")
    monkeypatch.setattr(linalg, "TILE", 16)
    assert linalg.tiled_for(40) and not linalg.tiled_for(39)
    P, Q = rng.normal(size=(60, 50)), rng.normal(size=(50, 45))
    assert np.allclose(linalg.matmul(P, Q), P @ Q, rtol=1e-13, atol=1e-13)  # tiled: all dimensions >= 40
    A = rng.normal(size=(60, 60))
    A = A @ A.T + 60 * np.eye(60)
    assert np.allclose(linalg.spd_inverse(A, "A") @ A, np.eye(60), atol=1e-12)
    known = np.zeros(60, bool)
    known[::3] = True
    x0, y0 = rng.normal(size=60), rng.normal(size=60)
    x, y, diag = linalg.partitioned_solve(A, known, x0, y0, "A")
    assert np.allclose(A @ x, y, atol=1e-10) and np.allclose(x[known], x0[known]) and diag["residual"] < 1e-12
    W = A[:48, :48]
    B = np.zeros((48, 3))
    for c in range(3):
        B[c::3, c] = 1.0
    ps = PatchSystem(W, B)
    b, c = rng.normal(size=48), np.zeros(3)
    K = np.block([[W, B], [B.T, np.zeros((3, 3))]])
    assert np.allclose(ps.solve(b, c), np.linalg.solve(K, np.r_[b, c])[:48], rtol=1e-11, atol=1e-12)


def test_patch_block_that_is_not_positive_definite_and_large_is_refused(monkeypatch):
    """The LU fallback is not used at sizes where this machine's LAPACK is unsafe: a clear error."""
    import pytest

    from wallsd.errors import SolverError
    from wallsd.hydro import linalg
    from wallsd.walls.slit import PatchSystem

    monkeypatch.setenv("WALLSD_SAFE_DENSE_N", "20")
    B = np.zeros((24, 3))
    for c in range(3):
        B[c::3, c] = 1.0
    with pytest.raises(SolverError, match="not positive definite and too large for the LU fallback"):
        PatchSystem(-np.eye(24), B)
    assert linalg.tiled_for(24)


@pytest.mark.slow
def test_a_cholesky_of_16500_unknowns_does_not_crash():
    """The case that killed the process (segmentation fault in potrf; a product of the same size
    crashes too), in a subprocess: the tiled factorisation, the tiled product and the tiled inverse
    finish, and are right (checked on random vectors). A few minutes."""
    import subprocess
    import sys
    import textwrap

    code = textwrap.dedent("""
        import numpy as np
        from wallsd.hydro.linalg import cholesky_upper, matmul, spd_inverse
        n = 16500
        rng = np.random.default_rng(0)
        R = rng.standard_normal((n, n)) / np.sqrt(n)
        A = matmul(R, R.T)  # a plain R @ R.T of this size crashes
        del R
        A[np.diag_indices(n)] += 1.0
        U = cholesky_upper(A)
        v = rng.standard_normal(n)
        Av = A @ v
        e1 = float(np.abs(U.T @ (U @ v) - Av).max() / np.abs(Av).max())
        del U
        e2 = float(np.abs(spd_inverse(A, "A") @ Av - v).max() / np.abs(v).max())
        print(max(e1, e2))
    """)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=1200)
    assert p.returncode == 0, p.stderr[-2000:]
    assert float(p.stdout.strip().splitlines()[-1]) < 1e-12


def test_a_system_too_large_for_memory_is_refused_before_work(monkeypatch):
    import pytest

    import wallsd
    from wallsd.errors import SceneError
    from wallsd.hydro import linalg

    sc = wallsd.Scene.from_dict({"spheres": {"positions": [[5.0, 5.0, 0.0]]},
                                 "walls": {"height": 10.0, "period": 10.0, "top_velocity": [1.0, 0.0, 0.0],
                                           "patch_size": 1.5, "patch_growth": 1.6}})
    monkeypatch.setattr(linalg, "available_memory", lambda: 2**10)  # pretend: 1 KiB free
    with pytest.raises(SceneError, match=r"needs about .* GiB of memory, 0\.0 GiB are available; use fewer spheres"):
        wallsd.Model(sc)
    monkeypatch.setattr(linalg, "available_memory", lambda: None)  # unknown: no refusal
    wallsd.Model(sc)


def test_spd_inverse_is_symmetric_and_right_across_mirror_blocks():
    """The LAPACK route (potrf + potri) returns the upper triangle; `mirror_upper` fills the lower
    one by blocks: exactly symmetric and the inverse, for sizes around the block size."""
    from wallsd.hydro.linalg import mirror_upper, spd_inverse

    rng = np.random.default_rng(9)
    for n in (1, 5, 255, 256, 257, 600):
        A = rng.normal(size=(n, n))
        A = A @ A.T + n * np.eye(n)
        X = spd_inverse(A, "A")
        assert np.array_equal(X, X.T) and np.abs(X @ A - np.eye(n)).max() < 1e-12
    B = rng.normal(size=(7, 7))
    assert np.array_equal(mirror_upper(B.copy(), block=3), np.triu(B) + np.triu(B, 1).T)
