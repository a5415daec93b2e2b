"""Grand mobility of spheres and wall patches in an x-periodic cell: free-space Stokeslet with
periodic images |n| <= M (see wallsd/slit.py for the formulation).

* sphere-sphere: DBB87 pair blocks summed over images (self images included);
* sphere-patch: the DBB87 rows of the receiving sphere for a point force (source radius 0),
  averaged over the patch by tensor Gauss quadrature; a patch larger than half its distance
  to the sphere centre is split (the centre is at least one radius from the wall, so the
  integrand is never singular); the transposed block holds the same numbers;
* patch-patch: the Galerkin average (1/(A_p A_q)) int int J, closed form for coplanar pairs
  closer than 4 patch sizes (wallsd._kernels.patches), Gauss quadrature otherwise.

mu = 1. Patches are axis-aligned rectangles (x0, x1, z0, z1) on planes y = ys[p].
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from .mobility import pair_block_work, pair_scratch, self_block
from .patches import galerkin_stokeslet

PI = np.pi
NEAR_SIZES = 4.0


@njit(cache=True)
def _stokeslet(r, out):
    rn = np.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
    c = 1.0 / (8.0 * PI)
    for i in range(3):
        for j in range(3):
            out[i, j] = c * ((1.0 if i == j else 0.0) / rn + r[i] * r[j] / (rn * rn * rn))


@njit(cache=True)
def patch_patch_block(P, yP, Q, yQ, shift, gx, gw, out, Qs, r, t):
    """Galerkin-averaged Stokeslet (3, 3): mean velocity over P due to a unit force spread over
    Q shifted by ``shift`` in x. Qs (4,), r (3,), t (3, 3) are scratch."""
    Qs[0] = Q[0] + shift
    Qs[1] = Q[1] + shift
    Qs[2] = Q[2]
    Qs[3] = Q[3]
    dx = 0.5 * (P[0] + P[1] - Qs[0] - Qs[1])
    dz = 0.5 * (P[2] + P[3] - Qs[2] - Qs[3])
    dy = yP - yQ
    d = np.sqrt(dx * dx + dy * dy + dz * dz)
    size = max(np.hypot(P[1] - P[0], P[3] - P[2]), np.hypot(Q[1] - Q[0], Q[3] - Q[2]))
    if dy == 0.0 and d < NEAR_SIZES * size:
        galerkin_stokeslet(P, Qs, out)
        return
    for i in range(3):
        for j in range(3):
            out[i, j] = 0.0
    ng = gx.shape[0]
    for a in range(ng):
        xp = P[0] + 0.5 * (gx[a] + 1.0) * (P[1] - P[0])
        for b in range(ng):
            zp = P[2] + 0.5 * (gx[b] + 1.0) * (P[3] - P[2])
            for c in range(ng):
                xq = Qs[0] + 0.5 * (gx[c] + 1.0) * (Qs[1] - Qs[0])
                for e in range(ng):
                    zq = Qs[2] + 0.5 * (gx[e] + 1.0) * (Qs[3] - Qs[2])
                    r[0] = xp - xq
                    r[1] = dy
                    r[2] = zp - zq
                    _stokeslet(r, t)
                    w = gw[a] * gw[b] * gw[c] * gw[e] / 16.0
                    for i in range(3):
                        for j in range(3):
                            out[i, j] += w * t[i, j]


@njit(cache=True)
def _balanced_row(k, n):
    """Row for loop index k of a triangular (q >= p) loop over n rows, interleaving short and
    long rows (0, n-1, 1, n-2, ...) so that contiguous chunks of k carry equal work."""
    return k // 2 if k % 2 == 0 else n - 1 - k // 2


@njit(cache=True, parallel=True)
def assemble_patch_patch(rects, ys, L, M, gx, gw, out, r0):
    """out[r0 + 3p + i, r0 + 3q + j] = sum over images of the patch-patch blocks. Threads over
    rows p (pairs q >= p, mirrored): blocks (p, q) and (q, p) are written by row p's thread only."""
    P = rects.shape[0]
    for k in prange(P):
        p = _balanced_row(k, P)
        blk = np.empty((3, 3))
        acc = np.empty((3, 3))
        Qs = np.empty(4)
        r = np.empty(3)
        t = np.empty((3, 3))
        for q in range(p, P):
            acc[:, :] = 0.0
            for n in range(-M, M + 1):
                patch_patch_block(rects[p], ys[p], rects[q], ys[q], n * L, gx, gw, blk, Qs, r, t)
                acc += blk
            for i in range(3):
                for j in range(3):
                    out[r0 + 3 * p + i, r0 + 3 * q + j] = acc[i, j]
                    out[r0 + 3 * q + j, r0 + 3 * p + i] = acc[i, j]


SQ2 = np.sqrt(2.0)
SQ6 = np.sqrt(6.0)


@njit(cache=True)
def add_point_force_rows(xa, aa, yv, w, out):
    """out (11, 3) += w times the DBB87 rows of sphere (xa, radius aa) for a unit point force at
    ``yv`` (a source of radius 0): the same numbers as the F columns of `pair_block_work` with
    source radius 0, for a fraction of the work. With r = xa - yv (mu = 1):

        U = (1 + aa^2/6 Lap) J F,   Omega = (F x r) / (8 pi r^3),
        E = (1 + aa^2/10 Lap) e,    e_ik = (r.F)(delta_ik - 3 r_i r_k / r^2) / (8 pi r^3),
        Lap J_ij = (delta_ij/r^3 - 3 r_i r_j/r^5) / (4 pi),
        Lap e_ik = -(3 (F_i r_k + F_k r_i + delta_ik r.F)/r^5 - 15 r_i r_k r.F/r^7) / (4 pi).

    For a unit force along j, E_ik = A r_j delta_ik + Bc r_i r_k r_j + D (delta_ij r_k +
    delta_kj r_i) with A = c8/r^3 - 3 c4 f10/r^5, Bc = -3 c8/r^5 + 15 c4 f10/r^7,
    D = -3 c4 f10/r^5; the strain rows are its components in `wallsd.dofs.BASIS` (the A part is
    isotropic and drops out)."""
    r0 = xa[0] - yv[0]
    r1 = xa[1] - yv[1]
    r2 = xa[2] - yv[2]
    rr = r0 * r0 + r1 * r1 + r2 * r2
    ir = 1.0 / np.sqrt(rr)
    ir3 = ir / rr
    ir5 = ir3 / rr
    ir7 = ir5 / rr
    c8 = 1.0 / (8.0 * PI)
    c4 = 1.0 / (4.0 * PI)
    f6 = aa * aa / 6.0
    f10 = aa * aa / 10.0
    # U rows: c8 (d_ij/r + r_i r_j/r^3) + f6 c4 (d_ij/r^3 - 3 r_i r_j/r^5)
    dg = w * (c8 * ir + f6 * c4 * ir3)
    q = w * (c8 * ir3 - 3.0 * f6 * c4 * ir5)
    out[0, 0] += dg + q * r0 * r0
    out[1, 1] += dg + q * r1 * r1
    out[2, 2] += dg + q * r2 * r2
    v = q * r0 * r1
    out[0, 1] += v
    out[1, 0] += v
    v = q * r0 * r2
    out[0, 2] += v
    out[2, 0] += v
    v = q * r1 * r2
    out[1, 2] += v
    out[2, 1] += v
    # Omega_i = eps_ijk F_j r_k / (8 pi r^3)
    o = w * c8 * ir3
    out[3, 1] += o * r2
    out[3, 2] -= o * r1
    out[4, 0] -= o * r2
    out[4, 2] += o * r0
    out[5, 0] += o * r1
    out[5, 1] -= o * r0
    # strain rows
    Bc = w * (-3.0 * c8 * ir5 + 15.0 * c4 * f10 * ir7)
    D = w * (-3.0 * c4 * f10 * ir5)
    e00 = Bc * r0 * r0
    e11 = Bc * r1 * r1
    e22 = Bc * r2 * r2
    e01 = Bc * r0 * r1
    e02 = Bc * r0 * r2
    e12 = Bc * r1 * r2
    i2 = 1.0 / SQ2
    i6 = 1.0 / SQ6
    for j in range(3):
        rj = r0 if j == 0 else (r1 if j == 1 else r2)
        t00 = e00 * rj + (2.0 * D * r0 if j == 0 else 0.0)
        t11 = e11 * rj + (2.0 * D * r1 if j == 1 else 0.0)
        t22 = e22 * rj + (2.0 * D * r2 if j == 2 else 0.0)
        t01 = e01 * rj + (D * r1 if j == 0 else (D * r0 if j == 1 else 0.0))
        t02 = e02 * rj + (D * r2 if j == 0 else (D * r0 if j == 2 else 0.0))
        t12 = e12 * rj + (D * r2 if j == 1 else (D * r1 if j == 2 else 0.0))
        out[6, j] += (t00 - t11) * i2
        out[7, j] += SQ2 * t01
        out[8, j] += (t00 + t11 - 2.0 * t22) * i6
        out[9, j] += SQ2 * t02
        out[10, j] += SQ2 * t12


@njit(cache=True)
def point_force_rows(xa, aa, yv, out):
    """out (11, 3) = the rows of `add_point_force_rows` (weight 1)."""
    for i in range(11):
        for j in range(3):
            out[i, j] = 0.0
    add_point_force_rows(xa, aa, yv, 1.0, out)


@njit(cache=True)
def sphere_patch_rows(xa, aa, R, yq, L, M, gx, gw, out, y):
    """(11, 3) sum over images of the patch-averaged DBB87 rows of sphere (xa, aa) for a unit
    point force spread over rectangle R on y = yq. ``gx, gw`` (5, 7): tensor Gauss rules of
    1, 2, 3, 4 and 6 points in rows 0-4 (padded); column 6 of row 0 holds the distance
    thresholds, in patch sizes (diagonals), t0 < t1 < t2 < t3 in gw[0, 1:5]: 6 points within t0
    sizes (patches split to half the distance), 4 within t1, 3 within t2, 2 within t3, 1 beyond
    (see `wallsd.walls.slit.SPHERE_PATCH_RULE` for the values and their measured error).
    ``y`` (3,) scratch."""
    y[1] = yq
    lx = R[1] - R[0]
    lz = R[3] - R[2]
    size = np.hypot(lx, lz)
    t0, t1, t2, t3 = gw[0, 1], gw[0, 2], gw[0, 3], gw[0, 4]
    for i in range(11):
        for j in range(3):
            out[i, j] = 0.0
    for n in range(-M, M + 1):
        cx = 0.5 * (R[0] + R[1]) + n * L
        cz = 0.5 * (R[2] + R[3])
        dist = np.sqrt((xa[0] - cx) ** 2 + (xa[1] - yq) ** 2 + (xa[2] - cz) ** 2)
        if dist < t0 * size:
            rule = 4
        elif dist < t1 * size:
            rule = 3
        elif dist < t2 * size:
            rule = 2
        elif dist < t3 * size:
            rule = 1
        else:
            rule = 0
        ng = (1, 2, 3, 4, 6)[rule]
        k = 1
        while size / k > 0.5 * dist and k < 64:
            k *= 2
        norm = 1.0 / (4.0 * k * k)  # the product Gauss weights over the k x k sub-patches sum to 4 k^2
        for sx in range(k):
            for sz in range(k):
                for p1 in range(ng):
                    y[0] = R[0] + n * L + lx * (sx + 0.5 * (gx[rule, p1] + 1.0)) / k
                    for p2 in range(ng):
                        y[2] = R[2] + lz * (sz + 0.5 * (gx[rule, p2] + 1.0)) / k
                        add_point_force_rows(xa, aa, y, gw[rule, p1] * gw[rule, p2] * norm, out)


@njit(cache=True, parallel=True)
def assemble_sphere_patch(pos, radii, local, rects, ys, L, M, gx, gw, out):
    """out (n m, 3 P): sphere rows (local components) x patch columns (threads over spheres;
    each entry is written by one thread, so the result does not depend on the thread count)."""
    n = pos.shape[0]
    m = local.shape[0]
    P = rects.shape[0]
    for a in prange(n):
        blk = np.empty((11, 3))
        y = np.empty(3)
        for q in range(P):
            sphere_patch_rows(pos[a], radii[a], rects[q], ys[q], L, M, gx, gw, blk, y)
            for pi in range(m):
                for j in range(3):
                    out[a * m + pi, 3 * q + j] = blk[local[pi], j]


@njit(cache=True, parallel=True)
def assemble_sphere_sphere(pos, radii, local, L, M, out):
    """Periodic DBB87 sphere-sphere blocks (self images included). Threads over rows a (pairs
    b >= a, mirrored): the blocks (a, b) and (b, a) are written by row a's thread only."""
    n = pos.shape[0]
    m = local.shape[0]
    for k in prange(n):
        a = _balanced_row(k, n)
        B, blk, e, EF, US, EL, ES = pair_scratch()
        acc = np.empty((11, 11))
        xb = np.empty(3)
        for b in range(a, n):
            for i in range(11):
                for j in range(11):
                    acc[i, j] = 0.0
            for s in range(-M, M + 1):
                if a == b and s == 0:
                    self_block(radii[a], blk)
                else:
                    xb[0] = pos[b, 0] + s * L
                    xb[1] = pos[b, 1]
                    xb[2] = pos[b, 2]
                    pair_block_work(pos[a], radii[a], xb, radii[b], B, blk, e, EF, US, EL, ES)
                for i in range(11):
                    for j in range(11):
                        acc[i, j] += blk[i, j]
            for p in range(m):
                for q in range(m):
                    v = acc[local[p], local[q]]
                    out[a * m + p, b * m + q] = v
                    out[b * m + q, a * m + p] = v
