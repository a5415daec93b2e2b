"""Exact sphere-plane solutions in bipolar coordinates, float64 (numpy, vectorized in n).

Part of the generator of ``wallsd/data/sphere_wall_resistance.npz`` (README.md beside this
file).  Paper coordinates throughout (wall z = 0, sphere centre at height h, radius a = 1,
``alpha = arccosh(h)``); forces and torques are exerted **by the fluid on the sphere** as in the
sources.  Equation numbers refer to the sources; the formula sheet sections (formulas.md) are
given as "fs 4.x".

* `brenner_lambda`   -- Brenner 1961 eq. 2.19 (fs 4.2), normal translation.
* `jeffery_xc`       -- Jeffery 1915 eq. 12 with xi_2 = 0 (fs 4.4), rotation about the normal.
* `oneill_family`    -- the tridiagonal systems of O'Neill 1964 (translation, eqs. 23, 26, 27),
  Dean & O'Neill 1963 (rotation, eqs. 27, 29, 30) and the fixed sphere in shear (GCB 1967 II,
  derived in fs 4.8), which share the operator on the left of O'Neill's eq. (23).

The printed formulas cancel catastrophically in float64 near contact (alpha -> 0: e.g.
``k_n = (n+1/2) coth((n+1/2) alpha) - coth(alpha)`` is a difference of two O(1/alpha)
numbers) and overflow far from the wall (sinh of large arguments).  Everything here is the same
algebra rewritten without cancellation (derivations in the README, section "float64 forms");
`bipolar_mp.py` evaluates the formulas exactly as printed in multiple precision, and the
generator checks one against the other.  Far from the wall (alpha >~ 2) some of the *results*
(T*_t, F*_r ~ h^-4; F*_t + F*_s ~ h^-3) are tiny differences of O(1) sums, which float64 cannot
resolve; the generator uses the multiple-precision version there.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.linalg import solve_banded

SQRT2 = math.sqrt(2.0)


# --------------------------------------------------------------------------------------
# elementary functions without cancellation
# --------------------------------------------------------------------------------------
def sinh_minus_x(x):
    """sinh(x) - x (Taylor series below 0.5; no overflow: capped at x = 700)."""
    x = np.asarray(x, dtype=float)
    out = np.sinh(np.minimum(x, 700.0)) - x
    s = x < 0.5
    xs = x[s]
    x2 = xs * xs
    out[s] = xs * x2 / 6.0 * (1 + x2 / 20 * (1 + x2 / 42 * (1 + x2 / 72 * (
        1 + x2 / 110 * (1 + x2 / 156 * (1 + x2 / 210))))))
    return out


def xcothx_minus_1(x):
    """q(x) = x coth(x) - 1 for x > 0, accurate for small x: (x (cosh x - 1) - (sinh x - x))/sinh x."""
    x = np.asarray(x, dtype=float)
    out = np.empty_like(x)
    big = x >= 0.5
    out[big] = x[big] / np.tanh(x[big]) - 1.0
    xs = x[~big]
    out[~big] = (2.0 * xs * np.sinh(0.5 * xs) ** 2 - sinh_minus_x(xs)) / np.sinh(xs)
    return out


def csch(x):
    """1/sinh(x) for x > 0 without overflow: 2 e^-x / (1 - e^-2x)."""
    x = np.asarray(x, dtype=float)
    return 2.0 * np.exp(-x) / (-np.expm1(-2.0 * x))


def n_terms(alpha: float, factor: float = 30.0) -> int:
    """Truncation of the bipolar sums: 40 + factor/alpha (the terms decay like exp(-2 n alpha))."""
    return int(40 + factor / alpha)


# --------------------------------------------------------------------------------------
# Brenner 1961 (normal translation) and Jeffery 1915 (rotation about the normal)
# --------------------------------------------------------------------------------------
def brenner_lambda(alpha: float, N: int | None = None) -> float:
    """lambda_B = F/(6 pi mu a U) for translation normal to the wall (Brenner 1961 eq. 2.19).

    Each term is ``k_n [num/den - 1]`` with num = 2 sinh(N a) + N sinh(2a), den = 4 sinh^2(N a/2)
    - N^2 sinh^2 a (N = 2n+1).  Written as (num - den)/den with
    num - den = 2 (1 - e^{-N a}) + N sinh 2a + N^2 sinh^2 a  (no cancellation) and
    den = (2 sinh(N a/2) - N sinh a)(2 sinh(N a/2) + N sinh a), the first factor as
    2 (sinh - x)(N a/2) - N (sinh - x)(a) for small arguments, everything scaled by e^{-N a}.
    """
    if N is None:
        N = n_terms(alpha)
    N = min(N, int((600.0 / alpha - 1) / 2))      # later terms < e^-600
    n = np.arange(1, N + 1, dtype=float)
    Nn = 2 * n + 1
    sh = math.sinh(alpha)
    # scaled by w = e^{-N alpha}
    w = np.exp(-Nn * alpha)
    num_m_den = (2.0 * (-np.expm1(-Nn * alpha)) + Nn * math.sinh(2 * alpha) + Nn**2 * sh * sh) * w
    half = 0.5 * Nn * alpha
    # 2 sinh(N a/2) e^{-N a/2} = 1 - e^{-N a}
    minus = (2.0 * sinh_minus_x(half) - Nn * sinh_minus_x(np.array([alpha]))[0]) * np.exp(-half)
    plus = (-np.expm1(-Nn * alpha)) + Nn * sh * np.exp(-half)
    den = minus * plus
    kn = n * (n + 1) / ((2 * n - 1) * (2 * n + 3))
    return 4.0 / 3.0 * sh * float(np.sum(kn * num_m_den / den))


def jeffery_xc(alpha: float, N: int | None = None) -> float:
    """X^C_pl = T/(8 pi mu a^3 Omega) for rotation about the wall normal (Jeffery 1915 eq. 12,
    xi_2 = 0): sinh^3(alpha) sum_{n>=1} cosech^3(n alpha), each ratio
    sinh(a)/sinh(n a) = e^{-(n-1)a} (1 - e^{-2a})/(1 - e^{-2na})."""
    if N is None:
        N = n_terms(alpha, 15.0)
    n = np.arange(1, N + 1, dtype=float)
    r = np.exp(-(n - 1) * alpha) * np.expm1(-2 * alpha) / np.expm1(-2 * n * alpha)
    return float(np.sum(r[::-1] ** 3))


# --------------------------------------------------------------------------------------
# O'Neill's tridiagonal family (translation 't', rotation 'r', fixed sphere in shear 's')
# --------------------------------------------------------------------------------------
def _k(alpha: float, x):
    """k_n = (n+1/2) coth((n+1/2) alpha) - coth(alpha) = (q(x) - q(alpha))/alpha, x = (n+1/2) alpha."""
    qa = xcothx_minus_1(np.array([alpha]))[0]
    return (xcothx_minus_1(x) - qa) / alpha


def _rhs(alpha: float, kind: str, n):
    """Right-hand sides of the systems, n = 1..N, in cancellation-free form.

    't' (O'Neill 23): sqrt2 [2 coth x - coth(x-a) - coth(x+a)] = -2 sqrt2 sinh^2 a coth x
        csch(x+a) csch(x-a).
    'r' (Dean & O'Neill 27): -(sqrt2 e^-x/((2n+1) sinh a)) [ e^-x sinh a csch x ((2n+3) e^-a
        csch(x+a) - (2n-1) e^a csch(x-a)) + 8 ((2n+1) cosh a + (4n^2+4n-1) sinh a) csch x /
        ((2n-1)(2n+3)) ].
    's' (fs 4.8): -sqrt2 [2(2n+1) coth x - (2n-1) coth(x-a) - (2n+3) coth(x+a)]
        = 4 sqrt2 sinh a [ (sinh a/a - 1) + (sinh a/a) q(x) - (cosh a - 1) ] csch(x-a) csch(x+a).
    """
    x = (n + 0.5) * alpha
    sh = math.sinh(alpha)
    cm, cp, cx = csch(x - alpha), csch(x + alpha), csch(x)
    if kind == "t":
        return -2.0 * SQRT2 * sh * sh / np.tanh(x) * cp * cm
    if kind == "s":
        s1m = sinh_minus_x(np.array([alpha]))[0] / alpha
        chm = 2.0 * math.sinh(0.5 * alpha) ** 2
        return 4.0 * SQRT2 * sh * (s1m + (1.0 + s1m) * xcothx_minus_1(x) - chm) * cm * cp
    if kind == "r":
        ex = np.exp(-x)
        br = (ex * sh * cx * ((2 * n + 3) * math.exp(-alpha) * cp - (2 * n - 1) * math.exp(alpha) * cm)
              + 8.0 * ((2 * n + 1) * math.cosh(alpha) + (4 * n * n + 4 * n - 1) * sh) * cx
              / ((2 * n - 1) * (2 * n + 3)))
        return -(SQRT2 * ex / ((2 * n + 1) * sh)) * br
    raise ValueError(kind)


def oneill_family(alpha: float, kind: str, N: int | None = None) -> dict:
    """Solve one of the three systems and return the force and torque on the sphere.

    Parameters
    ----------
    alpha : float
        arccosh(h/a) > 0.
    kind : {'t', 'r', 's'}
        't': translation parallel to the wall (O'Neill 1964) -> ``{'Ft': F*_t, 'Tt': T*_t}``;
        'r': rotation about a parallel axis (Dean & O'Neill 1963) -> ``{'Fr': F*_r, 'Tr': T*_r}``;
        's': sphere held fixed in the shear u = gamma z e_x (fs 4.8) -> ``{'Fs': F*_s, 'Ts': T*_s}``.
        GCB 1967 normalizations: F_x = 6 pi mu a (U F*_t + a Omega F*_r) + 6 pi mu a h gamma F*_s,
        T_y = 8 pi mu a^2 (U T*_t + a Omega T*_r) + 4 pi mu a^3 gamma T*_s (on the sphere).
    N : int, optional
        Number of unknowns A_1..A_N (default 40 + 30/alpha).
    """
    if N is None:
        N = n_terms(alpha)
    n = np.arange(0, N + 3, dtype=float)
    k = _k(alpha, (n + 0.5) * alpha)
    cth = 1.0 / math.tanh(alpha)
    sh = math.sinh(alpha)
    nn = n[1:N + 1]
    P = (2 * nn - 1) * k[0:N] - (2 * nn - 3) * k[1:N + 1]
    Q = (2 * nn + 5) * k[1:N + 1] - (2 * nn + 3) * k[2:N + 2]
    ab = np.zeros((3, N))
    ab[0, 1:] = (Q * (nn + 2) / (2 * nn + 3))[:-1]             # A_{n+1}
    ab[1] = -(P * nn + Q * (nn + 1)) / (2 * nn + 1)            # A_n
    ab[2, :-1] = (P * (nn - 1) / (2 * nn - 1))[1:]              # A_{n-1}
    A = np.zeros(N + 3)
    A[1:N + 1] = solve_banded((1, 1), ab, _rhs(alpha, kind, nn))
    m = n[:N + 1]
    Am = np.concatenate(([0.0], A[0:N]))
    A0 = A[0:N + 1]
    Ap = A[1:N + 2]
    km = k[:N + 1]
    B = (m - 1) * Am - (2 * m + 1) * A0 + (m + 2) * Ap
    C = -2 * km * ((m - 1) * Am / (2 * m - 1) - A0 + (m + 2) * Ap / (2 * m + 3))
    D = -0.5 * (m - 1) * m * Am + 0.5 * (m + 1) * (m + 2) * Ap
    E = km * ((m - 1) * m * Am / (2 * m - 1) - (m + 1) * (m + 2) * Ap / (2 * m + 3))
    xm = (m + 0.5) * alpha
    e_over_s = 2.0 * np.exp(-2 * xm) / (-np.expm1(-2 * xm))    # e^-x / sinh x
    if kind == "t":
        E = E + 2 * SQRT2 * e_over_s
    elif kind == "s":
        E = E - 2 * SQRT2 * (2 * m + 1) * e_over_s
    else:
        lam = -(np.exp(-(m - 0.5) * alpha) / (2 * m - 1) - np.exp(-(m + 1.5) * alpha) / (2 * m + 3)) / SQRT2
        C = C + 4 * lam / sh * csch(xm)
        E = E + (SQRT2 * (2 * m + 1) * np.exp(-xm) - lam / sh) * csch(xm)
    S1 = float(np.sum((E + m * (m + 1) * C)[::-1]))
    ex = np.exp(-(2 * m + 1) * alpha)
    t2 = ((2 + ex) * (m * (m + 1) * (2 * A0 + C * cth) - (2 * m + 1 - cth) * E)
          + (2 - ex) * (m * (m + 1) * B * cth - (2 * m + 1 - cth) * D))
    S2 = float(np.sum(t2[::-1]))
    if kind == "t":
        return {"Ft": -SQRT2 / 6 * sh * S1, "Tt": sh * sh * S2 / (12 * SQRT2)}
    if kind == "r":
        G = (1.0 - S2 * sh**3 / (4 * SQRT2)) / 3.0
        return {"Fr": -SQRT2 / 6 * sh * sh * S1, "Tr": -G}
    return {"Fs": -SQRT2 / 6 * sh * math.tanh(alpha) * S1, "Ts": 1.0 / 3.0 + SQRT2 / 12 * sh**3 * S2}


def gcb_all(alpha: float, N: int | None = None) -> dict:
    """All GCB functions at one alpha: lambda_B, XC_pl, F*_t, T*_t, F*_r, T*_r, F*_s, T*_s."""
    out = {"lamB": brenner_lambda(alpha), "XCpl": jeffery_xc(alpha)}
    for kind in "trs":
        out.update(oneill_family(alpha, kind, N))
    return out
