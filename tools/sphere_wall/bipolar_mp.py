"""Exact sphere-plane solutions in multiple precision (mpmath), formulas exactly as printed.

Part of the generator of ``wallsd/data/sphere_wall_resistance.npz`` (README.md beside this
file).  Same quantities and conventions as `bipolar.py` (paper coordinates, a = 1, forces and
torques by the fluid on the sphere), but every formula is evaluated literally as printed in the
sources / the formula sheet (fs 4.2, 4.4-4.8), with enough digits (default 40) to absorb the
cancellations that `bipolar.py` removes algebraically.  Used (i) to check `bipolar.py`, and
(ii) by the generator far from the wall, where the resistance functions T*_t, F*_r ~ h^-4 and
the combinations F*_t + F*_s ~ h^-3, T*_s + T*_r ~ h^-3 are differences of O(1) numbers.

mpmath is a generator-time dependency only (not of the wallsd package).
"""
from __future__ import annotations

import mpmath as mp


def n_terms(alpha: float, factor: float = 30.0) -> int:
    return int(40 + factor / float(alpha))


def brenner_lambda(alpha, N=None, dps=40):
    """Brenner 1961 eq. 2.19 (fs 4.2), literally."""
    with mp.workdps(dps):
        a = mp.mpf(alpha)
        N = N or n_terms(alpha)
        s = mp.mpf(0)
        for n in range(1, N + 1):
            kn = mp.mpf(n * (n + 1)) / ((2 * n - 1) * (2 * n + 3))
            num = 2 * mp.sinh((2 * n + 1) * a) + (2 * n + 1) * mp.sinh(2 * a)
            den = 4 * mp.sinh((n + mp.mpf(1) / 2) * a) ** 2 - (2 * n + 1) ** 2 * mp.sinh(a) ** 2
            s += kn * (num / den - 1)
        return mp.mpf(4) / 3 * mp.sinh(a) * s


def jeffery_xc(alpha, N=None, dps=40):
    """Jeffery 1915 eq. 12 with xi_2 = 0 (fs 4.4): sinh^3(a) sum_{n>=1} cosech^3(n a)."""
    with mp.workdps(dps):
        a = mp.mpf(alpha)
        N = N or n_terms(alpha, 15.0)
        return mp.sinh(a) ** 3 * mp.fsum(mp.csch(n * a) ** 3 for n in range(1, N + 1))


def oneill_family(alpha, kind, N=None, dps=40):
    """O'Neill 1964 ('t'), Dean & O'Neill 1963 ('r') and the fixed sphere in shear ('s', fs 4.8),
    literally as in fs 4.5, 4.6, 4.8; returns the same dict as `bipolar.oneill_family`
    (mpf values)."""
    N = N or n_terms(alpha)
    with mp.workdps(dps):
        a = mp.mpf(alpha)
        s2 = mp.sqrt(2)
        half = mp.mpf(1) / 2
        cth = mp.coth(a)
        K = [(n + half) * mp.coth((n + half) * a) - cth for n in range(N + 3)]
        sub = [mp.mpf(0)] * (N + 2)
        dia = [mp.mpf(0)] * (N + 2)
        sup = [mp.mpf(0)] * (N + 2)
        rhs = [mp.mpf(0)] * (N + 2)
        for n in range(1, N + 1):
            P = (2 * n - 1) * K[n - 1] - (2 * n - 3) * K[n]
            Q = (2 * n + 5) * K[n] - (2 * n + 3) * K[n + 1]
            sub[n] = P * (n - 1) / (2 * n - 1)
            dia[n] = -(P * n + Q * (n + 1)) / (2 * n + 1)
            sup[n] = Q * (n + 2) / (2 * n + 3)
            x = (n + half) * a
            if kind == "t":       # O'Neill (23)
                r = s2 * (2 * mp.coth(x) - mp.coth(x - a) - mp.coth(x + a))
            elif kind == "s":     # fs 4.8
                r = -s2 * (2 * (2 * n + 1) * mp.coth(x) - (2 * n - 1) * mp.coth(x - a)
                           - (2 * n + 3) * mp.coth(x + a))
            elif kind == "r":     # Dean & O'Neill (27)
                r = -(s2 * mp.exp(-x) / ((2 * n + 1) * mp.sinh(a))) * (
                    (2 * n + 1) ** 2 * (mp.exp(a) / (2 * n - 1) + mp.exp(-a) / (2 * n + 3)) * mp.csch(x)
                    - (2 * n - 1) * mp.csch(x - a) - (2 * n + 3) * mp.csch(x + a))
            else:
                raise ValueError(kind)
            rhs[n] = r
        # Thomas algorithm, A_{N+1} = 0
        cp = [mp.mpf(0)] * (N + 2)
        dp = [mp.mpf(0)] * (N + 2)
        for n in range(1, N + 1):
            m = dia[n] - sub[n] * cp[n - 1]
            cp[n] = sup[n] / m
            dp[n] = (rhs[n] - sub[n] * dp[n - 1]) / m
        A = [mp.mpf(0)] * (N + 3)
        for n in range(N, 0, -1):
            A[n] = dp[n] - cp[n] * A[n + 1]
        S1 = mp.mpf(0)
        S2 = mp.mpf(0)
        for n in range(0, N + 1):
            x = (n + half) * a
            Am = A[n - 1] if n >= 1 else mp.mpf(0)
            A0, Ap = A[n], A[n + 1]
            B = (n - 1) * Am - (2 * n + 1) * A0 + (n + 2) * Ap                       # (18)
            C = -2 * K[n] * ((n - 1) * Am / (2 * n - 1) - A0 + (n + 2) * Ap / (2 * n + 3))
            D = -half * (n - 1) * n * Am + half * (n + 1) * (n + 2) * Ap              # (21)
            Eh = K[n] * ((n - 1) * n * Am / (2 * n - 1) - (n + 1) * (n + 2) * Ap / (2 * n + 3))
            if kind == "t":
                E = 2 * s2 * mp.exp(-x) / mp.sinh(x) + Eh
            elif kind == "s":
                E = -2 * s2 * (2 * n + 1) * mp.exp(-x) / mp.sinh(x) + Eh
            else:
                lam = -(1 / s2) * (mp.exp(-(n - half) * a) / (2 * n - 1)
                                   - mp.exp(-(n + mp.mpf(3) / 2) * a) / (2 * n + 3))
                C = C + 4 * lam * mp.csch(a) * mp.csch(x)
                E = (s2 * (2 * n + 1) * mp.exp(-x) - lam * mp.csch(a)) * mp.csch(x) + Eh
            S1 += E + n * (n + 1) * C
            ex = mp.exp(-(2 * n + 1) * a)
            S2 += ((2 + ex) * (n * (n + 1) * (2 * A0 + C * cth) - (2 * n + 1 - cth) * E)
                   + (2 - ex) * (n * (n + 1) * B * cth - (2 * n + 1 - cth) * D))
        sh = mp.sinh(a)
        if kind == "t":      # O'Neill (26), (27); F*_t = -F*, T*_t = G*
            return {"Ft": -s2 / 6 * sh * S1, "Tt": sh ** 2 * S2 / (12 * s2)}
        if kind == "r":      # Dean & O'Neill (29), (30); F*_r = F, T*_r = -G
            G = (1 - S2 * sh ** 3 / (4 * s2)) / 3
            return {"Fr": -s2 / 6 * sh ** 2 * S1, "Tr": -G}
        return {"Fs": -s2 / 6 * sh * mp.tanh(a) * S1, "Ts": mp.mpf(1) / 3 + s2 / 12 * sh ** 3 * S2}


def gcb_all(alpha, N=None, dps=40):
    """All GCB functions at one alpha (mpf values), as `bipolar.gcb_all`."""
    out = {"lamB": brenner_lambda(alpha, N, dps), "XCpl": jeffery_xc(alpha, None, dps)}
    for kind in "trs":
        out.update(oneill_family(alpha, kind, N, dps))
    return out
