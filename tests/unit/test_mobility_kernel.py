"""The numba grand-mobility kernel against the plain-numpy reference, and the invariants of
M-infinity (symmetry, positive definiteness) for random polydisperse configurations."""

import numpy as np
import pytest

from tests.conftest import random_spheres
from tests.reference.mobility_numpy import grand_mobility_reference
from wallsd.dofs import DofMap
from wallsd.hydro.mobility import mobility_matrix

KERNEL_TOL = 1e-12  # relative to max |M|
SYM_TOL = 1e-12


@pytest.mark.parametrize("ratio", [1.0, 3.0, 10.0])
@pytest.mark.parametrize("n", [2, 7])
def test_kernel_matches_numpy_reference(n, ratio, rng):
    pos, radii = random_spheres(n, rng, ratio=ratio)
    M = mobility_matrix(pos, radii, DofMap(n, "FTS", "none"))
    Mref = grand_mobility_reference(pos, radii)
    scale = np.abs(Mref).max()
    assert np.abs(M - Mref).max() <= KERNEL_TOL * scale


@pytest.mark.parametrize("level,sym", [("FT", "none"), ("FTS", "monolayer"), ("FT", "monolayer")])
def test_reduced_layouts_are_subblocks(level, sym, rng):
    pos, radii = random_spheres(6, rng, ratio=4.0, monolayer=True)
    d = DofMap(6, level, sym)
    M = mobility_matrix(pos, radii, d)
    Mref = grand_mobility_reference(pos, radii, tuple(d.local))
    assert np.abs(M - Mref).max() <= KERNEL_TOL * np.abs(Mref).max()


def test_numpy_reference_is_not_trivially_symmetric(rng):
    """The reference computes (a,b) and (b,a) blocks separately: its symmetry is a real
    check of the closed forms (e.g. US^ab = (EF^ba)^T), so verify it can detect a broken one."""
    pos, radii = random_spheres(3, rng, ratio=5.0)
    Mref = grand_mobility_reference(pos, radii)
    assert np.abs(Mref - Mref.T).max() <= SYM_TOL * np.abs(Mref).max()
    # a deliberately wrong Faxen coefficient breaks the symmetry for unequal radii
    import tests.reference.mobility_numpy as ref

    orig = ref.pair_tensors

    def broken(xa, aa, xb, ab):
        t = orig(xa, aa, xb, ab)
        t["US"] = t["US"] * (1 + 0.1 * aa)  # not symmetric under a <-> b
        return t

    ref.pair_tensors = broken
    try:
        Mbad = grand_mobility_reference(pos, radii)
    finally:
        ref.pair_tensors = orig
    assert np.abs(Mbad - Mbad.T).max() > 1e-6 * np.abs(Mbad).max()


@pytest.mark.parametrize("seed", range(5))
def test_symmetric_positive_definite_polydisperse(seed):
    rng = np.random.default_rng(seed)
    n = 30
    pos, radii = random_spheres(n, rng, ratio=10.0, min_gap=0.01)
    M = mobility_matrix(pos, radii, DofMap(n, "FTS", "none"))
    assert np.abs(M - M.T).max() <= SYM_TOL * np.abs(M).max()
    np.linalg.cholesky(M)  # raises LinAlgError if not SPD
    assert np.linalg.eigvalsh(M).min() > 0


def test_dense_monolayer_spd():
    """A dense random monolayer (phi_A ~ 0.5) at touching-ish gaps stays SPD."""
    rng = np.random.default_rng(7)
    pos, radii = random_spheres(40, rng, box=16.0, min_gap=1e-3, monolayer=True)
    M = mobility_matrix(pos, radii, DofMap(40, "FTS", "monolayer"))
    np.linalg.cholesky(M)
