#!/usr/bin/env python
"""Generate ``wallsd/data/two_sphere_resistance.npz`` (exact two-sphere resistance scalars).

Usage::

    .venv/bin/python tools/two_sphere/generate.py            # full table (about 15 min, 2 cores)
    .venv/bin/python tools/two_sphere/generate.py --check    # self-checks only (seconds)
    .venv/bin/python tools/two_sphere/generate.py --raw RAW.npz   # reuse saved recurrences

What it does (details, sources and measured errors in README.md beside this file):

1. twin-multipole recurrences (``recurrence.py``) to p+q <= M_GEN in scaled float64,
   checked against exact rationals (``fractions``) and J&O's printed polynomials;
2. packs the far-field coefficient tables T[m, q] of the 11 families to m <= M_RT
   (the runtime evaluates c_m(lambda) exactly for any lambda from them);
3. for NLAM Chebyshev nodes in ln(lambda) on [0.1, 10]: sums the J&O 'arbitrary
   separation' series (singular functions split off, J&O 3.20-3.21) with M_GEN terms
   and fits the near-contact form
   ``S = g1/xi + g2 L + C + g3 xi L + sum_j h_j phi_j(xi)`` (g's from Townsend 2023)
   on a window where the series is converged; C and h_j are stored per node;
4. measures the join error, the interpolation error in lambda and the convergence of
   the constants, and writes them into the npz provenance string.
"""
from __future__ import annotations

import argparse
import datetime
import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
sys.path.insert(0, ROOT)

from recurrence import run_exact, run_float, scaled_binomials  # noqa: E402
from wallsd._kernels.twosphere import (  # noqa: E402
    evaluate_pairs,
    family_coefficients,
    singular_coefficients,
    singular_series_coefficients,
)

# --------------------------------------------------------------------------------------
# settings
# --------------------------------------------------------------------------------------
M_GEN = 800          # recurrence truncation used for the fits
M_RT = 400           # truncation stored for the runtime series
NLAM = 41            # Chebyshev nodes in ln(lambda)
LAM_RANGE = (0.1, 10.0)
NB = 9               # number of fitted polynomial-log near-field terms h_j (xi, xi^2 L, ...)
XI_A = 0.03          # fit window xi in [XI_A, xi_b(lambda)], xi_b = 0.1 + 0.06 phi^2
XI_JOIN = 0.065      # near-contact form used for xi < XI_JOIN (all lambda)
S_FAR = 4.0          # plain series for s >= S_FAR
NFIT = 100
FORMAT_VERSION = 1   # layout of the npz, checked by wallsd.hydro.twosphere
M_PERT = 300         # truncation of the rounding-sensitivity rerun

FUNCTION_NAMES = ("XA11", "XA12", "YA11", "YA12", "YB11", "YB12", "XC11", "XC12",
                  "YC11", "YC12", "XG11", "XG12", "YG11", "YG12", "YH11", "YH12",
                  "XM11", "XM12", "YM11", "YM12", "ZM11", "ZM12")

# recurrence runs: key, family, initial values, root multipole n
RUNS = (("X1", "X", "PV", 1), ("Y1", "Y", "PV", 1), ("YC", "Y", "Q", 1),
        ("XM", "X", "PV", 2), ("YM", "Y", "PV", 2), ("ZM", "Z", "PV", 2),
        ("XC", "XC", "Q", 1))

# the 11 families of coefficient polynomials (formulas.md 2.3 and 3.2):
# name, (run, array), prefactor, lambda**(m mod 2) factor, parity of the 11 series,
# sign of the KK 12 function relative to its series
FAMILIES = (
    ("XA", ("X1", "P1"), 1.0, 0, 0, -1.0),
    ("YA", ("Y1", "P1"), 1.0, 0, 0, -1.0),
    ("YB", ("Y1", "Q1"), 2.0, 0, 1, -1.0),
    ("XC", ("XC", "Q1"), 1.0, 1, 0, -1.0),
    ("YC", ("YC", "Q1"), 1.0, 1, 0, +1.0),
    ("XG", ("X1", "P2"), 0.75, 0, 1, -1.0),
    ("YG", ("Y1", "P2"), 0.75, 0, 1, -1.0),
    ("YH", ("YC", "P2"), -0.375, 1, 0, +1.0),
    ("XM", ("XM", "P2"), 1.0, 1, 0, +1.0),
    ("YM", ("YM", "P2"), 1.0, 1, 0, +1.0),
    ("ZM", ("ZM", "P2"), 1.0, 1, 0, -1.0),
)
PARITY = np.array([p if w == 0 else 1 - p for (_, _, _, _, p, _) in FAMILIES for w in (0, 1)],
                  dtype=np.int64)
SIGN = np.array([1.0 if w == 0 else sg for (*_, sg) in FAMILIES for w in (0, 1)])
LAM_EXP = np.array([e for (_, _, _, e, _, _) in FAMILIES], dtype=np.int64)
ZETA3 = 1.2020569031595942854


def log(msg: str) -> None:
    print(msg, flush=True)


# --------------------------------------------------------------------------------------
# 1. recurrences and self-checks
# --------------------------------------------------------------------------------------
def check_exact(M: int = 30) -> float:
    """float64 kernel vs exact rationals, all runs, p+q <= M. Returns max relative error."""
    worst = 0.0
    Bs = scaled_binomials(M + 6)
    for key, fam, init, nroot in RUNS:
        Pe, _, Qe = run_exact(fam, M, init, nroot)
        o = run_float(fam, M, init, nroot, Bs)
        for n in (1, 2):
            for name, D in (("P", Pe), ("Q", Qe)):
                A = o[f"{name}{n}"]
                for p in range(M + 1):
                    for q in range(M + 1 - p):
                        ex = D.get((n, p, q), 0)
                        if ex:
                            exf = float(ex) / 2.0 ** (p + q)
                            worst = max(worst, abs(A[p, q] - exf) / abs(exf))
                        elif abs(A[p, q]) > 1e-15 * np.abs(A).max():
                            # exact zeros may come out as round-off residues (~1e-21)
                            raise AssertionError(f"{key} {name}{n}[{p},{q}] should vanish")
    return worst


def check_printed_polynomials() -> None:
    """Exact f_k polynomials vs those printed by J&O 1984 / Ichiki (formulas.md 2.3, 2.4, 3.2)."""
    from fractions import Fraction as F
    P, _, _ = run_exact("X", 8, "PV", 1)
    fxa = lambda k: [2**k * P.get((1, k - q, q), 0) for q in range(k + 1)]  # noqa: E731
    fxg = lambda k: [F(3, 4) * 2**k * P.get((2, k - q, q), 0) for q in range(k + 1)]  # noqa: E731
    assert fxa(3) == [0, -4, 27, -4], fxa(3)
    assert fxg(4) == [0, -36, 135, -60, 0] and fxg(7) == [0, 144, 108, -1251, 4860, 2160, 0, 0]
    P, _, Q = run_exact("Y", 8, "PV", 1)
    fya = lambda k: [2**k * P.get((1, k - q, q), 0) for q in range(k + 1)]  # noqa: E731
    fyb = lambda k: [2**(k + 1) * Q.get((1, k - q, q), 0) for q in range(k + 1)]  # noqa: E731
    # J&O 1984 Y^A f_6, f_8 (these fail with the printed eq. 4.9, see README)
    assert fya(6) == [0, 4, 54, F(1241, 64), 81, 72, 0]
    assert fya(8) == [0, 0, 279, F(4261, 8), F(126369, 256), F(-117, 8), 648, 288, 0]
    assert fyb(2) == [0, -6, 0] and fyb(3) == [0, -9, 0, 0] and fyb(4) == [0, 0, F(-27, 2), 0, 0]
    _, _, Q = run_exact("XC", 8, "Q", 1)
    fxc = lambda k: [2**k * Q.get((1, k - q, q), 0) for q in range(k + 1)]  # noqa: E731
    assert fxc(3)[2] == 8 and fxc(6)[3] == 64 and fxc(8)[5] == 768  # 8 l^3, 64 l^3, 768 l^5


def run_recurrences(M: int) -> dict:
    Bs = scaled_binomials(M + 6)
    raw = {}
    for key, fam, init, nroot in RUNS:
        t0 = time.time()
        o = run_float(fam, M, init, nroot, Bs)
        for k, v in o.items():
            raw[f"{key}_{k}"] = v
        log(f"  recurrence {key:3s} (family {fam}, init {init}, n={nroot}) M={M}: "
            f"{time.time() - t0:.1f} s")
    return raw


def pack_tables(raw: dict, M: int) -> np.ndarray:
    """packed[f, m(m+1)/2 + q] = pref * Pt_{n, m-q, q} for m <= M."""
    npk = (M + 1) * (M + 2) // 2
    out = np.zeros((len(FAMILIES), npk))
    for f, (_, (run, arr), pref, _, _, _) in enumerate(FAMILIES):
        A = raw[f"{run}_{arr}"]
        for m in range(M + 1):
            q = np.arange(m + 1)
            out[f, m * (m + 1) // 2 + q] = pref * A[m - q, q]
    return out


# --------------------------------------------------------------------------------------
# 2. per-lambda series and near-field fits
# --------------------------------------------------------------------------------------
def phi_scale(lam):
    """Scale of the near-contact region in xi: 4 lam/(1+lam)^2 (1 at lam = 1)."""
    return 4.0 * lam / (1.0 + lam) ** 2


def per_lambda(packed: np.ndarray, lam: float, M: int):
    """plain (22, M+1), rem (22, M+1), g (22, 3) for one lambda (see the kernel docstring)."""
    c = np.zeros((len(FAMILIES), M + 1))
    family_coefficients(packed, LAM_EXP, float(lam), M, c)
    g = singular_coefficients(lam)
    plain = np.zeros((22, M + 1))
    rem = np.zeros((22, M + 1))
    B = [singular_series_coefficients(0, M), singular_series_coefficients(1, M)]
    for f in range(22):
        par = PARITY[f]
        sel = (np.arange(M + 1) % 2) == par
        plain[f, sel] = c[f // 2, sel]
        rem[f] = plain[f] - g[f] @ B[par]
        rem[f, ~sel] = 0.0
    return plain, rem, g


def series_values(plain, rem, g, s):
    """Sign-adjusted series S (22 functions) by the split series, at s (N,)."""
    s = np.asarray(s, float)
    out = np.empty((len(s), 22))
    near = np.zeros((1, 22, 1))
    evaluate_pairs(s, np.zeros(len(s), np.int64), plain[None], rem[None], g[None], near,
                   np.array([0.0]), PARITY, np.ones(22), 1e300, out)
    return out


def near_basis(xi, nb):
    """Columns phi_1..phi_nb = xi, xi^2 L, xi^2, xi^3 L, xi^3, ... (L = ln(1/xi))."""
    L = np.log(1.0 / xi)
    cols = [xi]
    k = 2
    while len(cols) < nb:
        cols.append(xi**k * L)
        if len(cols) < nb:
            cols.append(xi**k)
        k += 1
    return np.array(cols[:nb]).T


def xi_window(lam):
    """Fit window in xi: [XI_A, 0.1 + 0.06 phi(lam)^2] (0.16 at lam = 1, 0.107 at 0.1 and 10)."""
    return XI_A, 0.1 + 0.06 * phi_scale(lam) ** 2


def exact_xc_constants(lam):
    """X11C, X12C at contact (Jeffery 1915 / J&O 6.9-6.10, KK): lam^3 (1+lam)^-3 zeta(3, lam/(1+lam)),
    -lam^3 (1+lam)^-3 zeta(3)."""
    from scipy.special import zeta
    k = lam**3 / (1.0 + lam) ** 3
    return k * float(zeta(3.0, lam / (1.0 + lam))), -k * ZETA3


def fit_near(plain, rem, g, lam, window=None, nb=NB, nfit=NFIT, fix_xc=True):
    """Least-squares near-contact coefficients (22, nb+1): C, h_1..h_nb, and the max
    residual per function."""
    xa, xb = xi_window(lam) if window is None else window
    xi = np.geomspace(xa, xb, nfit)
    S = series_values(plain, rem, g, 2.0 + xi)
    L = np.log(1.0 / xi)
    A = np.column_stack([np.ones_like(xi), near_basis(xi, nb)])
    scale = np.abs(A).max(axis=0)
    As = A / scale
    out = np.zeros((22, nb + 1))
    res = np.zeros(22)
    xc = exact_xc_constants(lam)
    for f in range(22):
        y = S[:, f] - (g[f, 0] / xi + g[f, 1] * L + g[f, 2] * xi * L)
        cols = np.ones(nb + 1, dtype=bool)
        cst = 0.0
        if fix_xc and f in (6, 7):
            cst = xc[0] if f == 6 else -xc[1]          # sign-adjusted series: S12 = -X12C
            cols[0] = False
        coef = np.zeros(nb + 1)
        sol, *_ = np.linalg.lstsq(As[:, cols], y - cst, rcond=None)
        coef[cols] = sol / scale[cols]
        coef[0] += cst
        out[f] = coef
        res[f] = np.abs(A @ coef - y).max()
    return out, res


def cheb_nodes(n, lo, hi):
    """Chebyshev points of the second kind in u = ln(lambda), ascending."""
    k = np.arange(n)
    x = -np.cos(np.pi * k / (n - 1))
    ulo, uhi = math.log(lo), math.log(hi)
    return np.exp(0.5 * (ulo + uhi) + 0.5 * (uhi - ulo) * x)


def bary_interp(nodes_u, values, u):
    """Barycentric interpolation (Chebyshev 2nd kind weights) of values (n, ...) at u."""
    n = len(nodes_u)
    w = np.ones(n)
    w[1::2] = -1.0
    w[0] *= 0.5
    w[-1] *= 0.5
    d = u - nodes_u
    hit = np.nonzero(d == 0.0)[0]
    if len(hit):
        return values[hit[0]].copy()
    c = w / d
    return np.tensordot(c, values, axes=1) / c.sum()


# --------------------------------------------------------------------------------------
# 3. main
# --------------------------------------------------------------------------------------
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="self-checks only")
    ap.add_argument("--raw", help="load (or save, if absent) the raw recurrence tables here")
    ap.add_argument("--out", default=os.path.join(ROOT, "wallsd", "data", "two_sphere_resistance.npz"))
    ap.add_argument("--m-gen", type=int, default=M_GEN)
    ap.add_argument("--m-rt", type=int, default=M_RT)
    args = ap.parse_args(argv)
    t_start = time.time()
    notes = []

    log("self-check: J&O 1984 / Ichiki printed polynomials (exact rationals) ...")
    check_printed_polynomials()
    err = check_exact(30)
    log(f"self-check: float64 kernel vs exact rationals, p+q <= 30: max rel err {err:.2e}")
    notes.append(f"float64 vs exact rationals (p+q<=30): max rel err {err:.1e}")
    if err > 1e-10:
        raise SystemExit("float64 recurrence disagrees with the exact one")
    if args.check:
        return 0

    M = args.m_gen
    if args.raw and os.path.exists(args.raw):
        raw = dict(np.load(args.raw))
        log(f"loaded raw recurrences from {args.raw}")
        notes.append("recurrences loaded from a saved --raw file (a full run takes ~22 min more)")
    else:
        log(f"recurrences to p+q <= {M} ...")
        raw = run_recurrences(M)
        if args.raw:
            np.savez(args.raw, **raw)
    M = min(M, raw["X1_P1"].shape[0] - 1)
    packed_gen = pack_tables(raw, M)
    packed_rt = pack_tables(raw, args.m_rt)

    # float64 rounding of the recurrence: rerun to M_PERT with every scaled binomial
    # perturbed by a random relative 2**-52 and compare c_m(lambda) (rounding sensitivity)
    mp_ = min(M, M_PERT)
    Bs = scaled_binomials(mp_ + 6)
    rng = np.random.default_rng(1)
    Bp = Bs * (1.0 + 2.0**-52 * rng.choice([-1.0, 1.0], size=Bs.shape))
    rawp = {}
    for key, fam, init, nroot in RUNS:
        for k, v in run_float(fam, mp_, init, nroot, Bp).items():
            rawp[f"{key}_{k}"] = v
    pkp = pack_tables(rawp, mp_)
    worst = 0.0
    for lam in (0.1, 1.0, 10.0):
        a = np.zeros((11, mp_ + 1))
        b = np.zeros((11, mp_ + 1))
        family_coefficients(pkp, LAM_EXP, lam, mp_, a)
        family_coefficients(packed_gen, LAM_EXP, lam, mp_, b)
        worst = max(worst, float((np.abs(a - b) / np.maximum(np.abs(b), 1e-300)).max()))
    log(f"rounding sensitivity: c_m (m<={mp_}) with binomials perturbed by 1 ulp: max rel change {worst:.1e}")
    notes.append(f"c_m rounding sensitivity (1-ulp perturbed rerun, m<={mp_}): max rel {worst:.1e}")

    nodes = cheb_nodes(NLAM, *LAM_RANGE)
    near = np.zeros((NLAM, 22, NB + 1))
    resid = np.zeros((NLAM, 22))
    join_err = 0.0
    conv_err = 0.0
    xc_fit_err = 0.0
    for i, lam in enumerate(nodes):
        plain, rem, g = per_lambda(packed_gen, lam, M)
        near[i], resid[i] = fit_near(plain, rem, g, lam)
        # diagnostics: the C that a free fit gives for XC (exact known)
        free, _ = fit_near(plain, rem, g, lam, fix_xc=False)
        xc = exact_xc_constants(lam)
        xc_fit_err = max(xc_fit_err, abs(free[6, 0] - xc[0]), abs(free[7, 0] + xc[1]))
        # series convergence at the bottom of the window: M vs 3M/4 terms
        xa = xi_window(lam)[0]
        p2, r2, _ = per_lambda(packed_gen, lam, (3 * M) // 4)
        Sa = series_values(plain, rem, g, [2 + xa])[0]
        Sb = series_values(p2, r2, g, [2 + xa])[0]
        conv_err = max(conv_err, float(np.max(np.abs(Sa - Sb) / np.maximum(np.abs(Sa), 1e-3))))
        # join: near form vs runtime series (M_RT) at xi_join
        prt, rrt, _ = per_lambda(packed_rt, lam, args.m_rt)
        xj = XI_JOIN
        Srt = series_values(prt, rrt, g, [2 + xj])[0]
        Lj = math.log(1 / xj)
        Sn = np.array([g[f, 0] / xj + g[f, 1] * Lj + g[f, 2] * xj * Lj + near[i, f, 0]
                       + near_basis(np.array([xj]), NB)[0] @ near[i, f, 1:] for f in range(22)])
        join_err = max(join_err, float(np.max(np.abs(Sn - Srt) / np.maximum(np.abs(Srt), 1e-3))))
        log(f"  lambda = {lam:8.5f}: max fit residual {resid[i].max():.1e}, join {join_err:.1e}")
    notes.append(f"near-field fit: max residual {resid.max():.1e}")

    # independent check of the published xi ln(1/xi) coefficients g3: fit them freely
    g3_err = 0.0
    for lam in (0.2, 0.5, 1.0, 2.0, 5.0):
        plain, rem, g = per_lambda(packed_gen, lam, M)
        xa, xb = xi_window(lam)
        xi = np.geomspace(xa, xb, NFIT)
        S = series_values(plain, rem, g, 2.0 + xi)
        L = np.log(1.0 / xi)
        A = np.column_stack([np.ones_like(xi), xi * L, near_basis(xi, 8)])
        sc = np.abs(A).max(axis=0)
        for f in range(22):
            y = S[:, f] - (g[f, 0] / xi + g[f, 1] * L)
            co, *_ = np.linalg.lstsq(A / sc, y, rcond=None)
            d = abs(co[1] / sc[1] - g[f, 2]) / max(abs(g[f, 2]), 1e-2)
            if d > 1e-3:
                log(f"  WARNING: {FUNCTION_NAMES[f]} lambda={lam}: fitted xi L coefficient "
                    f"{co[1] / sc[1]:.6f} vs formula {g[f, 2]:.6f}")
            g3_err = max(g3_err, d)
    log(f"xi ln(1/xi) coefficients, free fit vs formulas (lambda 0.2..5): max rel {g3_err:.1e}")
    notes.append(f"xi ln(1/xi) coefficients from a free fit vs the formulas (lambda 0.2..5): "
                 f"max rel {g3_err:.1e}")
    notes.append(f"series convergence at window bottom (M vs 3M/4 terms) <= {conv_err:.1e}")
    notes.append(f"XC contact constant from a free fit vs exact: <= {xc_fit_err:.1e}")
    notes.append(f"join near/series(M_RT) max rel diff (floor 1e-3): {join_err:.1e}")

    # interpolation check at midpoints in ln(lambda)
    u = np.log(nodes)
    interp_err = 0.0
    xi_chk = None
    for j in range(NLAM - 1):
        um = 0.5 * (u[j] + u[j + 1])
        lam = math.exp(um)
        plain, rem, g = per_lambda(packed_gen, lam, M)
        direct, _ = fit_near(plain, rem, g, lam)
        inter = bary_interp(u, near, um)
        xi_chk = np.geomspace(1e-7, XI_JOIN, 30)
        Bm = np.column_stack([np.ones_like(xi_chk), near_basis(xi_chk, NB)])
        d = np.abs(Bm @ (direct - inter).T).max()
        interp_err = max(interp_err, float(d))
    log(f"lambda interpolation (midpoints, xi <= xi_join): max abs diff {interp_err:.1e}")
    notes.append(f"lambda interpolation of the near form at midpoints: max abs {interp_err:.1e}")

    elapsed = time.time() - t_start
    prov = (f"wallsd two-sphere resistance table; generator tools/two_sphere/generate.py; "
            f"date {datetime.date.today().isoformat()}; recurrences J&O 1984 (4.9 corrected) and "
            f"Jeffrey 1992, float64 scaled, p+q <= {M}; runtime tables m <= {args.m_rt}; "
            f"near-field g's Townsend 2023; near fit NB={NB}, window xi in "
            f"[{XI_A}, 0.1+0.06 phi^2], phi=4 lam/(1+lam)^2, XC contact constants fixed to the exact "
            f"Jeffery values, join xi={XI_JOIN}; {NLAM} Chebyshev nodes in ln(lambda) on "
            f"{LAM_RANGE}; generator wall time {elapsed:.0f} s. Checks: " + "; ".join(notes))
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    np.savez_compressed(
        args.out,
        format_version=np.int64(FORMAT_VERSION),
        function_names=np.array(FUNCTION_NAMES),
        family_names=np.array([f[0] for f in FAMILIES]),
        packed=packed_rt,
        m_max=np.int64(args.m_rt),
        lam_exp=LAM_EXP,
        parity=PARITY,
        sign=SIGN,
        lam_nodes=nodes,
        lam_range=np.array(LAM_RANGE),
        near=near,
        near_nb=np.int64(NB),
        xi_join=np.float64(XI_JOIN),
        s_far=np.float64(S_FAR),
        provenance=np.array(prov),
    )
    log(f"wrote {args.out} ({os.path.getsize(args.out) / 1e6:.1f} MB) in {elapsed:.0f} s")
    log(prov)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
