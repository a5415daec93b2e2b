"""The one-wall far field and the particle-wall near field of spheres between two walls (issue 30).

`blake_self_mobility` is the one place of Swan & Brady's (2007, App. B) image terms (their
signs as discussed in `wallsd.hydro.blake`, which evaluates this kernel); `wall_items`: for every
(sphere, wall) item within the cutoff, the exact sphere-plane resistance less the inverse of
that far field, summed per sphere in one pass. The numpy composition it is tested against is in
`wallsd.walls.lubrication` (`far_field_scalars`, `basis_tensors`, `_scale`)."""

from __future__ import annotations

import numpy as np
from numba import njit

from .lubrication import _spd_inverse_small
from .mobility import _basis, condense4

PI = np.pi


@njit(cache=True)
def blake_self_mobility(h, n, B, P, M):
    """M (11, 11) = the far-field FTS self mobility of a unit sphere whose centre is ``h`` radii
    from one wall with unit normal ``n`` (into the fluid): the isolated sphere plus Blake's image
    (Swan & Brady 2007 App. B), symmetric, internal DBB87 signs. B (5, 3, 3) the strain basis;
    P (3, 3) scratch."""
    hi = 1.0 / h
    h2 = hi * hi
    h3 = h2 * hi
    h4 = h2 * h2
    h5 = h2 * h3
    h6 = h3 * h3
    h7 = h3 * h4
    for i in range(3):
        for j in range(3):
            P[i, j] = (1.0 if i == j else 0.0) - n[i] * n[j]
    k = 6.0 * PI
    # the image parts in Swan & Brady's normalisation (times 6 pi mu a^k): B1 (U from F), B2 (Omega
    # from F, sign corrected), B3 (Omega from L), B4 (E from F, sign corrected), B5 (E from L, sign
    # corrected), B6 (E from S)
    a_uf = -(1.0 / 16.0) * (9.0 * hi - 2.0 * h3 + h5)
    b_uf = -(1.0 / 8.0) * (9.0 * hi - 4.0 * h3 + h5)
    a_of = -(3.0 / 32.0) * h4
    a_ol = -(15.0 / 64.0) * h3
    b_ol = -(3.0 / 32.0) * h3
    c1 = (3.0 / 160.0) * (15.0 * h2 - 12.0 * h4 + 5.0 * h6)
    c2 = (3.0 / 32.0) * (3.0 * h2 - 3.0 * h4 + h6)
    c3 = (3.0 / 16.0) * (3.0 * h2 - 3.0 * h4 + h6)
    c4 = (9.0 / 320.0) * (5.0 * h3 - 4.0 * h5)
    d1 = (3.0 / 640.0) * (10.0 * h3 - 24.0 * h5 + 9.0 * h7)
    d2 = (9.0 / 640.0) * (10.0 * h3 - 8.0 * h5 + 3.0 * h7)
    d3 = (3.0 / 160.0) * (20.0 * h3 - 24.0 * h5 + 9.0 * h7)
    d4 = (9.0 / 320.0) * (15.0 * h3 - 16.0 * h5 + 6.0 * h7)
    d5 = (3.0 / 80.0) * (20.0 * h3 - 24.0 * h5 + 9.0 * h7)
    for i in range(11):
        for j in range(11):
            M[i, j] = 0.0
    e3 = np.zeros((3, 3))  # eps_kij n_k
    e3[0, 1] = n[2]
    e3[1, 0] = -n[2]
    e3[1, 2] = n[0]
    e3[2, 1] = -n[0]
    e3[2, 0] = n[1]
    e3[0, 2] = -n[1]
    for i in range(3):
        for j in range(3):
            M[i, j] = (a_uf * P[i, j] + b_uf * n[i] * n[j]) / k
            M[3 + i, j] = a_of * e3[i, j] / k
            M[3 + i, 3 + j] = (a_ol * P[i, j] + b_ol * n[i] * n[j]) / k
    for m in range(5):
        for c in range(3):
            ef = 0.0
            el = 0.0
            for i in range(3):
                for j in range(3):
                    b = B[m, i, j]
                    if b == 0.0:
                        continue
                    ef += b * (c1 * (P[i, c] * n[j] + P[j, c] * n[i]) - c2 * P[i, j] * n[c] + c3 * n[i] * n[j] * n[c])
                    el += b * c4 * (n[j] * e3[i, c] + n[i] * e3[j, c])
            M[6 + m, c] = ef / k
            M[6 + m, 3 + c] = el / k
    T4 = np.empty((3, 3, 3, 3))  # the image's strain-stresslet tensor (Swan & Brady B6)
    for i in range(3):
        for j in range(3):
            for kk in range(3):
                for l in range(3):
                    T4[i, j, kk, l] = (-d1 * P[i, j] * P[kk, l] - d2 * (P[i, kk] * P[j, l] + P[i, l] * P[j, kk])
                                       + d3 * (P[i, j] * n[kk] * n[l] + P[kk, l] * n[i] * n[j])
                                       - d4 * (P[i, kk] * n[j] * n[l] + P[i, l] * n[j] * n[kk] + P[j, kk] * n[i] * n[l]
                                               + P[j, l] * n[i] * n[kk])
                                       - d5 * n[i] * n[j] * n[kk] * n[l])
    condense4(B, T4, 1.0 / k, M, 6, 6)
    for i in range(3):  # the upper blocks by symmetry
        for j in range(3):
            M[i, 3 + j] = M[3 + j, i]
        for m in range(5):
            M[i, 6 + m] = M[6 + m, i]
            M[3 + i, 6 + m] = M[6 + m, 3 + i]
    for i in range(3):
        M[i, i] += 1.0 / k
        M[3 + i, 3 + i] += 1.0 / (8.0 * PI)
    for m in range(5):
        M[6 + m, 6 + m] += 3.0 / (20.0 * PI)
    for i in range(11):
        for j in range(i + 1, 11):
            v = 0.5 * (M[i, j] + M[j, i])
            M[i, j] = v
            M[j, i] = v


@njit(cache=True)
def blake_self_mobilities(h, n, out):
    """out (K, 11, 11): `blake_self_mobility` at each centre distance h (K,) [radii]."""
    B = _basis()
    P = np.empty((3, 3))
    for k in range(h.shape[0]):
        blake_self_mobility(h[k], n, B, P, out[k])


@njit(cache=True)
def wall_items(eps, a, wall, slot, f_plane, proj, T, sel, out):
    """Add, for K (sphere, wall) items, ``R_plane - (M0 + M_Blake)^-1`` of a sphere of radius
    ``a[k]`` at scaled gap ``eps[k]`` from wall ``wall[k]`` (0 bottom, 1 top) into ``out[slot[k]]``
    (S, m, m; the kept components ``sel`` of the 11 full local ones). ``f_plane`` (K, 11): the
    exact sphere-plane scalars (unit radius); ``proj`` (11, 121): the projection of a unit-radius
    resistance (11, 11) for the bottom wall onto its 11 scalars (`wallsd.walls.lubrication.
    _projector`); ``T`` (2, 11, 11, 11): the basis tensors of each wall. Returns the item whose far
    field is not positive definite, or -1."""
    K = eps.shape[0]
    m = sel.shape[0]
    B = _basis()
    P = np.empty((3, 3))
    M = np.empty((11, 11))
    L = np.zeros((11, 11))
    R = np.empty((11, 11))
    g = np.empty(11)
    D = np.empty(11)
    n = np.zeros(3)
    n[1] = 1.0  # the far-field scalars are those of the bottom wall (normal +e_y into the fluid)
    for it in range(K):
        blake_self_mobility(1.0 + eps[it], n, B, P, M)
        if not _spd_inverse_small(M, 11, L, R):
            return it
        for f in range(11):
            v = 0.0
            for i in range(11):
                for j in range(11):
                    v += proj[f, 11 * i + j] * 0.5 * (R[i, j] + R[j, i])
            g[f] = f_plane[it, f] - v
        ai = a[it]
        for i in range(3):
            D[i] = np.sqrt(ai)
        for i in range(3, 11):
            D[i] = ai * np.sqrt(ai)
        w = wall[it]
        s = slot[it]
        for p in range(m):
            ip = sel[p]
            for q in range(m):
                iq = sel[q]
                v1 = 0.0
                v2 = 0.0
                for f in range(11):
                    v1 += g[f] * T[w, f, ip, iq]
                    v2 += g[f] * T[w, f, iq, ip]
                out[s, p, q] += 0.5 * D[ip] * D[iq] * (v1 + v2)
    return -1
