"""Analytic tail of the x-periodic image sums, |n| > M, to second order in the separation.

With C_ijkl = sum_{|n|>M} d_k d_l J_ij(n L e_x) (the zeroth order, a divergent constant, drops
out by force neutrality; the first order cancels between +n and -n), the far images of a
source at y seen at x contribute T_ij(r) = (1/2) r_k r_l C_ijkl, r = x - y, and every DBB87
block follows from derivatives of T (third and higher derivatives vanish):

    UF = T + (a_x^2 + a_y^2)/6 C_ijkk           OF_ij = (1/2) eps_ikl C_ljkm r_m
    UL_ij = -(1/2) eps_jkl C_ilkm r_m            OL_ij = -(1/4) eps_ikl eps_jmn C_lnkm
    EF_ijk = (1/2)(C_ikjm + C_jkim) r_m          US_ijk = -(1/2)(C_ijkm + C_ikjm) r_m
    EL_ijk = -(1/4) eps_kmn (C_injm + C_jnim)    OS_ijk = EL_jki
    ES_ijkl = -(1/4)(C_iklj + C_ilkj + C_jkli + C_jlki)

For patches, the average over a rectangle of r_k r_l adds the second moments l^2/12 (x and z).
[derived here; tested by the faster convergence in the image count]
"""

from __future__ import annotations

import numpy as np

from ..dofs import BASIS

EPS = np.zeros((3, 3, 3))
EPS[0, 1, 2] = EPS[1, 2, 0] = EPS[2, 0, 1] = 1.0
EPS[0, 2, 1] = EPS[2, 1, 0] = EPS[1, 0, 2] = -1.0
ZETA3 = 1.2020569031595942


def tail_tensor(period: float, M: int) -> np.ndarray:
    """C_ijkl = sum_{|n|>M} d_k d_l J_ij(n L e_x), (3,3,3,3), mu = 1."""
    X = np.array([1.0, 0.0, 0.0])
    d = np.eye(3)
    T = (np.einsum("kl,ij->ijkl", 3 * np.outer(X, X) - d, d)
         + np.einsum("il,jk->ijkl", d, d) + np.einsum("ik,jl->ijkl", d, d)
         - 3 * (np.einsum("il,j,k->ijkl", d, X, X) + np.einsum("i,jl,k->ijkl", X, d, X))
         - 3 * (np.einsum("ik,j,l->ijkl", d, X, X) + np.einsum("i,jk,l->ijkl", X, d, X)
                + np.einsum("i,j,kl->ijkl", X, X, d))
         + 15 * np.einsum("i,j,k,l->ijkl", X, X, X, X))
    partial = sum(1.0 / n**3 for n in range(1, M + 1))
    return T * 2.0 * (ZETA3 - partial) / period**3 / (8.0 * np.pi)


def _blocks(C, r, rr, lap):
    """Full 11 x 11 tail blocks for separations r (K, 3) with <r r> = rr (K, 3, 3) and Faxen
    Laplacian weights lap (K,) = (a_x^2 + a_y^2)/6 for UF; returns (K, 11, 11)."""
    K = len(r)
    out = np.zeros((K, 11, 11))
    Ckk = np.einsum("ijkk->ij", C)
    out[:, 0:3, 0:3] = 0.5 * np.einsum("xkl,ijkl->xij", rr, C) + lap[:, None, None] * Ckk
    OF = 0.5 * np.einsum("ikl,ljkm,xm->xij", EPS, C, r)
    UL = -0.5 * np.einsum("jkl,ilkm,xm->xij", EPS, C, r)
    OL = -0.25 * np.einsum("ikl,jmn,lnkm->ij", EPS, EPS, C)
    EF = 0.5 * (np.einsum("ikjm,xm->xijk", C, r) + np.einsum("jkim,xm->xijk", C, r))
    US = -0.5 * (np.einsum("ijkm,xm->xijk", C, r) + np.einsum("ikjm,xm->xijk", C, r))
    EL = -0.25 * (np.einsum("kmn,injm->ijk", EPS, C) + np.einsum("kmn,jnim->ijk", EPS, C))
    OS = np.einsum("jki->ijk", EL)
    ES = -0.25 * (np.einsum("iklj->ijkl", C) + np.einsum("ilkj->ijkl", C) + np.einsum("jkli->ijkl", C)
                  + np.einsum("jlki->ijkl", C))
    out[:, 3:6, 0:3] = OF
    out[:, 0:3, 3:6] = UL
    out[:, 3:6, 3:6] = OL
    out[:, 0:3, 6:11] = np.einsum("xijk,mjk->xim", US, BASIS)
    out[:, 3:6, 6:11] = np.einsum("ijk,mjk->im", OS, BASIS)
    out[:, 6:11, 0:3] = np.einsum("mij,xijk->xmk", BASIS, EF)
    out[:, 6:11, 3:6] = np.einsum("mij,ijk->mk", BASIS, EL)
    out[:, 6:11, 6:11] = np.einsum("mij,ijkl,nkl->mn", BASIS, ES, BASIS)
    return out


def _features(r, rr, lap):
    """(K, 14) features [1, r (3), <r r> (9), lap] in which `_blocks` is linear."""
    K = len(r)
    return np.concatenate([np.ones((K, 1)), r, rr.reshape(K, 9), lap[:, None]], axis=1)


_COEF: dict = {}


def _coefficients(C) -> np.ndarray:
    """(14, 11, 11): `_blocks` as a linear map of `_features`, read off `_blocks` itself at the
    feature basis vectors (so the fast evaluation is the same formula, not a second copy)."""
    key = C.tobytes()
    if key not in _COEF:
        if len(_COEF) > 16:
            _COEF.clear()
        f = np.eye(14)
        base = _blocks(C, np.zeros((1, 3)), np.zeros((1, 3, 3)), np.zeros(1))[0]
        blk = _blocks(C, f[:, 1:4], f[:, 4:13].reshape(14, 3, 3), f[:, 13])
        blk[1:] -= base
        blk[0] = base
        _COEF[key] = blk
    return _COEF[key]


def add_sphere_sphere_tail(C, pos, radii, local, out):
    n = len(radii)
    m = len(local)
    r = (pos[:, None, :] - pos[None, :, :]).reshape(-1, 3)
    lap = ((radii[:, None] ** 2 + radii[None, :] ** 2) / 6.0).ravel()
    K = _coefficients(C)[:, local][:, :, local].reshape(14, m * m)
    blk = (_features(r, np.einsum("xk,xl->xkl", r, r), lap) @ K).reshape(n, n, m, m)
    out += blk.transpose(0, 2, 1, 3).reshape(n * m, n * m)


def _second_moments(rects):
    s = np.zeros((len(rects), 3, 3))
    s[:, 0, 0] = (rects[:, 1] - rects[:, 0]) ** 2 / 12.0
    s[:, 2, 2] = (rects[:, 3] - rects[:, 2]) ** 2 / 12.0
    return s


def _centroids(rects, ys):
    return np.column_stack([0.5 * (rects[:, 0] + rects[:, 1]), ys, 0.5 * (rects[:, 2] + rects[:, 3])])


def add_sphere_patch_tail(C, pos, radii, local, rects, ys, out):
    """out (n m, 3 P) += tail (sphere rows, patch force columns)."""
    cq = _centroids(rects, ys)
    sq = _second_moments(rects)
    n, m, P = len(radii), len(local), len(cq)
    K = _coefficients(C)[:, local, 0:3].reshape(14, 3 * m)
    r = (pos[:, None, :] - cq[None, :, :]).reshape(-1, 3)
    rr = np.einsum("xk,xl->xkl", r, r) + np.tile(sq, (n, 1, 1))
    lap = np.repeat(radii**2 / 6.0, P)
    blk = (_features(r, rr, lap) @ K).reshape(n, P, m, 3)
    out += blk.transpose(0, 2, 1, 3).reshape(n * m, 3 * P)


def add_patch_patch_tail(C, rects, ys, out):
    """out (3P, 3P) += the velocity-force tail between patches (Galerkin second moments)."""
    c = _centroids(rects, ys)
    s = _second_moments(rects)
    P = len(c)
    for p in range(P):
        r = c[p][None, :] - c
        rr = np.einsum("xk,xl->xkl", r, r) + s[p][None] + s
        blk = 0.5 * np.einsum("xkl,ijkl->xij", rr, C)
        out[3 * p:3 * p + 3, :] += np.transpose(blk, (1, 0, 2)).reshape(3, -1)
