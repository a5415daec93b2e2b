"""Far-field self mobility of one sphere near one plane wall (Blake image system, FTS level).

Swan & Brady 2007 (Phys. Fluids 19, 113306), Appendix B: the DBB87 operators applied to
Blake's (1971) image of a Stokeslet give the image part of the self mobility of a sphere of
radius ``a`` whose centre is at a distance ``h a`` from a wall; added to the isolated-sphere
mobility it is the one-wall analogue of M-infinity ("RPY + Blake").

Printed signs (checked symbolically against the definitions (A1)-(A9) with Blake's image, eq. 5,
in the project's formula notes): B1, B3 and B6 are correct as printed; **B2, B4 and B5 carry
the wrong sign in print** and are used here with the sign reversed. The physical checks that
fix the signs: a sphere pushed parallel to the wall turns in the rolling sense (far field of
Goldman, Cox & Brenner 1967 I, eq. 2.64: T*_t = (3/32)(a/h)^4); a force towards the wall gives
an image strain E_nn > 0.

wallsd uses this matrix for two things:

* as the **far field that the particle-wall lubrication correction subtracts** (the exact
  sphere-plane resistance minus the inverse of this mobility; `wallsd.wall_lubrication`), and
* as an independent check of the patch walls (a sphere near one wall of a wide cell).

Conventions: internal DBB87 signs, ``(U - U_inf, Omega - Omega_inf, -E_inf) = M (F, L, S)``
with F, L, S exerted on the fluid; the 11 local components of `wallsd.dofs` (U, Omega, five
strain components in the orthonormal basis). The wall normal ``n`` points from the wall into
the fluid (``+e_y`` for the bottom wall y = 0, ``-e_y`` for the top wall); the formulas are
written with ``n`` so that they hold for either wall (the top wall is the bottom wall turned
by a proper rotation).
"""

from __future__ import annotations

import numpy as np

from .._kernels.mobility import _basis

_B = _basis()
_EPS = np.zeros((3, 3, 3))
_EPS[0, 1, 2] = _EPS[1, 2, 0] = _EPS[2, 0, 1] = 1.0
_EPS[0, 2, 1] = _EPS[2, 1, 0] = _EPS[1, 0, 2] = -1.0


def image_tensors(h, n):
    """Image parts of the self mobility blocks for unit radius, in Swan & Brady's normalization
    (each block multiplied by ``6 pi mu a^k``).

    Parameters
    ----------
    h : centre-to-wall distance in sphere radii (> 0), a float or an array (K,)
    n : (3,) unit wall normal into the fluid

    Returns
    -------
    UF (..., 3, 3), OF (..., 3, 3), OL (..., 3, 3), EF (..., 3, 3, 3), EL (..., 3, 3, 3),
    ES (..., 3, 3, 3, 3) (leading axis K for an array ``h``): U_i from F_j, Omega_i from F_j,
    Omega_i from L_j, E_ij from F_k, E_ij from L_k, E_ij from S_kl.
    """
    n = np.asarray(n, float)
    I = np.eye(3)
    P = I - np.outer(n, n)
    nn = np.outer(n, n)
    e3 = np.einsum("kij,k->ij", _EPS, n)  # eps_3ij
    hi = 1.0 / np.asarray(h, float)

    def c(v, rank):
        return np.asarray(v)[(...,) + (None,) * rank]

    UF = -c((1 / 16) * (9 * hi - 2 * hi**3 + hi**5), 2) * P - c((1 / 8) * (9 * hi - 4 * hi**3 + hi**5), 2) * nn  # B1
    OF = -c((3 / 32) * hi**4, 2) * e3  # B2, sign corrected
    OL = -c((15 / 64) * hi**3, 2) * P - c((3 / 32) * hi**3, 2) * nn  # B3
    c1 = c((3 / 160) * (15 * hi**2 - 12 * hi**4 + 5 * hi**6), 3)
    c2 = c((3 / 32) * (3 * hi**2 - 3 * hi**4 + hi**6), 3)
    c3 = c((3 / 16) * (3 * hi**2 - 3 * hi**4 + hi**6), 3)
    EF = (c1 * (np.einsum("ik,j->ijk", P, n) + np.einsum("jk,i->ijk", P, n))
          - c2 * np.einsum("ij,k->ijk", P, n) + c3 * np.einsum("i,j,k->ijk", n, n, n))  # B4, sign corrected
    c4 = c((9 / 320) * (5 * hi**3 - 4 * hi**5), 3)
    EL = c4 * (np.einsum("j,ik->ijk", n, e3) + np.einsum("i,jk->ijk", n, e3))  # B5, sign corrected
    d1 = c((3 / 640) * (10 * hi**3 - 24 * hi**5 + 9 * hi**7), 4)
    d2 = c((9 / 640) * (10 * hi**3 - 8 * hi**5 + 3 * hi**7), 4)
    d3 = c((3 / 160) * (20 * hi**3 - 24 * hi**5 + 9 * hi**7), 4)
    d4 = c((9 / 320) * (15 * hi**3 - 16 * hi**5 + 6 * hi**7), 4)
    d5 = c((3 / 80) * (20 * hi**3 - 24 * hi**5 + 9 * hi**7), 4)
    ES = (-d1 * np.einsum("ij,kl->ijkl", P, P)
          - d2 * (np.einsum("ik,jl->ijkl", P, P) + np.einsum("il,jk->ijkl", P, P))
          + d3 * (np.einsum("ij,k,l->ijkl", P, n, n) + np.einsum("kl,i,j->ijkl", P, n, n))
          - d4 * (np.einsum("ik,j,l->ijkl", P, n, n) + np.einsum("il,j,k->ijkl", P, n, n)
                  + np.einsum("jk,i,l->ijkl", P, n, n) + np.einsum("jl,i,k->ijkl", P, n, n))
          - d5 * np.einsum("i,j,k,l->ijkl", n, n, n, n))  # B6
    return UF, OF, OL, EF, EL, ES


def one_wall_self_mobility_unit(h, n) -> np.ndarray:
    """`one_wall_self_mobility` of unit-radius spheres at centre distances ``h`` (K,) [radii]
    from the wall with normal ``n``: (K, 11, 11), one vectorised evaluation."""
    h = np.atleast_1d(np.asarray(h, float))
    if not (np.all(np.isfinite(h)) and np.all(h > 0)):
        raise ValueError(f"one_wall_self_mobility: need h > 0, got {h!r}")
    UF, OF, OL, EF, EL, ES = image_tensors(h, n)
    B = _B
    k = 6 * np.pi
    M = np.zeros((len(h), 11, 11))
    M[:, 0:3, 0:3] = UF / k
    M[:, 3:6, 0:3] = OF / k
    M[:, 3:6, 3:6] = OL / k
    M[:, 6:11, 0:3] = np.einsum("mij,xijk->xmk", B, EF) / k
    M[:, 6:11, 3:6] = np.einsum("mij,xijk->xmk", B, EL) / k
    M[:, 6:11, 6:11] = np.einsum("mij,xijkl,nkl->xmn", B, ES, B) / k
    # the upper blocks by symmetry of the mobility (M_UL = M_OF^T, M_US = M_EF^T, M_OS = M_EL^T)
    M[:, 0:3, 3:6] = np.swapaxes(M[:, 3:6, 0:3], 1, 2)
    M[:, 0:3, 6:11] = np.swapaxes(M[:, 6:11, 0:3], 1, 2)
    M[:, 3:6, 6:11] = np.swapaxes(M[:, 6:11, 3:6], 1, 2)
    idx = np.arange(3)
    M[:, idx, idx] += 1.0 / k
    M[:, 3 + idx, 3 + idx] += 1.0 / (8 * np.pi)
    M[:, 6 + np.arange(5), 6 + np.arange(5)] += 3.0 / (20 * np.pi)
    return 0.5 * (M + np.swapaxes(M, 1, 2))


def one_wall_self_mobility(a: float, h: float, n) -> np.ndarray:
    """Far-field FTS self mobility (11, 11) of a sphere of radius ``a`` [length] whose centre is
    ``h`` [length] from one plane wall with unit normal ``n`` into the fluid: the isolated
    sphere plus the Blake image terms (Swan & Brady 2007 App. B, signs as in the module
    docstring), in the full local layout of `wallsd.dofs`, internal DBB87 signs. The radius
    enters as M(a) = D^-1 M(1; h/a) D^-1 with D = (a^1/2 for U, a^3/2 for Omega and E).
    """
    if not (np.isfinite(h) and h > 0 and np.isfinite(a) and a > 0):
        raise ValueError(f"one_wall_self_mobility: need a > 0 and h > 0, got a={a!r}, h={h!r}")
    D = 1.0 / np.r_[np.full(3, np.sqrt(a)), np.full(8, a**1.5)]
    return D[:, None] * one_wall_self_mobility_unit(h / a, n)[0] * D[None, :]
