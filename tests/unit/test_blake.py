"""The one-wall far-field self mobility (Swan & Brady 2007 App. B, wallsd/blake.py)."""

import numpy as np
import pytest

from wallsd._kernels.mobility import self_block
from wallsd.hydro.blake import one_wall_self_mobility

M0 = np.zeros((11, 11))
self_block(1.0, M0)


@pytest.mark.parametrize("h", [1.0, 1.001, 1.1, 2.0, 10.0])
def test_symmetric_positive_definite_down_to_contact(h):
    M = one_wall_self_mobility(1.0, h, [0.0, 1.0, 0.0])
    assert np.abs(M - M.T).max() == 0.0
    assert np.linalg.eigvalsh(M).min() > 0


def test_method_of_reflections_far_field():
    # Faxen (parallel, GCB 1967 I eq. 2.63 to O(h^-3)), Lorentz (normal), GCB I eq. 2.64
    # (rolling coupling, T*_t = (3/32)(a/h)^4 (1 - ...)), Maude/GCB 3.8 (rotation about a
    # parallel axis, T*_r = -(1 + (5/16)(a/h)^3))
    h = 50.0
    M = one_wall_self_mobility(1.0, h, [0.0, 1.0, 0.0])
    assert 6 * np.pi * M[0, 0] == pytest.approx(1 - 9 / 16 / h + 1 / 8 / h**3, rel=1e-9)
    assert 6 * np.pi * M[1, 1] == pytest.approx(1 - 9 / 8 / h + 1 / 2 / h**3, rel=1e-9)
    # sphere pushed along +x above the bottom wall turns in the rolling sense, Omega_z < 0
    assert 6 * np.pi * M[5, 0] == pytest.approx(-(3 / 32) / h**4, rel=1e-12)
    # rotation about z parallel to the wall: 8 pi a^3 M = 1 - (5/16) h^-3
    assert 8 * np.pi * M[5, 5] == pytest.approx(1 - 5 / 16 / h**3, rel=1e-9)
    # rotation about the normal: 1 - (1/8) h^-3 (Jeffery's far field, X^C = 1 + (1/8)(a/h)^3)
    assert 8 * np.pi * M[4, 4] == pytest.approx(1 - 1 / 8 / h**3, rel=1e-9)


def test_top_wall_is_bottom_wall_turned_about_z():
    # a rotation by pi about z maps y -> -y and x -> -x; the matrix transforms with the
    # representation of that rotation on (U, Omega, E)
    h = 1.7
    Mb = one_wall_self_mobility(1.0, h, [0.0, 1.0, 0.0])
    Mt = one_wall_self_mobility(1.0, h, [0.0, -1.0, 0.0])
    Q = np.diag([-1.0, -1.0, 1.0])
    from wallsd._kernels.mobility import _basis

    B = _basis()
    Qe = np.einsum("mij,ik,jl,nkl->mn", B, Q, Q, B)
    T = np.zeros((11, 11))
    T[0:3, 0:3] = Q
    T[3:6, 3:6] = Q  # proper rotation: pseudovectors transform like vectors
    T[6:, 6:] = Qe
    assert np.abs(T @ Mb @ T.T - Mt).max() < 1e-15
    # the mirror y -> -y (pseudovectors pick up det = -1) gives the same: the one-wall problem
    # is itself symmetric under the mirror x -> -x, the product of the two
    Pm = np.diag([1.0, -1.0, 1.0])
    Tm = np.zeros((11, 11))
    Tm[0:3, 0:3] = Pm
    Tm[3:6, 3:6] = -Pm
    Tm[6:, 6:] = np.einsum("mij,ik,jl,nkl->mn", B, Pm, Pm, B)
    assert np.abs(Tm @ Mb @ Tm.T - Mt).max() < 1e-15


def test_bad_input():
    with pytest.raises(ValueError, match="h > 0"):
        one_wall_self_mobility(1.0, -1.0, [0, 1, 0])
