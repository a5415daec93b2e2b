"""Axisymmetric (m = 0) sphere-plane problems in bipolar coordinates: XG and XM, exactly.

Part of the generator of ``wallsd/data/sphere_wall_resistance.npz`` (README.md beside this
file).  Paper coordinates (wall z = 0, sphere centre at height h = cosh(alpha), radius a = 1,
focal length c = sinh(alpha), mu = 1); bipolar xi (wall xi = 0, sphere xi = alpha) and
t = cos(eta); cylindrical radius r.

Method (Stimson & Jeffery 1926; Brenner 1961, who solved the translation case).  The
Stokes stream function (u_r = -(1/r) d psi/dz, u_z = (1/r) d psi/dr) is

    psi = (cosh xi - t)^(-3/2) sum_{n>=1} U_n(xi) C_{n+1}^{-1/2}(t),
    U_n = a_n cosh(p xi) + b_n sinh(p xi) + c_n cosh(q xi) + d_n sinh(q xi),  p = n - 1/2, q = n + 3/2.

No slip on the wall (U_n(0) = U_n'(0) = 0) gives c_n = -a_n, d_n = -(p/q) b_n.  On the sphere
psi and d psi/d xi equal those of the prescribed linear surface field psi_s (defined in all
space), so U_n(alpha) = g_n(alpha), U_n'(alpha) = g_n'(alpha) with
(cosh xi - t)^(3/2) psi_s = sum g_n(xi) C_{n+1}^{-1/2}(t): a 2 x 2 system per n (the modes decouple).
The data follow from Brenner's expansion

    (1 - t^2)(cosh xi - t)^(-1/2) = sum_n k_n(xi) C_{n+1}^{-1/2}(t),
    k_n = sqrt2 n(n+1) [e^{-p xi}/(2n-1) - e^{-q xi}/(2n+3)],

and (1 - t^2)(cosh xi - t)^(-3/2) = -(2/sinh xi) d/dxi [(1 - t^2)(cosh xi - t)^(-1/2)]:

* translation along z with speed 1 ('t'): psi_s = r^2/2, g_n = (c^2/2) k_n;
* axisymmetric strain ('s'), u_s = E'.(x - x_c) with E' = diag(-1, -1, 2) (u_z = 2(z - h),
  u_r = -r): psi_s = r^2 (z - h), g_n = c^2 (-2 c k_n' - h k_n).

Results (forces and stresslets; derivations in the README):

* force on the sphere (Stimson & Jeffery): F_z = -(2 sqrt2 pi/c) sum (a_n + b_n + c_n + d_n)
  = -(2 sqrt2 pi/c) sum 2 b_n/q;
* stresslet of the sphere on the fluid, from the tractions on the WALL: the symmetric traceless
  part of  int over all boundaries of [x (sigma.n) - (u n + n u)] vanishes (divergence theorem),
  the wall has u = 0 and for m = 0 the far field (~ r^-3) contributes nothing, so
  S_sphere = -ST int_wall (x - x_c) f dS, f = force of the wall on the fluid (pressure + wall
  shear stress (1/r) psi_zz).  With psi_zz = -(2/c^2)(1 - t)^(1/2) sum (2n+1) a_n C_{n+1}^{-1/2}
  on the wall and int_{-1}^{1} (1 - t)^(-3/2) C_{n+1}^{-1/2} dt = 4 sqrt2/(2n+1) the integral is
  closed:  S_zz = (2/3) h F_z - (16 sqrt2 pi/3) sum a_n   (F_z on the sphere, as above).

KK functions: XG = F_z^(s)/(8 pi) (R_FE = R_SU^T: force from the strain) and, independently,
XG = -S_zz^(t)/((8/3) pi) (stresslet from the translation); XM = S_zz^(s)/((40/3) pi).
"""
from __future__ import annotations

import math

import numpy as np

from bipolar import n_terms, sinh_minus_x

SQRT2 = math.sqrt(2.0)


def _coefficients(alpha: float, kind: str, N: int):
    """(a_n, b_n) n = 1..N, float64, scaled to avoid overflow (see `solve`)."""
    n = np.arange(1, N + 1, dtype=float)
    p, q = n - 0.5, n + 1.5
    c, h = math.sinh(alpha), math.cosh(alpha)
    ep, eq = np.exp(-p * alpha), np.exp(-q * alpha)
    k = SQRT2 * n * (n + 1) * (ep / (2 * n - 1) - eq / (2 * n + 3))
    k1 = -SQRT2 / 2 * n * (n + 1) * ep * (-math.expm1(-2 * alpha))
    k2 = SQRT2 / 2 * n * (n + 1) * (p * ep - q * eq)
    if kind == "t":
        g, g1 = 0.5 * c * c * k, 0.5 * c * c * k1
    elif kind == "s":
        g, g1 = c * c * (-2 * c * k1 - h * k), c * c * (-2 * c * k2 - h * k1)
    else:
        raise ValueError(kind)
    # basis U = a phi1 + b phi2, phi1 = cosh p x - cosh q x = -2 sinh((n+1/2)x) sinh x,
    # phi2 = sinh p x - (p/q) sinh q x; phi2' = p phi1; all scaled by e^{-q alpha} (w)
    x = (n + 0.5) * alpha
    w = eq
    # sinh((n+1/2) a) e^{-q a} = (1 - e^{-2x}) e^{-a} / 2
    f1 = -(-np.expm1(-2 * x)) * math.exp(-alpha) * c                       # phi1 * w
    smx_p = sinh_minus_x(p * alpha)
    smx_q = sinh_minus_x(q * alpha)
    f2 = (smx_p - (p / q) * smx_q) * w                                      # phi2 * w
    big = q * alpha > 30.0
    f2[big] = (0.5 * (np.exp(-(q - p)[big] * alpha) - np.exp(-(q + p)[big] * alpha))
               - (p / q)[big] * 0.5 * (1 - np.exp(-2 * q[big] * alpha)))
    d1 = (p * smx_p - q * smx_q) * w + (p * p - q * q) * alpha * w          # phi1' * w
    d1[big] = (p[big] * 0.5 * (np.exp(-(q - p)[big] * alpha) - np.exp(-(q + p)[big] * alpha))
               - q[big] * 0.5 * (1 - np.exp(-2 * q[big] * alpha)))
    d2 = p * f1
    det = f1 * d2 - f2 * d1
    a = (g * d2 - f2 * g1) / det * w
    b = (f1 * g1 - d1 * g) / det * w
    return n, a, b


def solve(alpha: float, kind: str, N: int | None = None) -> dict:
    """Force F_z on the sphere and stresslet S_zz on the fluid (paper frame), float64.

    kind 't': translation along +z with unit speed; 's': strain E' = diag(-1, -1, 2).
    """
    N = N or n_terms(alpha)
    N = min(N, int(700.0 / alpha))
    n, a, b = _coefficients(alpha, kind, N)
    q = n + 1.5
    c, h = math.sinh(alpha), math.cosh(alpha)
    Fz = -2 * SQRT2 * math.pi / c * float(np.sum((2 * b / q)[::-1]))
    Szz = 2.0 / 3.0 * h * Fz - 16 * SQRT2 * math.pi / 3 * float(np.sum(a[::-1]))
    return {"Fz": Fz, "Szz": Szz}


def solve_mp(alpha, kind: str, N: int | None = None, dps: int = 40) -> dict:
    """The same formulas literally (cosh, sinh, no rewriting) in mpmath (for eps >= 0.5)."""
    import mpmath as mp
    with mp.workdps(dps):
        al = mp.mpf(alpha)
        N = N or n_terms(float(alpha))
        c, h, s2 = mp.sinh(al), mp.cosh(al), mp.sqrt(2)
        A = mp.mpf(0)
        Bs = mp.mpf(0)
        for n in range(1, N + 1):
            p, q = n - mp.mpf(1) / 2, n + mp.mpf(3) / 2
            k = s2 * n * (n + 1) * (mp.exp(-p * al) / (2 * n - 1) - mp.exp(-q * al) / (2 * n + 3))
            k1 = s2 * n * (n + 1) * (-p * mp.exp(-p * al) / (2 * n - 1) + q * mp.exp(-q * al) / (2 * n + 3))
            k2 = s2 * n * (n + 1) * (p * p * mp.exp(-p * al) / (2 * n - 1) - q * q * mp.exp(-q * al) / (2 * n + 3))
            if kind == "t":
                g, g1 = c * c * k / 2, c * c * k1 / 2
            else:
                g, g1 = c * c * (-2 * c * k1 - h * k), c * c * (-2 * c * k2 - h * k1)
            f1 = mp.cosh(p * al) - mp.cosh(q * al)
            f2 = mp.sinh(p * al) - p / q * mp.sinh(q * al)
            d1 = p * mp.sinh(p * al) - q * mp.sinh(q * al)
            d2 = p * f1
            det = f1 * d2 - f2 * d1
            A += (g * d2 - f2 * g1) / det
            Bs += 2 * (f1 * g1 - d1 * g) / det / q
        Fz = -2 * s2 * mp.pi / c * Bs
        Szz = mp.mpf(2) / 3 * h * Fz - 16 * s2 * mp.pi / 3 * A
        return {"Fz": Fz, "Szz": Szz}


def kk_m0(st: dict, ss: dict) -> dict:
    """XG (force route), XG_t (stresslet route, check) and XM from the two solutions."""
    pi = math.pi
    return {"XG": ss["Fz"] / (8 * pi), "XG_t": -st["Szz"] / (8.0 / 3.0 * pi),
            "XM": ss["Szz"] / (40.0 / 3.0 * pi)}


def m0_f64(alpha: float, N: int | None = None) -> dict:
    return kk_m0(solve(alpha, "t", N), solve(alpha, "s", N))


def m0_mp(alpha, N: int | None = None, dps: int = 40) -> dict:
    return {k: v for k, v in kk_m0(solve_mp(alpha, "t", N, dps), solve_mp(alpha, "s", N, dps)).items()}
