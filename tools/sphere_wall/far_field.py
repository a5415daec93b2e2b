"""Far-field reference: inverse of the one-wall FTS self-mobility of Swan & Brady 2007.

Part of the checks of the sphere-plane generator (README.md beside this file).  The self
mobility of one sphere above one wall is the free-space FTS self mobility plus Swan & Brady's
(Phys. Fluids 19, 113306, 2007) Appendix B image terms B1-B6, **with the signs of B2, B4, B5
reversed** (formula sheet section 6.2: the printed signs contradict the paper's own definitions
and GCB 1967's far field).  Inverting it gives a resistance that converges to the exact one as
h/a -> infinity (errors ~ (a/h)^5 and faster, measured in the README); it is an independent check
of the signs and normalizations of all seven exact functions, in particular of YG and YH, which
come from the derived fixed-sphere-in-shear solution (fs 4.8) and the reciprocal theorem (fs 5.1).

Paper coordinates (wall normal e_z, fluid z > 0), a = mu = 1, mobility normalized by 6 pi a^n
as in Swan & Brady; d = -e_z (from the sphere to the wall); KK scalars.
"""
from __future__ import annotations

import numpy as np

I3 = np.eye(3)
EZ = np.array([0.0, 0.0, 1.0])
PT = I3 - np.outer(EZ, EZ)           # projector on the wall plane


def _levi_civita() -> np.ndarray:
    e = np.zeros((3, 3, 3))
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        e[i, j, k] = 1.0
        e[i, k, j] = -1.0
    return e


EPS3 = _levi_civita()


def symmetric_traceless_basis() -> np.ndarray:
    """(5, 3, 3) orthonormal (Frobenius) basis: xy, xz, yz, (xx-yy)/sqrt2, (xx+yy-2zz)/sqrt6."""
    B = []
    for i, j in ((0, 1), (0, 2), (1, 2)):
        m = np.zeros((3, 3))
        m[i, j] = m[j, i] = 1.0 / np.sqrt(2.0)
        B.append(m)
    B.append(np.diag([1.0, -1.0, 0.0]) / np.sqrt(2.0))
    B.append(np.diag([1.0, 1.0, -2.0]) / np.sqrt(6.0))
    return np.array(B)


def one_wall_mobility(h: float) -> np.ndarray:
    """(11, 11) FTS self mobility (U, Omega, -E) from (F, L, S) in the orthonormal S/E basis."""
    e3 = EZ
    n3 = np.outer(e3, e3)
    muf = I3 - (1 / 16) * (9 / h - 2 / h**3 + 1 / h**5) * PT - (1 / 8) * (9 / h - 4 / h**3 + 1 / h**5) * n3   # B1
    mof = -(3 / 32) * h**-4 * EPS3[2]                                             # -(B2 printed)
    mol = 0.75 * I3 - (15 / 64) * h**-3 * PT - (3 / 32) * h**-3 * n3                # B3
    t1 = -(3 / 160) * (15 / h**2 - 12 / h**4 + 5 / h**6)
    t2 = (3 / 32) * (3 / h**2 - 3 / h**4 + 1 / h**6)
    t3 = -(3 / 16) * (3 / h**2 - 3 / h**4 + 1 / h**6)
    mef = -(t1 * (np.einsum("ik,j->ijk", PT, e3) + np.einsum("jk,i->ijk", PT, e3))
            + t2 * np.einsum("ij,k->ijk", PT, e3) + t3 * np.einsum("i,j,k->ijk", e3, e3, e3))  # -(B4)
    c5 = -(9 / 320) * (5 / h**3 - 4 / h**5)
    mel = -c5 * (np.einsum("j,ik->ijk", e3, EPS3[2]) + np.einsum("i,jk->ijk", e3, EPS3[2]))  # -(B5)
    a1 = -(3 / 640) * (10 / h**3 - 24 / h**5 + 9 / h**7)
    a2 = -(9 / 640) * (10 / h**3 - 8 / h**5 + 3 / h**7)
    a3 = (3 / 160) * (20 / h**3 - 24 / h**5 + 9 / h**7)
    a4 = -(9 / 320) * (15 / h**3 - 16 / h**5 + 6 / h**7)
    a5 = -(3 / 80) * (20 / h**3 - 24 / h**5 + 9 / h**7)
    ident = (0.5 * (np.einsum("ik,jl->ijkl", I3, I3) + np.einsum("il,jk->ijkl", I3, I3))
             - np.einsum("ij,kl->ijkl", I3, I3) / 3.0)
    mes = (0.9 * ident
           + a1 * np.einsum("ij,kl->ijkl", PT, PT)
           + a2 * (np.einsum("ik,jl->ijkl", PT, PT) + np.einsum("il,jk->ijkl", PT, PT))
           + a3 * (np.einsum("ij,kl->ijkl", PT, n3) + np.einsum("kl,ij->ijkl", PT, n3))
           + a4 * (np.einsum("ik,j,l->ijkl", PT, e3, e3) + np.einsum("il,j,k->ijkl", PT, e3, e3)
                   + np.einsum("jk,i,l->ijkl", PT, e3, e3) + np.einsum("jl,i,k->ijkl", PT, e3, e3))
           + a5 * np.einsum("i,j,k,l->ijkl", e3, e3, e3, e3))                          # B6
    B = symmetric_traceless_basis()
    M = np.zeros((11, 11))
    M[0:3, 0:3] = muf
    M[3:6, 0:3] = mof
    M[0:3, 3:6] = mof.T
    M[3:6, 3:6] = mol
    ef = np.einsum("mij,ijk->mk", B, mef)
    el = np.einsum("mij,ijk->mk", B, mel)
    M[6:, 0:3] = ef
    M[0:3, 6:] = ef.T
    M[6:, 3:6] = el
    M[3:6, 6:] = el.T
    M[6:, 6:] = np.einsum("mij,ijkl,nkl->mn", B, mes, B)
    return M / (6.0 * np.pi)


def swan_brady_scalars(h: float) -> dict:
    """KK scalars (d = -e_z, on-fluid sign) of the inverse of `one_wall_mobility` at height h/a."""
    R = np.linalg.inv(one_wall_mobility(h))
    pi = np.pi
    return {
        "XA": R[2, 2] / (6 * pi),                      # F_z from U_z
        "YA": R[0, 0] / (6 * pi),                      # F_x from U_x
        "YB": R[4, 0] / (4 * pi),                      # L_y from U_x = 4 pi YB eps_yxk d_k = +4 pi YB
        "XC": R[5, 5] / (8 * pi),
        "YC": R[4, 4] / (8 * pi),
        "YG": -R[7, 0] / (np.sqrt(2.0) * 4 * pi),      # S_xz from U_x = -4 pi YG; component sqrt2 S_xz
        "YH": R[7, 4] / (np.sqrt(2.0) * 8 * pi),       # S_xz from Omega_y = +8 pi YH
        # S from U_z: S = -4 pi XG (e_z e_z - I/3); component on (xx+yy-2zz)/sqrt6 = 8 pi XG/sqrt6
        "XG": R[10, 2] * np.sqrt(6.0) / (8 * pi),
        # M on the orthonormal strain basis: (20/3) pi times XM (m = 0), YM (xz, yz), ZM (xy, xx-yy)
        "XM": R[10, 10] / (20 * pi / 3),
        "YM": R[7, 7] / (20 * pi / 3),
        "ZM": R[9, 9] / (20 * pi / 3),
    }
