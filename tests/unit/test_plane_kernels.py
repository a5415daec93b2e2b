"""The monolayer's pair blocks in the pair's own frame (wallsd/_kernels/plane.py) against the
general kernels in any in-plane direction (issue 30): the DBB87 far-field block, the exact
two-sphere resistance and far-field mobility, the x-periodic image sums of a whole monolayer, and
R2B - R2B_inf. The general kernels are themselves tested against plain-numpy references
(tests/reference/)."""

import numpy as np
import pytest

from wallsd._kernels.lubrication import exact_pair_resistance, pair_far_field_mobility
from wallsd._kernels.mobility import _basis, pair_block
from wallsd._kernels.plane import (PLANE_LOCAL, _rotate, canonical_mobility, canonical_pair_mobility,
                                   canonical_pair_resistance, plane_rotation, plane_sphere_sphere)
from wallsd._kernels.slit import assemble_sphere_sphere
from wallsd.hydro.twosphere import resistance_scalars

LOC = np.array(PLANE_LOCAL)


def test_far_field_block_in_the_pairs_frame_equals_the_general_kernel():
    rng = np.random.default_rng(0)
    for _ in range(40):
        t = rng.uniform(0, 2 * np.pi)
        r = rng.uniform(1.5, 30.0)
        aa, ab = rng.uniform(0.3, 3.0, 2)
        e = np.array([np.cos(t), np.sin(t), 0.0])
        xa = np.array([rng.normal(), rng.normal(), 0.0])
        G = np.empty((11, 11))
        pair_block(xa, aa, xa - r * e, ab, _basis(), G)
        B, Q, W, out = (np.empty((6, 6)) for _ in range(4))
        canonical_mobility(r, aa, ab, B)
        plane_rotation(np.cos(t), np.sin(t), Q)
        _rotate(Q, B, W, out, 6)
        ref = G[np.ix_(LOC, LOC)]
        assert np.abs(out - ref).max() <= 1e-14 * np.abs(ref).max()


@pytest.mark.parametrize("ratio", [1.0, 0.3, 4.0])
def test_two_sphere_matrices_in_the_pairs_frame_equal_the_general_kernels(ratio):
    rng = np.random.default_rng(1)
    ii = np.r_[LOC, 11 + LOC]
    for _ in range(20):
        a1 = rng.uniform(0.5, 2.0)
        a2 = ratio * a1
        r = (a1 + a2) / 2 * (2.0 + 10 ** rng.uniform(-6, 0.5))
        s = 2 * r / (a1 + a2)
        f1, f2 = resistance_scalars(s, a2 / a1), resistance_scalars(s, a1 / a2)
        R = np.empty((22, 22))
        exact_pair_resistance(np.array([1.0, 0.0, 0.0]), a1, a2, f1, f2, R)
        Rc = np.empty((12, 12))
        canonical_pair_resistance(a1, a2, f1, f2, Rc)
        assert np.abs(Rc - R[np.ix_(ii, ii)]).max() <= 1e-14 * np.abs(R).max()
        M = np.empty((22, 22))
        pair_far_field_mobility(np.zeros(3), a1, np.array([r, 0.0, 0.0]), a2, M)
        Mc = np.empty((12, 12))
        canonical_pair_mobility(a1, a2, r, Mc, np.empty((6, 6)))
        assert np.abs(Mc - M[np.ix_(ii, ii)]).max() <= 1e-15 * np.abs(M).max()


@pytest.mark.parametrize("images", [0, 2])
def test_periodic_monolayer_blocks_equal_the_general_kernel(images):
    """A monolayer of unequal spheres in an x-periodic cell: every pair's image sum (minimum image
    only, or explicit images and the Gauss tail), the divergent constants and the gauge."""
    from wallsd.walls.slit import graded_walls

    rng = np.random.default_rng(2)
    n, L = 14, 16.0
    pos = np.c_[rng.uniform(0, L, n), rng.uniform(1.5, 8.5, n), np.zeros(n)]
    radii = rng.uniform(0.5, 1.0, n)
    ir = graded_walls(10.0, L, 8.0, 1.5, 1.5, images=images).image_rules
    for kept in (np.arange(6), np.arange(3)):
        a = np.zeros((n * len(kept),) * 2)
        b = np.zeros_like(a)
        plane_sphere_sphere(pos, radii, kept, ir.period, ir.images, ir.nodes, ir.weights, ir.gauge, a)
        assemble_sphere_sphere(pos, radii, LOC[kept], ir.period, ir.images, ir.nodes, ir.weights, ir.gauge, b)
        assert np.abs(a - b).max() <= 1e-13 * np.abs(b).max()
