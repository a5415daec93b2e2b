"""Rectangle-rectangle Stokeslet integrals (wallsd._kernels.patches).

References: the Galerkin self-mobility of a square patch of side l, (1/l^4) int int 1/r =
4 ln(1 + sqrt 2) - (4/3)(sqrt 2 - 1) = 2.9732096 / l (classic; derived independently in the
project design notes), tangential (1/r + x^2/r^3) = 1.5 x that, normal = 1 x that; separated
rectangles against tensor Gauss quadrature; additivity (a 2x1 rectangle is two squares).
"""

import numpy as np
import pytest

from wallsd._kernels.patches import galerkin_stokeslet, rect_rect_integrals

SQUARE = 4 * np.log(1 + np.sqrt(2)) - 4 / 3 * (np.sqrt(2) - 1)


def integrals(P, Q):
    out = np.empty(4)
    rect_rect_integrals(np.array(P, float), np.array(Q, float), out)
    return out


def quad(P, Q, n=24):
    g, w = np.polynomial.legendre.leggauss(n)
    def pts(lo, hi):
        return 0.5 * (hi - lo) * g + 0.5 * (hi + lo), 0.5 * (hi - lo) * w
    xp, wxp = pts(P[0], P[1]); zp, wzp = pts(P[2], P[3])
    xq, wxq = pts(Q[0], Q[1]); zq, wzq = pts(Q[2], Q[3])
    u = xp[:, None, None, None] - xq[None, None, :, None]
    v = zp[None, :, None, None] - zq[None, None, None, :]
    W = wxp[:, None, None, None] * wzp[None, :, None, None] * wxq[None, None, :, None] * wzq[None, None, None, :]
    r = np.sqrt(u * u + v * v)
    return np.array([(W / r).sum(), (W * u * u / r**3).sum(), (W * v * v / r**3).sum(), (W * u * v / r**3).sum()])


@pytest.mark.parametrize("l", [1.0, 0.3, 2.5])
def test_square_self_term(l):
    I = integrals([0, l, 0, l], [0, l, 0, l])
    assert I[0] / l**3 == pytest.approx(SQUARE, rel=1e-13)
    assert I[1] == pytest.approx(I[0] / 2, rel=1e-12)
    assert I[2] == pytest.approx(I[0] / 2, rel=1e-12)
    assert abs(I[3]) < 1e-13 * I[0]
    J = np.empty((3, 3))
    galerkin_stokeslet(np.array([0, l, 0, l], float), np.array([0, l, 0, l], float), J)
    assert J[0, 0] * 8 * np.pi * l == pytest.approx(1.5 * SQUARE, rel=1e-12)  # 4.459814
    assert J[1, 1] * 8 * np.pi * l == pytest.approx(SQUARE, rel=1e-12)        # 2.973210


@pytest.mark.parametrize("Q", [[1.5, 2.2, -0.3, 0.6], [-3.0, -1.0, 2.0, 2.5], [0.2, 0.9, 1.6, 3.0]])
def test_separated_rectangles_against_quadrature(Q):
    P = [0.0, 1.0, 0.0, 1.2]
    assert np.allclose(integrals(P, Q), quad(P, Q), rtol=1e-10, atol=1e-13)


def test_additivity_covers_touching_and_self_cases():
    """[0,2]x[0,1] with itself = sum over its two unit squares of all four pairings; this
    exercises self and edge-sharing (singular) configurations of the corner sums."""
    big = integrals([0, 2, 0, 1], [0, 2, 0, 1])
    a, b = [0, 1, 0, 1], [1, 2, 0, 1]
    parts = integrals(a, a) + integrals(a, b) + integrals(b, a) + integrals(b, b)
    assert np.allclose(big, parts, rtol=1e-12, atol=1e-14)
    # corner-sharing squares, and a 2x2 block
    big2 = integrals([0, 2, 0, 2], [0, 2, 0, 2])
    sq = [[0, 1, 0, 1], [1, 2, 0, 1], [0, 1, 1, 2], [1, 2, 1, 2]]
    parts2 = sum(integrals(p, q) for p in sq for q in sq)
    assert np.allclose(big2, parts2, rtol=1e-12, atol=1e-14)


def test_symmetry_under_exchange():
    P, Q = [0.0, 1.0, 0.0, 0.5], [1.0, 1.7, 0.2, 0.9]
    assert np.allclose(integrals(P, Q), integrals(Q, P), rtol=1e-13)


def test_point_force_rows_equal_dbb87_pair_block_with_point_source():
    """The dedicated sphere <- point-force kernel used for the sphere-patch rows equals the F
    columns of the general DBB87 pair block with source radius 0 (any receiver radius)."""
    from wallsd._kernels.mobility import pair_block_work, pair_scratch
    from wallsd._kernels.slit import point_force_rows

    B, blk, e, EF, US, EL, ES = pair_scratch()
    out = np.zeros((11, 3))
    rng = np.random.default_rng(3)
    for _ in range(20):
        xa, yv = rng.normal(size=3) * 3, rng.normal(size=3) * 3
        aa = rng.uniform(0.3, 3.0)
        pair_block_work(xa, aa, yv, 0.0, B, blk, e, EF, US, EL, ES)
        point_force_rows(xa, aa, yv, out)
        assert np.abs(out - blk[:, :3]).max() <= 1e-14 * np.abs(blk[:, :3]).max()
