"""The continuous slit's reflection in Fourier space, and its FTS moments (issue 28, item 2).

Two parallel no-slip walls y = 0 and y = H (H may be ``inf``: one wall, Blake 1971), mu = 1. A
point force f exerted ON the fluid at x0 gives u(x) = G(x, x0) f with G = Oseen + R, R the
reflection: a regular Stokes flow in the slit that cancels the Oseen field on both walls. In
the 2D Fourier transform over the wall plane, u(x) = (1 / 4 pi^2) int d^2k e^(i k.(rho - rho0))
u^(k, y), the frame (l = k / |k|, e_y, t = e_y x l) separates R into

* a poloidal part (l, y), from one scalar: with Gamma the Green's function of (D^2 - k^2)^2
  with u = Du = 0 on both walls (D = d/dy), u_y = k^2 f_y Gamma - i k f_l d_y0 Gamma and
  u_l = (i / k) D u_y (continuity), i.e. G_yy = k^2 Gamma, G_ly = i k d_y Gamma,
  G_yl = -i k d_y0 Gamma, G_ll = d_y d_y0 Gamma; free space Gamma_f = (1 + k|Y|) e^(-k|Y|)
  / (4 k^3), Y = y - y0 (the Oseen transform of tools/two_walls/greens.py: ll = (1 - k|Y|)
  e / 4k, yy = (1 + k|Y|) e / 4k, ly = yl = -i Y e / 4);
* a toroidal part (t): the Dirichlet Green's function of D^2 - k^2; free e^(-k|Y|) / (2k).

The reflections Gamma_R = Gamma - Gamma_f and T_R are homogeneous solutions in y and in y0, so
they are bilinear forms in the basis phi = (e^(-k(H-y)), k(H-y) e^(-k(H-y)), e^(-ky),
k y e^(-ky)) (psi = its first and third members for T_R), with closed-form coefficients
(derived here, by the mirror y -> H - y into even and odd parts; h = kH, E = e^-h):

    4 k^3 Gamma_R = -[c_pp p p0 + (1 - E)(q p0 + p q0) + 2 q q0] / (2 d_e)
                    + [c_rr r r0 - (1 + E)(s r0 + r s0) - 2 s s0] / (2 d_o),
    p, q = phi_1 + phi_3, phi_2 + phi_4;  r, s = phi_1 - phi_3, phi_2 - phi_4;
    c_pp = (h - 1) E + 1,  c_rr = (h - 1) E - 1,  d_e = 1 - E^2 + 2hE,  d_o = 1 - E^2 - 2hE
    2 k (1 - E^2) T_R = -psi_a psi_a0 - psi_b psi_b0 + E (psi_a psi_b0 + psi_b psi_a0)

(d_o = 2 E (sinh h - h) by its series for h < 1). As H -> inf only the phi_3, phi_4 terms
stay: Blake's image. This is the Fourier form of Liron & Mochon (1976) (also Bhattacharya,
Blawzdziewicz & Wajnryb, J. Comput. Phys. 212, 2006), re-derived; tools/two_walls/greens.py
(an earlier, independent derivation by a 4 x 4 solve per k) is the tests' cross-check.

**Moments.** The DBB87 FTS rows of a sphere of radius a are the operators U = (1 + a^2/6 lap) u,
Omega = curl u / 2, E = (1 + a^2/10 lap) sym grad u (B_m : grad u in the basis of
`wallsd.dofs`); the columns are the same operators on the source point (F, L, S exerted on the
fluid), so the block is P_a(d_x) P_b(d_x0) G, symmetric by reciprocity. In Fourier space
d_x, d_z -> i k_x, i k_z, d_x0, d_z0 -> -i k_x, -i k_z, lap = D^2 - k^2, D exact on the basis;
the reflection is regular in the slit, so its Faxen Laplacians are exact. A block is then
Z_r(y) C Z_s(y0)^T with Z (11 x 6) per wavevector: rank 6. The angular integral is exact
(the integrand is a trigonometric polynomial of degree <= 4 in the direction of k: ANGLES
samples, harmonics n = -4..4, int e^(i k rho cos(phi - theta)) e^(i n phi) = 2 pi i^|n|
J_|n|(k rho) e^(i n theta)); the k integral is a composite Gauss rule (`hankel_rule`).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import jv

from ..dofs import BASIS

#: Directions of k sampled for the exact angular integral (>= 9 for degree 4).
ANGLES = 10
_EPS3 = np.zeros((3, 3, 3))
_EPS3[0, 1, 2] = _EPS3[1, 2, 0] = _EPS3[2, 0, 1] = 1.0
_EPS3[0, 2, 1] = _EPS3[2, 1, 0] = _EPS3[1, 0, 2] = -1.0


def _sinh_minus(h):
    """sinh h - h, by its series below h = 1 (no cancellation)."""
    h = np.asarray(h, float)
    out = np.sinh(h) - h
    small = h < 1.0
    if np.any(small):
        x = h[small]
        x2 = x * x
        term = x * x2 / 6.0
        acc = term.copy()
        for n in range(2, 12):
            term = term * x2 / ((2 * n) * (2 * n + 1))
            acc += term
        out[small] = acc
    return out


def coefficients(k, H):
    """(C (nk, 4, 4), Ct (nk, 2, 2)): Gamma_R = phi(y)^T C phi(y0), T_R = psi(y)^T Ct psi(y0)
    for wavenumbers k > 0 (nk,) and the gap H (``inf``: one wall y = 0)."""
    k = np.asarray(k, float).reshape(-1)
    up = np.array([1.0, 0.0, 1.0, 0.0])
    uq = np.array([0.0, 1.0, 0.0, 1.0])
    ur = np.array([1.0, 0.0, -1.0, 0.0])
    us = np.array([0.0, 1.0, 0.0, -1.0])

    def outer(a, b):
        return np.multiply.outer(a, b) + np.multiply.outer(b, a)

    if math.isinf(H):
        E = np.zeros_like(k)
        hE = np.zeros_like(k)
        de = np.ones_like(k)
        do = np.ones_like(k)
    else:
        h = k * H
        E = np.exp(-h)
        hE = h * E
        de = 1.0 - E * E + 2.0 * hE
        do = 1.0 - E * E - 2.0 * hE
        small = h < 1.0  # the series there (no cancellation); sinh overflows at large k H, so only there
        do[small] = 2.0 * E[small] * _sinh_minus(h[small])
    cpp = hE - E + 1.0
    crr = hE - E - 1.0
    ev = (cpp[:, None, None] * np.outer(up, up) + (1.0 - E)[:, None, None] * outer(uq, up)
          + 2.0 * np.outer(uq, uq)) / (2.0 * de)[:, None, None]
    od = (crr[:, None, None] * np.outer(ur, ur) - (1.0 + E)[:, None, None] * outer(us, ur)
          - 2.0 * np.outer(us, us)) / (2.0 * do)[:, None, None]
    C = (od - ev) / (4.0 * k**3)[:, None, None]
    Ct = np.empty((len(k), 2, 2))
    den = 2.0 * k * (1.0 - E * E)
    Ct[:, 0, 0] = Ct[:, 1, 1] = -1.0 / den
    Ct[:, 0, 1] = Ct[:, 1, 0] = E / den
    return C, Ct


def basis(k, H, y, order):
    """(phi (nk, ny, order + 1, 4), psi (nk, ny, order + 1, 2)): D^n of the basis functions at
    heights y (ny,), n = 0..order. D^n phi_1 = k^n phi_1, D^n phi_2 = k^n (phi_2 - n phi_1),
    D^n phi_3 = (-k)^n phi_3, D^n phi_4 = (-k)^n (phi_4 - n phi_3); psi = (phi_1, phi_3)."""
    k = np.asarray(k, float).reshape(-1, 1)
    y = np.asarray(y, float).reshape(1, -1)
    n = np.arange(order + 1)
    kn = k[..., None] ** n                                      # (nk, 1, n)
    mkn = (-k[..., None]) ** n
    E3 = np.exp(-k * y)
    f4 = k * y * E3
    if math.isinf(H):
        E1 = np.zeros_like(E3)
        f2 = np.zeros_like(E3)
    else:
        E1 = np.exp(-k * (H - y))
        f2 = k * (H - y) * E1
    phi = np.empty(E3.shape + (order + 1, 4))
    phi[..., 0] = kn * E1[..., None]
    phi[..., 1] = kn * (f2[..., None] - n * E1[..., None])
    phi[..., 2] = mkn * E3[..., None]
    phi[..., 3] = mkn * (f4[..., None] - n * E3[..., None])
    return phi, phi[..., [0, 2]]


def operators(kx, kz, a, sign):
    """The DBB87 rows (sign = +1, a receiver) or columns (sign = -1, a source) as polynomials in
    D: P (..., 11, 3, 4) complex, P[p, alpha, d] the coefficient of D^d u_alpha in component p,
    for wavevectors (kx, kz) (...) and radius a. Gradient (sign i kx, D, sign i kz)."""
    kx = np.asarray(kx, float)
    kz = np.asarray(kz, float)
    k2 = kx * kx + kz * kz
    P = np.zeros(kx.shape + (11, 3, 4), complex)
    grad = [(sign * 1j * kx, 0), (np.ones_like(kx), 1), (sign * 1j * kz, 0)]  # (coefficient, D power)
    for al in range(3):
        P[..., al, al, 0] = 1.0 - a * a * k2 / 6.0
        P[..., al, al, 2] = a * a / 6.0
    for i in range(3):
        for j in range(3):
            for m in range(3):
                if _EPS3[i, j, m]:
                    c, d = grad[j]
                    P[..., 3 + i, m, d] += 0.5 * _EPS3[i, j, m] * c
    for mm in range(5):
        for j in range(3):
            for kk in range(3):
                b = BASIS[mm, j, kk]
                if b:
                    c, d = grad[kk]
                    P[..., 6 + mm, j, d] += b * c * (1.0 - a * a * k2 / 10.0)
                    P[..., 6 + mm, j, d + 2] += b * c * a * a / 10.0
    return P


def factors(kx, kz, H, y, a, sign):
    """Z (..., ny, 11, 6): with C6 = blockdiag(C, Ct), the Fourier reflection block of a
    receiver at y (radius a_r) and a source at y0 (a_s) is Z(y; a_r, +1) C6 Z(y0; a_s, -1)^T.

    kx, kz: (nk, M) wavevectors of magnitude k[:, 0] (the rows of ``kx`` share |k|)."""
    kx = np.asarray(kx, float)
    kz = np.asarray(kz, float)
    k = np.hypot(kx[:, 0], kz[:, 0])
    P = operators(kx, kz, a, sign)                               # (nk, M, 11, 3, 4)
    phi, psi = basis(k, H, y, 4)                                 # (nk, ny, 5, 4), (nk, ny, 5, 2)
    kk = np.hypot(kx, kz)
    l = np.stack([kx / kk, np.zeros_like(kx), kz / kk], -1)      # (nk, M, 3)
    t = np.stack([-kz / kk, np.zeros_like(kx), kx / kk], -1)
    # poloidal: sum_{alpha, d} P (l_alpha phi^(d+1) - sign i k e_y,alpha phi^(d))
    Pl = np.einsum("kmpad,kma->kmpd", P, l)
    Py = P[..., 1, :]
    Z = np.empty(kx.shape + (phi.shape[1], 11, 6), complex)
    Z[..., :4] = (np.einsum("kmpd,kydi->kmypi", Pl, phi[:, :, 1:5])
                  - sign * 1j * k[:, None, None, None, None] * np.einsum("kmpd,kydi->kmypi", Py, phi[:, :, 0:4]))
    Pt = np.einsum("kmpad,kma->kmpd", P, t)
    Z[..., 4:] = np.einsum("kmpd,kydi->kmypi", Pt, psi[:, :, 0:4])
    return Z


def c6(k, H):
    """blockdiag(C, Ct) (nk, 6, 6)."""
    C, Ct = coefficients(k, H)
    out = np.zeros((len(C), 6, 6))
    out[:, :4, :4] = C
    out[:, 4:, 4:] = Ct
    return out


def directions(k, M=ANGLES):
    """(kx, kz) (nk, M) on the circles |k| = k at the angles 2 pi m / M."""
    ph = 2.0 * np.pi * np.arange(M) / M
    k = np.asarray(k, float).reshape(-1, 1)
    return k * np.cos(ph), k * np.sin(ph)


def hankel_rule(s_min, rho_max, *, tmax=60.0, panel=1.0, order=8):
    """(k, w): composite Gauss-Legendre in t = k s_min on [0, tmax] (the integrands fall off
    like t^6 e^-t at most: 60 leaves 1e-16), panels of width min(panel, 3 s_min / rho_max) in t
    (at most 3 radians of J_n(k rho) per panel)."""
    width = min(panel, 3.0 * s_min / max(rho_max, 1e-300))
    npan = int(math.ceil(tmax / width))
    g, w = np.polynomial.legendre.leggauss(order)
    e = np.linspace(0.0, tmax, npan + 1)
    a, b = e[:-1, None], e[1:, None]
    t = (0.5 * (b - a) * g + 0.5 * (a + b)).ravel()
    wt = (0.5 * (b - a) * w).ravel()
    return t / s_min, wt / s_min


def _angular_weights(k, w, rho, theta, M):
    """W (nv, nk, M) complex: block(v) = Re sum_{k, m} W F(k, phi_m), the exact angular integral
    of the sampled trigonometric polynomial times the Hankel weights w k / (4 pi^2)."""
    ph = 2.0 * np.pi * np.arange(M) / M
    kr = np.multiply.outer(rho, k)                               # (nv, nk)
    W = np.zeros(kr.shape + (M,), complex)
    for n in range(-4, 5):
        J = jv(abs(n), kr) * (1j ** abs(n))
        W += J[..., None] * np.exp(1j * n * (theta[:, None, None] - ph[None, None, :]))
    return W * (w * k / (4.0 * np.pi**2) * (2.0 * np.pi / M))[None, :, None]


def reflection_blocks(dxz, yr, ys, H, a_r, a_s, rule, *, chunk=32, M=ANGLES):
    """The reflection's 11 x 11 FTS blocks (real space, no periodicity), internal DBB87 signs.

    dxz : (nv, 2) in-plane separations (x_r - x_s, z_r - z_s); yr (nr,), ys (ns,) heights of
    receivers (radius a_r) and sources (a_s); rule = (k, w) from `hankel_rule`.
    Returns (nv, nr, ns, 11, 11)."""
    dxz = np.atleast_2d(np.asarray(dxz, float))
    yr = np.atleast_1d(np.asarray(yr, float))
    ys = np.atleast_1d(np.asarray(ys, float))
    rho = np.hypot(dxz[:, 0], dxz[:, 1])
    theta = np.arctan2(dxz[:, 1], dxz[:, 0])
    kq, wq = rule
    out = np.zeros((len(dxz), len(yr) * len(ys) * 121))
    for c0 in range(0, len(kq), chunk):
        k = kq[c0:c0 + chunk]
        kx, kz = directions(k, M)
        Zr = factors(kx, kz, H, yr, a_r, +1)
        Zs = factors(kx, kz, H, ys, a_s, -1)
        F = np.einsum("kmypi,kij,kmzqj->kmyzpq", Zr, c6(k, H), Zs, optimize=True)
        W = _angular_weights(k, wq[c0:c0 + chunk], rho, theta, M).reshape(len(dxz), -1)
        F = F.reshape(W.shape[1], -1)
        out += W.real @ F.real - W.imag @ F.imag
    return out.reshape(len(dxz), len(yr), len(ys), 11, 11)


def _chunk(n_per_k):
    return max(1, int(4e6 // max(n_per_k, 1)))


def _gap(yr, ys, H):
    """s (nr, ns): the distance of a receiver from the nearest wall image of a source."""
    t = np.add.outer(yr, ys)
    return t if math.isinf(H) else np.minimum(t, 2.0 * H - t)


def axis_blocks(rho, yr, ys, H, a_r, a_s, rule, *, tmax=None, M=ANGLES):
    """`reflection_blocks` for separations rho e_x (rho (nv,), of either sign): the harmonics'
    real combination at theta = 0, Re[i^n (f_n + f_-n)] J_n, n = 0..4, one real product per
    chunk of k (a quarter of the general route's work). ``tmax``: a pair (y, y0) takes the nodes
    with k s(y, y0) <= tmax only (its integrand is below e^-tmax t^6 beyond; None: all).
    Returns (nv, nr, ns, 11, 11)."""
    rho = np.atleast_1d(np.asarray(rho, float))
    yr = np.atleast_1d(np.asarray(yr, float))
    ys = np.atleast_1d(np.asarray(ys, float))
    kq, wq = rule
    ph = 2.0 * np.pi * np.arange(M) / M
    s = _gap(yr, ys, H).ravel()
    iy, iz = np.divmod(np.arange(len(yr) * len(ys)), len(ys))
    out = np.zeros((len(rho), len(s), 121))
    chunk = _chunk(M * len(s) * 121)
    for c0 in range(0, len(kq), chunk):
        k, w = kq[c0:c0 + chunk], wq[c0:c0 + chunk]
        P = np.arange(len(s)) if tmax is None else np.nonzero(s * k[0] <= tmax)[0]
        if len(P) == 0:
            break
        kx, kz = directions(k, M)
        Zr = factors(kx, kz, H, yr, a_r, +1)
        Zs = factors(kx, kz, H, ys, a_s, -1)
        F = np.einsum("kmPpi,kij,kmPqj->kmPpq", Zr[:, :, iy[P]], c6(k, H), Zs[:, :, iz[P]],
                      optimize=True).reshape(len(k), M, -1)
        G = np.empty((len(k), 5, F.shape[2]))
        for n in range(5):
            fn = np.einsum("m,kmx->kx", np.exp(-1j * n * ph) / M, F)
            if n == 0:
                G[:, 0] = fn.real
            else:
                fm = np.einsum("m,kmx->kx", np.exp(1j * n * ph) / M, F)
                G[:, n] = ((1j**n) * (fn + fm)).real
        kr = np.multiply.outer(rho, k)
        W = np.stack([jv(n, kr) for n in range(5)], -1) * (w * k / (2.0 * np.pi))[None, :, None]
        out[:, P] += (W.reshape(len(rho), -1) @ G.reshape(-1, G.shape[2])).reshape(len(rho), len(P), 121)
    return out.reshape(len(rho), len(yr), len(ys), 11, 11)


def lattice_vectors(Lx, Lz, kmax):
    """(kx, kz): the reciprocal lattice vectors 2 pi (i / Lx, j / Lz) with 0 < |k| <= kmax in
    the half plane i > 0 or (i = 0, j > 0) (the other half are their negatives)."""
    imax, jmax = int(kmax * Lx / (2 * np.pi)), int(kmax * Lz / (2 * np.pi))
    i, j = np.meshgrid(np.arange(0, imax + 1), np.arange(-jmax, jmax + 1), indexing="ij")
    kx, kz = 2 * np.pi * i.ravel() / Lx, 2 * np.pi * j.ravel() / Lz
    keep = ((i.ravel() > 0) | (j.ravel() > 0)) & (np.hypot(kx, kz) <= kmax)
    return kx[keep], kz[keep]


def periodic_reflection(dxz, yr, ys, H, Lx, Lz, a_r, a_s, *, gauge=0.0, tmax=50.0):
    """The doubly periodic reflection's 11 x 11 blocks by its plane-wave sum (1 / A) [R0 +
    sum_(k != 0) F(k) e^(i k . rho)] - gauge I (U-F), A = Lx Lz, R0 the k = 0 term
    (`mean_mode`); ``gauge`` is the free-space lattice sum's constant (`wallsd.walls.lattice`,
    there H / 2A by default), so that free space + reflection has none;
    the terms fall off like e^(-k s), s = min(y + y0, 2H - y - y0): kept while k s_min <= tmax.
    dxz (nv, 2), yr (nr,), ys (ns,) -> (nv, nr, ns, 11, 11)."""
    dxz = np.atleast_2d(np.asarray(dxz, float))
    yr = np.atleast_1d(np.asarray(yr, float))
    ys = np.atleast_1d(np.asarray(ys, float))
    A = Lx * Lz
    s_min = min(np.min(yr[:, None] + ys[None, :]), np.min(2 * H - yr[:, None] - ys[None, :]))
    kx, kz = lattice_vectors(Lx, Lz, tmax / s_min)
    R0 = mean_mode(yr, ys, H) / A
    for i in range(3):
        R0[..., i, i] -= gauge
    out = np.broadcast_to(R0.reshape(-1), (len(dxz), len(yr) * len(ys) * 121)).copy()
    chunk = _chunk(len(yr) * len(ys) * 121)
    for c0 in range(0, len(kx), chunk):
        qx, qz = kx[c0:c0 + chunk, None], kz[c0:c0 + chunk, None]
        Zr = factors(qx, qz, H, yr, a_r, +1)[:, 0]
        Zs = factors(qx, qz, H, ys, a_s, -1)[:, 0]
        F = np.einsum("kypi,kij,kzqj->kyzpq", Zr, c6(np.hypot(qx[:, 0], qz[:, 0]), H), Zs, optimize=True)
        ph = np.exp(1j * (np.outer(dxz[:, 0], qx[:, 0]) + np.outer(dxz[:, 1], qz[:, 0])))
        F = F.reshape(len(qx), -1)
        out += (2.0 / A) * (ph.real @ F.real - ph.imag @ F.imag)
    return out.reshape(len(dxz), len(yr), len(ys), 11, 11)


def periodic_reflection_grid(nx, nz, yr, ys, H, Lx, Lz, a_r, a_s, *, gauge=0.0, tmax=50.0):
    """`periodic_reflection` on the uniform grid dx = -Lx/2 + p Lx / (nx - 1), dz likewise
    (p < nx, q < nz, both ends included): at these points the phases are (-1)^(i + j) times
    the roots of unity of a (nx - 1) x (nz - 1) DFT, so the lattice modes are folded modulo the
    grid and summed by one inverse FFT (exact: no aliasing error, the sum is that of the
    modes). Returns (nx, nz, nr, ns, 11, 11)."""
    yr = np.atleast_1d(np.asarray(yr, float))
    ys = np.atleast_1d(np.asarray(ys, float))
    Nx, Nz = nx - 1, nz - 1
    A = Lx * Lz
    s_min = _gap(yr, ys, H).min()
    kx, kz = lattice_vectors(Lx, Lz, tmax / s_min)
    ii = np.rint(kx * Lx / (2 * np.pi)).astype(int)
    jj = np.rint(kz * Lz / (2 * np.pi)).astype(int)
    nrs = len(yr) * len(ys) * 121
    acc = np.zeros((Nx, Nz, nrs), complex)
    chunk = _chunk(len(yr) * len(ys) * 121)
    for c0 in range(0, len(kx), chunk):
        qx, qz = kx[c0:c0 + chunk, None], kz[c0:c0 + chunk, None]
        Zr = factors(qx, qz, H, yr, a_r, +1)[:, 0]
        Zs = factors(qx, qz, H, ys, a_s, -1)[:, 0]
        F = np.einsum("kypi,kij,kzqj->kyzpq", Zr, c6(np.hypot(qx[:, 0], qz[:, 0]), H), Zs,
                      optimize=True).reshape(len(qx), -1)
        i, j = ii[c0:c0 + chunk], jj[c0:c0 + chunk]
        sgn = np.where((i + j) % 2 == 0, 1.0, -1.0)[:, None]
        for bi, bj, G in ((i % Nx, j % Nz, sgn * F), ((-i) % Nx, (-j) % Nz, sgn * F.conj())):
            b = bi * Nz + bj                                     # fold: sum the modes per grid mode
            order = np.argsort(b, kind="stable")
            ub, start = np.unique(b[order], return_index=True)
            acc.reshape(Nx * Nz, -1)[ub] += np.add.reduceat(G[order], start, axis=0)
    grid = np.fft.ifft2(acc, axes=(0, 1)).real * (Nx * Nz)
    R0 = mean_mode(yr, ys, H) / A
    for i in range(3):
        R0[..., i, i] -= gauge
    grid = grid / A + R0.reshape(-1)
    grid = np.concatenate([grid, grid[:1]], axis=0)
    grid = np.concatenate([grid, grid[:, :1]], axis=1)
    return grid.reshape(nx, nz, len(yr), len(ys), 11, 11)


def point_reflection(x, x0, H, **rule):
    """The point-force reflection R(x, x0) (3, 3): velocity at x per unit force on the fluid at
    x0, minus the Oseen tensor. ``rule``: keywords of `hankel_rule`."""
    x = np.asarray(x, float)
    x0 = np.asarray(x0, float)
    s = x[1] + x0[1] if math.isinf(H) else min(x[1] + x0[1], 2 * H - x[1] - x0[1])
    rho = math.hypot(x[0] - x0[0], x[2] - x0[2])
    kw = hankel_rule(s, rho, **rule)
    return reflection_blocks([[x[0] - x0[0], x[2] - x0[2]]], [x[1]], [x0[1]], H, 0.0, 0.0, kw)[0, 0, 0, :3, :3]


def mean_mode(yr, ys, H):
    """k = 0 term of the doubly periodic reflection, times the cell area: the 11 x 11 blocks
    (nr, ns, 11, 11) of R0 = [(y + y0) / 2 - y y0 / H] (I - e_y e_y).

    The slit takes up a net force per cell: the k = 0 mean flow of a tangential force sheet at
    y0 is the Couette-like g = y< (H - y>) / H (u'' = -f delta, u = 0 on both walls), that of a
    normal sheet is 0 (a pressure jump); the free space plane-wave sum
    (`wallsd.walls.lattice`) has -|Y| / 2 (I - e_y e_y) (plus its gauge constant, which
    `periodic_reflection` takes off again), so the reflection's k = 0 term is the smooth
    difference R0. Its y-derivatives: d_y R0 = 1/2 - y0/H,
    d_y0 R0 = 1/2 - y/H, d_y d_y0 R0 = -1/H, D^2 R0 = 0 (no Faxen term)."""
    yr = np.atleast_1d(np.asarray(yr, float))[:, None]
    ys = np.atleast_1d(np.asarray(ys, float))[None, :]
    g = 0.5 * (yr + ys) - yr * ys / H
    gy = 0.5 - ys / H + 0.0 * yr                                 # d_y
    g0 = 0.5 - yr / H + 0.0 * ys                                 # d_y0
    gyy = np.full(g.shape, -1.0 / H)
    out = np.zeros(g.shape + (11, 11))
    s2 = 1.0 / math.sqrt(2.0)
    # receiver rows as (row, tangential component, uses d_y): U_x, U_z; Omega_x = d_y u_z / 2,
    # Omega_z = -d_y u_x / 2; E_xy = B_1 : grad u = s2 d_y u_x, E_yz = s2 d_y u_z
    rows = [(0, 0, False, 1.0), (2, 2, False, 1.0), (5, 0, True, -0.5), (3, 2, True, 0.5),
            (7, 0, True, s2), (10, 2, True, s2)]
    for p, cp, dp, fp in rows:
        for q, cq, dq, fq in rows:
            if cp != cq:
                continue
            f = g if not (dp or dq) else (gy if dp and not dq else (g0 if dq and not dp else gyy))
            # a source column's d_y0 has the opposite sign convention of d_x0 in operators():
            # columns are the same operators on x0, so d_y0 enters as is
            out[..., p, q] = fp * fq * f
    return out
