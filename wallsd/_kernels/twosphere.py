"""Numba kernels for the exact two-sphere resistance scalars (private).

Pure functions: arrays in, arrays out; nothing here imports the rest of wallsd.
The public wrapper, the data layout and every formula's source are documented in
``wallsd/twosphere.py`` and ``tools/two_sphere/README.md``.

Notation (paper names, Jeffrey & Onishi 1984; Jeffrey 1992):

* ``lam`` = a2/a1, ``s`` = 2 r/(a1+a2), ``xi`` = s - 2, ``t`` = 2/s,
  ``u`` = 1 - t**2 = xi (4 + xi)/(2 + xi)**2, ``L`` = ln(1/xi).
* For each of the 22 functions ``F`` the *sign-adjusted series* is
  ``S = sign * F = sum_{m of one parity} c_m t**m`` (KK normalization, sign = +1 for
  every 11 function).  ``c_m = lam**(e (m mod 2)) sum_q T[m, q] lam**q / (1+lam)**m``
  with ``T[m, q] = pref * P_{n, m-q, q}`` from the twin-multipole recurrences.
* Singular functions with the power-series coefficients used to split S
  (J&O 3.20-3.23): even series ``E1 = t^2/u``, ``E2 = -ln u``, ``E3 = -u ln u``;
  odd series ``O1 = t/u``, ``O2 = ln((1+t)/(1-t))``, ``O3 = u O2 + 2 t``.
  ``S = g1 X1 + g2 X2 + g3 X3 + sum_m r_m t**m`` exactly, where
  ``r_m = c_m - g1 [X1]_m - g2 [X2]_m - g3 [X3]_m``.
* Near contact ``S = g1/xi + g2 L + C + g3 xi L + sum_j h_j phi_j(xi)`` with
  ``phi = (xi, xi^2 L, xi^2, xi^3 L, xi^3, ...)``.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

#: number of functions returned per pair
NFUNC = 22


@njit(cache=True)
def family_coefficients(packed, lam_exp, lam, M, out):
    """Far-field coefficients c_m(lam) of the 11 recurrence families.

    Parameters
    ----------
    packed : (11, (M0+1)(M0+2)/2) float64
        ``packed[f, m(m+1)/2 + q] = pref_f * P_{n, m-q, q} / 2**m`` (scaled twin-multipole
        coefficients, q = power of lam), M0 >= M.
    lam_exp : (11,) int64
        1 where the family carries an extra factor lam**(m mod 2), else 0.
    lam : float
        Size ratio a2/a1 (> 0).
    M : int
        Highest power of t kept.
    out : (11, M+1) float64
        Receives c_m, the coefficient of t**m = (2/s)**m of the sign-adjusted series.
    """
    nf = packed.shape[0]
    if lam <= 1.0:
        w = 2.0 / (1.0 + lam)
        rho = lam
    else:
        w = 2.0 * lam / (1.0 + lam)
        rho = 1.0 / lam
    # powers rho**q (q <= M); stop before they become denormal (their terms are negligible)
    pw = np.zeros(M + 1)
    pw[0] = 1.0
    qmax = M
    for q in range(1, M + 1):
        pw[q] = pw[q - 1] * rho
        if pw[q] < 1e-290:
            qmax = q
            break
    for f in range(nf):
        wm = 1.0
        for m in range(M + 1):
            base = m * (m + 1) // 2
            acc = 0.0
            if lam <= 1.0:
                # sum_q T[m, q] lam**q
                top = min(m, qmax)
                for q in range(top + 1):
                    acc += packed[f, base + q] * pw[q]
            else:
                # sum_q T[m, q] lam**-(m-q), j = m - q
                top = min(m, qmax)
                for j in range(top + 1):
                    acc += packed[f, base + m - j] * pw[j]
            v = acc * wm
            if lam_exp[f] == 1 and (m % 2) == 1:
                v *= lam
            out[f, m] = v
            wm *= w


@njit(cache=True)
def _horner_parity(a, par, t, mtop):
    """sum_{m <= mtop, m = par (mod 2)} a[m] t**m."""
    t2 = t * t
    top = mtop
    if (top % 2) != par:
        top -= 1
    acc = 0.0
    m = top
    while m >= par:
        acc = acc * t2 + a[m]
        m -= 2
    if par == 1:
        acc *= t
    return acc


@njit(cache=True)
def evaluate_pairs(s, lam_index, plain, rem, gsing, near, xi_join, parity, sign,
                   s_far, out):
    """Evaluate the 22 KK-normalized scalars for many pairs.

    Parameters
    ----------
    s : (N,) float64
        Scaled centre distance 2 r/(a1+a2), all > 2.
    lam_index : (N,) int64
        Row of the per-lambda arrays used by each pair.
    plain : (K, 22, M+1) float64
        c_m of each sign-adjusted series (zero for the wrong parity).
    rem : (K, 22, M+1) float64
        r_m after removing the three singular functions.
    gsing : (K, 22, 3) float64
        (g1, g2, g3) of each sign-adjusted series.
    near : (K, 22, NB+1) float64
        (C, h_1 .. h_NB) of the near-contact form: coefficients of 1, xi, xi^2 L, xi^2,
        xi^3 L, ...
    xi_join : (K,) float64
        Near-contact form used for xi < xi_join.
    parity : (22,) int64
        0: even powers of t, 1: odd powers.
    sign : (22,) float64
        F = sign * S.
    s_far : float
        For s >= s_far the plain series is summed (no singular split).
    out : (N, 22) float64
    """
    N = s.shape[0]
    M = plain.shape[2] - 1
    NB = near.shape[2] - 1
    for i in range(N):
        k = lam_index[i]
        si = s[i]
        xi = si - 2.0
        t = 2.0 / si
        lnt = -math.log(t)
        mt = M
        est = 45.0 / lnt + 10.0
        if est < M:
            mt = int(est)
        if xi < xi_join[k]:
            L = -math.log(xi)
            for f in range(NFUNC):
                v = (gsing[k, f, 0] / xi + gsing[k, f, 1] * L + gsing[k, f, 2] * xi * L
                     + near[k, f, 0])
                # phi_j, j = 1..NB: xi, xi^2 L, xi^2, xi^3 L, xi^3, ...
                xp = xi
                j = 1
                while j <= NB:
                    v += near[k, f, j] * xp
                    j += 1
                    xp *= xi
                    if j <= NB:
                        v += near[k, f, j] * xp * L
                        j += 1
                out[i, f] = sign[f] * v
        elif si < s_far:
            u = xi * (4.0 + xi) / ((2.0 + xi) * (2.0 + xi))
            lnu = math.log(u)
            lo = math.log((4.0 + xi) / xi)
            for f in range(NFUNC):
                par = parity[f]
                g1 = gsing[k, f, 0]
                g2 = gsing[k, f, 1]
                g3 = gsing[k, f, 2]
                if par == 0:
                    v = g1 * 4.0 / (xi * (4.0 + xi)) - g2 * lnu - g3 * u * lnu
                else:
                    v = g1 * t / u + g2 * lo + g3 * (u * lo + 2.0 * t)
                v += _horner_parity(rem[k, f], par, t, mt)
                out[i, f] = sign[f] * v
        else:
            for f in range(NFUNC):
                out[i, f] = sign[f] * _horner_parity(plain[k, f], parity[f], t, mt)


def singular_coefficients(lam):
    """(g1, g2, g3) of the 22 sign-adjusted series, KK normalization.

    Sources (formulas.md 2.4 and 3.3): J&O 1984 eqs. 3.19, 4.16, 5.6, 6.10, 7.10 and
    Jeffrey 1992 eqs. 19b, 27b, 35b, 48b, 64b, 79b, as corrected by Townsend 2023.
    ``S = g1/xi + g2 ln(1/xi) + const + g3 xi ln(1/xi) + O(xi)``.

    Parameters
    ----------
    lam : float
        a2/a1.

    Returns
    -------
    (22, 3) float64 array, rows in the order of ``wallsd.hydro.twosphere.FUNCTION_NAMES``.
    """
    l = float(lam)
    d = 1.0 + l
    g = np.zeros((NFUNC, 3))
    # XA11, XA12
    xa = (2 * l**2 / d**3, l * (1 + 7 * l + l**2) / (5 * d**3),
          (1 + 18 * l - 29 * l**2 + 18 * l**3 + l**4) / (42 * d**3))
    g[0] = xa
    g[1] = xa
    ya = (0.0, 4.0 / 15.0 * l * (2 + l + 2 * l**2) / d**3,
          2.0 / 375.0 * (16 - 45 * l + 58 * l**2 - 45 * l**3 + 16 * l**4) / d**3)
    g[2] = ya
    g[3] = ya
    yb = (0.0, -l * (4 + l) / (5 * d**2), -(32 - 33 * l + 83 * l**2 + 43 * l**3) / (250 * d**2))
    g[4] = yb
    g[5] = yb
    xc = (0.0, 0.0, -l**2 / (4 * d))
    g[6] = xc
    g[7] = xc
    g[8] = (0.0, 2.0 / 5.0 * l / d, (8 + 6 * l + 33 * l**2) / (125 * d))
    g[9] = (0.0, l**2 / (10 * d), l * (43 - 24 * l + 43 * l**2) / (500 * d))
    xg = (3 * l**2 / d**3, 3.0 / 10.0 * (l + 12 * l**2 - 4 * l**3) / d**3,
          (5 + 181 * l - 453 * l**2 + 566 * l**3 - 65 * l**4) / (140 * d**3))
    g[10] = xg
    g[11] = xg
    yg = (0.0, (4 * l - l**2 + 7 * l**3) / (10 * d**3),
          (32 - 179 * l + 532 * l**2 - 356 * l**3 + 221 * l**4) / (500 * d**3))
    g[12] = yg
    g[13] = yg
    g[14] = (0.0, (2 * l - l**2) / (10 * d**2), (16 - 61 * l + 180 * l**2 + 2 * l**3) / (500 * d**2))
    g[15] = (0.0, (l**2 + 7 * l**3) / (20 * d**2),
             (43 * l + 147 * l**2 - 185 * l**3 + 221 * l**4) / (1000 * d**2))
    g[16] = (6.0 / 5.0 * l**2 / d**3, 3.0 / 25.0 * (l + 17 * l**2 - 9 * l**3) / d**3,
             (5 + 272 * l - 831 * l**2 + 1322 * l**3 - 415 * l**4) / (350 * d**3))
    g[17] = (6.0 / 5.0 * l**3 / d**3, 3.0 / 25.0 * (-4 * l**2 + 17 * l**3 - 4 * l**4) / d**3,
             (-65 * l + 832 * l**2 - 1041 * l**3 + 832 * l**4 - 65 * l**5) / (350 * d**3))
    g[18] = (0.0, 6.0 / 25.0 * (l - l**2 + 4 * l**3) / d**3,
             (24 - 201 * l + 882 * l**2 - 1182 * l**3 + 591 * l**4) / (625 * d**3))
    g[19] = (0.0, 3.0 / 50.0 * (7 * l**2 - 10 * l**3 + 7 * l**4) / d**3,
             # Y12M xi ln(1/xi): Townsend's/formulas.md "-728 l ... -728 l^3" corrected to -748
             # (the converged series gives 0.12720 at l = 1, not 0.1332; README "Typos")
             3.0 / 2500.0 * l * (221 - 748 * l + 1902 * l**2 - 748 * l**3 + 221 * l**4) / d**3)
    zm = (0.0, 0.0, -3.0 / 10.0 * (l**2 + l**4) / d**3)
    g[20] = zm
    g[21] = zm
    return g


def singular_series_coefficients(parity, M):
    """Power-series coefficients of the three singular functions.

    Parameters
    ----------
    parity : int
        0 (even: E1, E2, E3) or 1 (odd: O1, O2, O3).
    M : int
        Highest power.

    Returns
    -------
    (3, M+1) float64: row j holds [X_{j+1}]_m, zero for m of the other parity.
    """
    B = np.zeros((3, M + 1))
    m = np.arange(M + 1, dtype=float)
    if parity == 0:
        sel = (np.arange(M + 1) % 2 == 0) & (np.arange(M + 1) >= 2)
        B[0, sel] = 1.0
        B[1, sel] = 2.0 / m[sel]
        B[2, 2] = 1.0 if M >= 2 else 0.0
        sel4 = sel & (np.arange(M + 1) >= 4)
        B[2, sel4] = -4.0 / (m[sel4] * (m[sel4] - 2.0))
    else:
        sel = np.arange(M + 1) % 2 == 1
        B[0, sel] = 1.0
        B[1, sel] = 2.0 / m[sel]
        B[2, sel] = -4.0 / (m[sel] * (m[sel] - 2.0))
    return B
