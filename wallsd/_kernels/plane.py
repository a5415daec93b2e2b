"""Pair blocks of a monolayer in the pair's own frame (issue 30).

Every centre at z = 0 and the components even under z -> -z kept (`wallsd.dofs`, "monolayer":
U_x, U_y, Omega_z and the strain components (xx - yy)/sqrt2, (xy + yx)/sqrt2, (xx + yy - 2zz)/sqrt6,
numbered 0..5 here): a pair block depends on the direction e = (cos t, sin t, 0) of the line of
centres only through the rotation about z that takes e_x to e, which acts on these six components
as Q(t) = diag(R(t), 1, R(2t), 1) (R the 2 x 2 rotation; a strain's (xx - yy, xy) pair turns by
2t). So a block is Q(t) B Q(t)^T with B its value for e = e_x, where most entries vanish: the
closed forms below are the general kernels' formulas (`wallsd._kernels.mobility.pair_block_work`,
`wallsd._kernels.lubrication._row_blocks`; Durlofsky, Brady & Bossis 1987; Jeffrey & Onishi 1984,
Jeffrey 1992) evaluated at e = e_x, tested entry by entry against those kernels in any direction.
About a tenth of the general kernels' work, for the monolayer's far field and lubrication.

The canonical projector blocks of the strain-strain terms (B_m : D_k : B_n, m, n = 0, 1, 2, at
e = e_x; Jeffrey 1992's D0, D1, D2): D0 = [[3/4, 0, s], [0, 0, 0], [s, 0, 1/4]] with
s = sqrt(3)/4, D1 = [[0, 0, 0], [0, 1, 0], [0, 0, 0]], D2 = I - D0 - D1 on these three.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from .lubrication import _spd_inverse_small, first_failure
from .slit import _balanced_row, image_terms

#: The monolayer's components among the 11 full local ones (`wallsd.dofs`): the six of this module.
PLANE_LOCAL = (0, 1, 5, 6, 7, 8)

PI = np.pi
S2 = np.sqrt(2.0)
S3 = np.sqrt(3.0)
S6 = np.sqrt(6.0)


@njit(cache=True)
def plane_rotation(c, s, Q):
    """Q (6, 6) = diag(R(t), 1, R(2t), 1) for cos t = c, sin t = s."""
    for i in range(6):
        for j in range(6):
            Q[i, j] = 0.0
    Q[0, 0] = c
    Q[0, 1] = -s
    Q[1, 0] = s
    Q[1, 1] = c
    Q[2, 2] = 1.0
    c2 = c * c - s * s
    s2 = 2.0 * s * c
    Q[3, 3] = c2
    Q[3, 4] = -s2
    Q[4, 3] = s2
    Q[4, 4] = c2
    Q[5, 5] = 1.0


@njit(cache=True)
def _strain_block(k0, k1, k2, out, r0, c0):
    """out[r0 + m, c0 + n] = B_m : (k0 D0 + k1 D1 + k2 D2) : B_n at e = e_x (module docstring)."""
    s = 0.25 * S3
    out[r0, c0] = 0.75 * k0 + 0.25 * k2
    out[r0, c0 + 2] = s * (k0 - k2)
    out[r0 + 2, c0] = s * (k0 - k2)
    out[r0 + 2, c0 + 2] = 0.25 * k0 + 0.75 * k2
    out[r0 + 1, c0 + 1] = k1
    out[r0, c0 + 1] = 0.0
    out[r0 + 1, c0] = 0.0
    out[r0 + 1, c0 + 2] = 0.0
    out[r0 + 2, c0 + 1] = 0.0


@njit(cache=True)
def canonical_mobility(r, aa, ab, M):
    """M (6, 6): the DBB87 far-field mobility block, rows sphere a (U_x, U_y, Omega_z, E), columns
    sphere b (F_x, F_y, L_z, S), for x_a - x_b = r e_x (internal signs of `pair_block_work`)."""
    for i in range(6):
        for j in range(6):
            M[i, j] = 0.0
    c8 = 1.0 / (8.0 * PI)
    r2 = r * r
    r3 = r2 * r
    asum = aa * aa + ab * ab
    cEF = (aa * aa / 10.0 + ab * ab / 6.0) / r2
    cUS = (aa * aa / 6.0 + ab * ab / 10.0) / r2
    c = asum / r2
    M[0, 0] = c8 / r * (2.0 - 2.0 * asum / (3.0 * r2))
    M[1, 1] = c8 / r * (1.0 + asum / (3.0 * r2))
    M[2, 2] = -1.0 / (16.0 * PI * r3)
    M[1, 2] = c8 / r2  # U_y from L_z
    M[2, 1] = -c8 / r2  # Omega_z from F_y
    gE = c8 / r2 * (-3.0 + 18.0 * cEF)
    M[3, 0] = gE / S2  # E from F
    M[5, 0] = gE / S6
    M[4, 1] = -6.0 * S2 * cEF * c8 / r2
    gU = -c8 / r2 * (-3.0 + 18.0 * cUS)
    M[0, 3] = gU / S2  # U from S
    M[0, 5] = gU / S6
    M[1, 4] = 6.0 * S2 * cUS * c8 / r2
    el = -3.0 * S2 / (16.0 * PI * r3)
    M[4, 2] = el  # E from L_z
    M[2, 4] = el  # Omega_z from S
    k0 = c8 / r3 * (-6.0 + 36.0 * c / 5.0)
    k1 = c8 / r3 * (3.0 - 24.0 * c / 5.0)
    k2 = c8 / r3 * (6.0 * c / 5.0)
    _strain_block(k0, k1, k2, M, 3, 3)


@njit(cache=True)
def _rotate(Q, B, W, out, n):
    """out[:n, :n] = Qn B Qn^T, Qn = diag(Q, ..., Q) (n / 6 copies), W scratch (n, n)."""
    for i in range(n):
        bi = (i // 6) * 6
        for j in range(n):
            v = 0.0
            for k in range(bi, bi + 6):
                v += Q[i - bi, k - bi] * B[k, j]
            W[i, j] = v
    for i in range(n):
        for j in range(n):
            bj = (j // 6) * 6
            v = 0.0
            for k in range(bj, bj + 6):
                v += W[i, k] * Q[j - bj, k - bj]
            out[i, j] = v


@njit(cache=True)
def plane_self_block(a, M):
    """M (6, 6): the isolated-sphere mobility of radius a in the monolayer components."""
    for i in range(6):
        for j in range(6):
            M[i, j] = 0.0
    M[0, 0] = 1.0 / (6.0 * PI * a)
    M[1, 1] = M[0, 0]
    M[2, 2] = 1.0 / (8.0 * PI * a * a * a)
    for m in range(3):
        M[3 + m, 3 + m] = 3.0 / (20.0 * PI * a * a * a)


@njit(cache=True, parallel=True)
def plane_sphere_sphere(pos, radii, kept, L, images, nodes, weights, gauge, out):
    """`wallsd._kernels.slit.assemble_sphere_sphere` for a monolayer (every z = 0) in the kept
    monolayer components ``kept`` (indices into the six of this module): the periodic DBB87 blocks
    of every pair (b >= a, mirrored), each image's block rotated from the pair's frame. Threads
    over rows; every entry is written by one thread."""
    n = pos.shape[0]
    m = kept.shape[0]
    nt = 1 + 2 * (nodes.shape[0] - 1) + 2 * (nodes.shape[1] - 1)
    for k in prange(n):
        a = _balanced_row(k, n)
        B = np.empty((6, 6))
        Q = np.empty((6, 6))
        W = np.empty((6, 6))
        blk = np.empty((6, 6))
        acc = np.empty((6, 6))
        ts = np.empty(nt)
        ws = np.empty(nt)
        for b in range(a, n):
            for i in range(6):
                for j in range(6):
                    acc[i, j] = 0.0
            dy = pos[a, 1] - pos[b, 1]
            cnt, hsum, x0 = image_terms(pos[a, 0] - pos[b, 0], dy * dy, 0.0, L, images, nodes, weights, ts, ws)
            for t in range(cnt):
                if a == b and t == 0:
                    plane_self_block(radii[a], blk)
                else:
                    ex = pos[a, 0] - (pos[b, 0] + ts[t] * L)
                    r = np.sqrt(ex * ex + dy * dy)
                    canonical_mobility(r, radii[a], radii[b], B)
                    plane_rotation(ex / r, dy / r, Q)
                    _rotate(Q, B, W, blk, 6)
                for i in range(6):
                    for j in range(6):
                        acc[i, j] += ws[t] * blk[i, j]
            # the divergent constants and the gauge on U-F (x, y; `_regularise` on the full layout)
            c = gauge - hsum / (8.0 * PI)
            acc[0, 0] += 2.0 * c
            acc[1, 1] += c
            for p in range(m):
                for q in range(m):
                    v = acc[kept[p], kept[q]]
                    out[a * m + p, b * m + q] = v
                    out[b * m + q, a * m + p] = v


@njit(cache=True)
def _plane_rows(a, f, w, R, r0, c0):
    """Rows (F_x, F_y, L_z, S) of a row sphere of radius ``a`` with scalars ``f`` (22,), columns
    (U_x, U_y, Omega_z, E) of itself (w = 0) or of the other sphere (w = 1), for the direction
    e_x from the row sphere to the other; only the F/U, L/U, L/Omega, S/U, S/Omega, S/E entries
    (the rest follow by the symmetry of R)."""
    XA, YA, YB, XC, YC = f[0 + w], f[2 + w], f[4 + w], f[6 + w], f[8 + w]
    XG, YG, YH, XM, YM, ZM = f[10 + w], f[12 + w], f[14 + w], f[16 + w], f[18 + w], f[20 + w]
    a2 = a * a
    a3 = a2 * a
    R[r0, c0] = 6.0 * PI * a * XA
    R[r0, c0 + 1] = 0.0
    R[r0 + 1, c0] = 0.0
    R[r0 + 1, c0 + 1] = 6.0 * PI * a * YA
    R[r0 + 2, c0] = 0.0
    R[r0 + 2, c0 + 1] = -4.0 * PI * a2 * YB
    R[r0 + 2, c0 + 2] = 8.0 * PI * a3 * YC
    R[r0 + 3, c0] = 4.0 * PI * a2 * XG / S2
    R[r0 + 4, c0] = 0.0
    R[r0 + 5, c0] = 4.0 * PI * a2 * XG / S6
    R[r0 + 3, c0 + 1] = 0.0
    R[r0 + 4, c0 + 1] = 4.0 * S2 * PI * a2 * YG
    R[r0 + 5, c0 + 1] = 0.0
    R[r0 + 3, c0 + 2] = 0.0
    R[r0 + 4, c0 + 2] = 8.0 * S2 * PI * a3 * YH
    R[r0 + 5, c0 + 2] = 0.0
    cm = 20.0 / 3.0 * PI * a3
    _strain_block(cm * XM, cm * YM, cm * ZM, R, r0 + 3, c0 + 3)


@njit(cache=True)
def canonical_pair_resistance(a1, a2, f1, f2, R):
    """R (12, 12): the exact two-sphere resistance in the monolayer components, rows (F, L, S) of
    sphere 1 then 2, columns (U, Omega, -E) of 1 then 2, for x_2 - x_1 = r e_x (the layout and
    signs of `wallsd._kernels.lubrication.exact_pair_resistance`)."""
    _plane_rows(a1, f1, 0, R, 0, 0)
    _plane_rows(a1, f1, 1, R, 0, 6)
    # sphere 2 sees the other along -e_x: its rows at +e_x turned by pi (U_x, U_y change sign)
    _plane_rows(a2, f2, 0, R, 6, 6)
    _plane_rows(a2, f2, 1, R, 6, 0)
    for i in range(6):  # (the entries not written yet are filled below)
        si = -1.0 if i < 2 else 1.0
        for j in range(12):
            R[6 + i, j] *= si * (-1.0 if j % 6 < 2 else 1.0)
    # the rest by the symmetry of R: F from Omega = (L from U)^T, F from E = (S from U)^T,
    # L from E = (S from Omega)^T, each of the transposed sphere pair
    for p in range(2):
        for q in range(2):
            rp = 6 * p
            cq = 6 * q
            for i in range(2):
                R[rp + i, cq + 2] = R[cq + 2, rp + i]
                for m in range(3):
                    R[rp + i, cq + 3 + m] = R[cq + 3 + m, rp + i]
            for m in range(3):
                R[rp + 2, cq + 3 + m] = R[cq + 3 + m, rp + 2]


@njit(cache=True)
def canonical_pair_mobility(a1, a2, r, M, B):
    """M (12, 12): the two-sphere far-field mobility in the monolayer components for x_2 - x_1 =
    r e_x (`wallsd._kernels.lubrication.pair_far_field_mobility`'s layout). B (6, 6) scratch."""
    for i in range(12):
        for j in range(12):
            M[i, j] = 0.0
    plane_self_block(a1, B)
    for i in range(6):
        for j in range(6):
            M[i, j] = B[i, j]
    plane_self_block(a2, B)
    for i in range(6):
        for j in range(6):
            M[6 + i, 6 + j] = B[i, j]
    # rows of 1, columns of 2: x_1 - x_2 = -r e_x, the canonical block turned by pi
    canonical_mobility(r, a1, a2, B)
    for i in range(6):
        si = -1.0 if i < 2 else 1.0
        for j in range(6):
            sj = -1.0 if j < 2 else 1.0
            M[i, 6 + j] = si * sj * B[i, j]
            M[6 + j, i] = si * sj * B[i, j]


@njit(cache=True, parallel=True)
def plane_pair_corrections(x1s, a1s, x2s, a2s, f1s, f2s, kept, D):
    """`wallsd._kernels.lubrication.pair_corrections_kernel` for coplanar pairs (every z equal) in
    the kept monolayer components ``kept`` (indices into the six of this module, per sphere):
    R2B - (M2 on the kept block)^-1 in the pair's frame, rotated to the lab. D (P, 2k, 2k).
    Returns the index of a pair whose mobility block is not positive definite, or -1."""
    P = x1s.shape[0]
    k = kept.shape[0]
    nk = 2 * k
    chunk = 16
    nchunks = (P + chunk - 1) // chunk
    bad = np.full(nchunks, -1, dtype=np.int64)
    for c in prange(nchunks):
        R = np.empty((12, 12))
        M = np.empty((12, 12))
        B = np.empty((6, 6))
        Mk = np.empty((nk, nk))
        Lw = np.zeros((nk, nk))
        Rinf = np.empty((nk, nk))
        Dc = np.zeros((12, 12))
        W = np.empty((12, 12))
        out = np.empty((12, 12))
        Q = np.empty((6, 6))
        idx = np.empty(nk, dtype=np.int64)
        for i in range(k):
            idx[i] = kept[i]
            idx[k + i] = 6 + kept[i]
        for p in range(c * chunk, min(P, (c + 1) * chunk)):
            ex = x2s[p, 0] - x1s[p, 0]
            ey = x2s[p, 1] - x1s[p, 1]
            r = np.sqrt(ex * ex + ey * ey)
            canonical_pair_resistance(a1s[p], a2s[p], f1s[p], f2s[p], R)
            canonical_pair_mobility(a1s[p], a2s[p], r, M, B)
            for i in range(nk):
                for j in range(nk):
                    Mk[i, j] = M[idx[i], idx[j]]
            if not _spd_inverse_small(Mk, nk, Lw, Rinf):
                bad[c] = p
                continue
            for i in range(12):
                for j in range(12):
                    Dc[i, j] = 0.0
            for i in range(nk):
                for j in range(nk):
                    Dc[idx[i], idx[j]] = R[idx[i], idx[j]] - Rinf[i, j]
            plane_rotation(ex / r, ey / r, Q)
            _rotate(Q, Dc, W, out, 12)
            for i in range(nk):
                for j in range(nk):
                    D[p, i, j] = out[idx[i], idx[j]]
    return first_failure(bad)
