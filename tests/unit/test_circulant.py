"""Block-circulant patch systems (wallsd.walls.circulant, issue 16 item 2): the same numbers as
the dense Cholesky route (the reference), which is kept with ``structured = False``."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.linalg as sla

from wallsd.dofs import DofMap
from wallsd.errors import SolverError
from wallsd.walls.circulant import CirculantPatchSystem, columns_of
from wallsd.walls.slit import PatchSystem, graded_walls, wall_corrected_mobility


@pytest.fixture(autouse=True)
def _always_circulant(monkeypatch):
    """These cells are small: factor them per Fourier mode all the same."""
    from wallsd.walls import slit

    monkeypatch.setattr(slit, "CIRCULANT_MIN_UNKNOWNS", 0)


def _pair(H=8.0, L=6.0, h=0.75):
    walls = graded_walls(H, L, 2 * H, h, 1.5)
    return walls, dataclasses.replace(walls, structured=False)


def test_generated_meshes_are_columns_and_graded_x_meshes_are_not():
    walls, dense = _pair()
    assert walls.columns is not None and walls.columns.n == 8 and dense.columns is None
    assert walls.columns.n * walls.columns.m == walls.n_patches
    graded_x = graded_walls(8.0, 6.0, 16.0, 0.75, 1.5, x_centre=3.0)
    assert graded_x.columns is None  # x grading: dense route
    rects, ys = walls.patch_arrays()
    bad = rects.copy()
    bad[0, 3] += 0.1  # one column differs from the others
    assert columns_of(bad, ys, 6.0) is None


def test_circulant_block_is_the_dense_patch_block():
    """W rebuilt from the assembled column of blocks equals the dense W (same kernel, exact sums;
    W[c, c'] = w(c - c'))."""
    walls, _ = _pair()
    cols = walls.columns
    W = walls.patch_matrix
    perm = (3 * cols.order[:, None] + np.arange(3)).ravel()
    Wc = W[np.ix_(perm, perm)]
    b = 3 * cols.m
    col = walls.column_block[perm].reshape(cols.n, b, b)
    for c in range(cols.n):
        for cp in range(cols.n):
            assert np.abs(Wc[c * b:(c + 1) * b, cp * b:(cp + 1) * b] - col[(c - cp) % cols.n]).max() < 1e-11


@pytest.mark.parametrize("symmetry", ["none", "monolayer"])
def test_circulant_route_equals_dense_route(symmetry):
    """The wall-corrected mobility by the per-Fourier-mode factorisation equals the dense
    Cholesky's to 1e-8 relative (both exact sums; measured 1e-10 to 1e-9: the kernel's node count
    may differ at 1e-11 between the two assemblies, amplified by the patch block's condition),
    symmetric and positive definite."""
    walls, dense = _pair()
    pos = np.array([[0.4, 1.3, 0.0], [2.9, 4.2, 0.0], [5.1, 6.4, 0.0]])
    if symmetry == "none":
        pos[:, 2] = [0.3, -0.8, 1.1]
    d = DofMap(3, symmetry=symmetry)
    a = wall_corrected_mobility(pos, np.ones(3), d, walls)
    b = wall_corrected_mobility(pos, np.ones(3), d, dense)
    system = walls.patch_system_mirror if symmetry == "monolayer" else walls.patch_system
    assert system.method == "circulant"
    assert np.abs(a - b).max() < 1e-8 * np.abs(b).max()
    assert np.array_equal(a, a.T) and np.linalg.eigvalsh(a).min() > 0


def test_circulant_solve_and_eliminate_match_the_saddle_point_matrix():
    """On a random block-circulant SPD matrix: both operations against the LU of
    K = [[W, B], [B^T, 0]] built densely."""
    rng = np.random.default_rng(2)
    n, b, k, ns = 6, 5, 2, 4
    base = rng.normal(size=(n * b, n * b))
    base = base @ base.T + n * b * np.eye(n * b)
    blocks = np.stack([base[d * b:(d + 1) * b, :b] for d in range(n)])
    blocks = 0.5 * (blocks + blocks[(-np.arange(n)) % n].transpose(0, 2, 1))
    # the dense circulant matrix, in a scrambled unknown order
    Wc = np.block([[blocks[(c - cp) % n] for cp in range(n)] for c in range(n)])
    Wc += 3 * n * b * np.eye(n * b)
    blocks[0] += 3 * n * b * np.eye(b)
    perm = rng.permutation(n * b)
    W = np.empty_like(Wc)
    W[np.ix_(perm, perm)] = Wc
    B = rng.normal(size=(n * b, k))
    sys_ = CirculantPatchSystem(blocks, perm, B)
    K = np.block([[W, B], [B.T, np.zeros((k, k))]])
    Gp, Bs = rng.normal(size=(ns, n * b)), rng.normal(size=(ns, k))
    G = np.hstack([Gp, Bs])
    assert np.allclose(sys_.eliminate(Gp, Bs), G @ np.linalg.solve(K, G.T), rtol=1e-11, atol=1e-12)
    rhs, c = rng.normal(size=n * b), rng.normal(size=k)
    assert np.allclose(sys_.solve(rhs, c), np.linalg.solve(K, np.r_[rhs, c])[:n * b], rtol=1e-11, atol=1e-12)
    assert np.allclose(PatchSystem(W, B).eliminate(Gp, Bs), sys_.eliminate(Gp, Bs), rtol=1e-10, atol=1e-12)
    lu = sla.lu_factor(K)
    assert np.allclose(sla.lu_solve(lu, np.r_[rhs, c])[:n * b], sys_.solve(rhs, c), atol=1e-12)


def test_indefinite_circulant_block_is_refused():
    blocks = np.zeros((4, 3, 3))
    blocks[0] = -np.eye(3)
    with pytest.raises(SolverError, match="not positive definite"):
        CirculantPatchSystem(blocks, np.arange(12), np.ones((12, 1)))
