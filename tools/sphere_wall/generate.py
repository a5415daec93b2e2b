#!/usr/bin/env python
"""Generate ``wallsd/data/sphere_wall_resistance.npz`` (exact sphere-plane resistance scalars).

Usage::

    .venv/bin/python tools/sphere_wall/generate.py            # table + all checks (~5 min, 2 cores)
    .venv/bin/python tools/sphere_wall/generate.py --check    # checks only, no file written
    .venv/bin/python tools/sphere_wall/generate.py --quick    # skip the slow multiple-precision
                                                              # near-contact cross-check

What it does (details, sources and measured errors in README.md beside this file):

1. evaluates the exact bipolar solutions (Brenner 1961, Jeffery 1915, O'Neill 1964, Dean &
   O'Neill 1963 / GCB 1967 I, fixed sphere in shear fs 4.8 / GCB 1967 II) at the Chebyshev
   nodes of NPANEL panels in u = ln(eps), eps in [1e-6, 1e3]: float64 (``bipolar.py``,
   cancellation-free forms) for eps < EPS_MP, mpmath with the formulas as printed
   (``bipolar_mp.py``) for eps >= EPS_MP;
   and the axisymmetric stream-function solutions (Stimson & Jeffery 1926 / Brenner 1961,
   ``axisym.py``: normal translation and the axisymmetric strain), and for YM, ZM the dense
   m = 1, 2 strain solutions (``m1_field.py``, ``m1_strain.py``: eps >= 2.6e-3, fitted
   near-contact expansion below);
2. converts them to the eleven KK-normalized functions XA YA YB XC YC XG YG YH XM YM ZM (sign convention
   of J&O: on the fluid; d from the sphere to the wall; see the README for the mapping);
3. stores per panel the Chebyshev coefficients of the smooth remainders
   ``g = f - a/eps - b ln(1/eps)`` (eps <= 1) or ``g = (f - f_inf) (1+eps)^p`` (eps >= 1);
4. fits the near-contact expansion ``f = a/eps + b L + c0 + c1 eps L + ...`` (L = ln(1/eps));
5. runs every check listed in the README and writes the measured numbers into the
   provenance string of the npz.
"""
from __future__ import annotations

import argparse
import datetime
import math
import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # the dense m = 1 solves: threads only contend
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
sys.path.insert(0, ROOT)

import axisym as ax  # noqa: E402
import bipolar as bf  # noqa: E402
import bipolar_mp as bm  # noqa: E402
import m1_strain as m1  # noqa: E402
from reference_values import BRENNER, GCB1, GCB2, SHAT, half_ulp  # noqa: E402
from far_field import swan_brady_scalars  # noqa: E402

# --------------------------------------------------------------------------------------
# settings
# --------------------------------------------------------------------------------------
EPS_RANGE = (1e-6, 1e3)
EPS_MP = 0.5             # mpmath (formulas as printed) for eps >= EPS_MP, float64 below
DPS = 40                 # mpmath digits
N_NEAR = 7               # panels in u on [ln 1e-6, 0] (remainder after the singular terms)
N_FAR = 4                # panels in u on [0, ln 1e3] (scaled far-field form)
DEG = 16                 # Chebyshev degree per panel (Lobatto nodes)
FORMAT_VERSION = 3

EXACT9 = ("XA", "YA", "YB", "XC", "YC", "XG", "YG", "YH", "XM")     # closed-form bipolar solutions
EXACT = EXACT9 + ("YM", "ZM")                                      # + the dense m = 1, 2 solutions
#: near contact f ~ a/eps + b ln(1/eps) + ...: (a, b) (fs 4.3, 4.4, 4.7, 5.1, 5.2)
SING = {"XA": (1.0, 0.2), "YA": (0.0, 8 / 15), "YB": (0.0, -0.2), "XC": (0.0, 0.0),
        "YC": (0.0, 0.4), "XG": (1.5, -1.2), "YG": (0.0, 0.7), "YH": (0.0, -0.1),
        "XM": (0.6, -1.08), "YM": (0.0, 0.96), "ZM": (0.0, 0.0)}
#: far field f ~ f_inf + O((a/h)^p): (f_inf, p)
FAR = {"XA": (1.0, 1), "YA": (1.0, 1), "YB": (0.0, 4), "XC": (1.0, 3), "YC": (1.0, 3),
       "XG": (0.0, 2), "YG": (0.0, 2), "YH": (0.0, 3), "XM": (1.0, 3), "YM": (1.0, 3), "ZM": (1.0, 3)}
ZETA3 = 1.2020569031595942854


def log(msg: str) -> None:
    print(msg, flush=True)


def eps_of(alpha: float) -> float:
    """cosh(alpha) - 1 = 2 sinh^2(alpha/2)."""
    return 2.0 * math.sinh(0.5 * alpha) ** 2


def alpha_of(eps: float) -> float:
    """arccosh(1 + eps) without the rounding of 1 + eps: 2 asinh(sqrt(eps/2))."""
    return 2.0 * math.asinh(math.sqrt(0.5 * eps))


# --------------------------------------------------------------------------------------
# exact functions
# --------------------------------------------------------------------------------------
def kk_from_gcb(g: dict, h) -> dict:
    """KK functions (on the fluid, d from the sphere to the wall) from the GCB functions
    (on the sphere, paper coordinates).  Derivation in the README (section 'Conventions')."""
    return {
        "XA": g["lamB"],
        "YA": -g["Ft"],
        "YB": -2 * g["Tt"],
        "XC": g["XCpl"],
        "YC": -g["Tr"],
        "YG": -1.5 * h * (g["Ft"] + g["Fs"]) - g["Tt"],
        "YH": 0.5 * (g["Ts"] + g["Tr"]) + 0.75 * h * g["Fr"],
        # diagnostics
        "YB_rot": -1.5 * g["Fr"],
    }


def exact_f64(eps: float, factor: float = 30.0) -> dict:
    al = alpha_of(eps)
    N = bf.n_terms(al, factor)
    g = {"lamB": bf.brenner_lambda(al, N), "XCpl": bf.jeffery_xc(al)}
    for kind in "trs":
        g.update(bf.oneill_family(al, kind, N))
    out = kk_from_gcb(g, 1.0 + eps)
    out.update(g)
    out.update(ax.m0_f64(al, N))
    return out


def exact_mp(eps: float, factor: float = 30.0, dps: int = DPS) -> dict:
    import mpmath as mp
    al = alpha_of(eps)
    N = bm.n_terms(al, factor)
    with mp.workdps(dps):
        a = 2 * mp.asinh(mp.sqrt(mp.mpf(eps) / 2))      # consistent with h = 1 + eps below
        g = {"lamB": bm.brenner_lambda(a, N, dps), "XCpl": bm.jeffery_xc(a, None, dps)}
        for kind in "trs":
            g.update(bm.oneill_family(a, kind, N, dps))
        out = kk_from_gcb(g, 1 + mp.mpf(eps))
        out.update(g)
        m0 = ax.m0_mp(a, N, dps)
        out.update(m0)
        out["XM-1"] = m0["XM"] - 1       # far field: XM - 1 ~ (a/h)^3 keeps its digits
        return {k: float(v) for k, v in out.items()}


_YM_CACHE: dict = {}
_YM_FIT: list = []


def ym_dense(eps: float) -> dict:
    if eps not in _YM_CACHE:
        _YM_CACHE[eps] = m1.m1_dense(eps)
    return _YM_CACHE[eps]


def ym_fit_nodes() -> np.ndarray:
    """The table's Lobatto nodes in the near-contact fit window of YM (panels 4 and 5)."""
    br, t = breakpoints(), lobatto(DEG)
    nodes = {math.exp(lo + 0.5 * (hi - lo) * (tj + 1)) for lo, hi in zip(br[:-1], br[1:]) for tj in t}
    lo, hi = m1.FIT_WINDOW
    return np.array(sorted(e for e in nodes if lo <= e <= hi))


def ym_near() -> dict:
    """Near-contact coefficients (c0, c1, ...) of YM and ZM, fitted once to the dense solutions."""
    if not _YM_FIT:
        nodes = ym_fit_nodes()
        _YM_FIT.append({n: m1.fit(nodes, [ym_dense(e)[n] for e in nodes], m1.LOG[n], FIT_TERMS)
                        for n in ("YM", "ZM")})
    return _YM_FIT[0]


def exact9(eps: float) -> dict:
    return exact_mp(eps) if eps >= EPS_MP else exact_f64(eps)


def exact(eps: float) -> dict:
    out = exact9(eps)
    if eps >= m1.EPS_DENSE:
        d = ym_dense(eps)
        out.update({k: d[k] for k in ("YM", "ZM", "YM-1", "ZM-1", "YG_force", "YH_torque")})
    else:
        out.update({n: float(m1.evaluate(co, eps, m1.LOG[n])) for n, co in ym_near().items()})
    return out


def exact_vec(eps: float) -> np.ndarray:
    d = exact(eps)
    return np.array([d[k] for k in EXACT])


# --------------------------------------------------------------------------------------
# table
# --------------------------------------------------------------------------------------
def breakpoints() -> np.ndarray:
    u0, u1 = math.log(EPS_RANGE[0]), math.log(EPS_RANGE[1])
    return np.concatenate((np.linspace(u0, 0.0, N_NEAR + 1), np.linspace(0.0, u1, N_FAR + 1)[1:]))


def to_remainder(eps: float, f: np.ndarray, near: bool) -> np.ndarray:
    out = np.empty(len(EXACT))
    for i, n in enumerate(EXACT):
        if near:
            a, b = SING[n]
            out[i] = f[i] - a / eps - b * math.log(1.0 / eps)
        else:
            finf, p = FAR[n]
            out[i] = (f[i] - finf) * (1.0 + eps) ** p
    return out


def from_remainder(eps: float, g: np.ndarray, near: bool) -> np.ndarray:
    out = np.empty(len(EXACT))
    for i, n in enumerate(EXACT):
        if near:
            a, b = SING[n]
            out[i] = g[i] + a / eps + b * math.log(1.0 / eps)
        else:
            finf, p = FAR[n]
            out[i] = finf + g[i] / (1.0 + eps) ** p
    return out


def lobatto(deg: int) -> np.ndarray:
    """Chebyshev points of the second kind on [-1, 1], ascending."""
    return -np.cos(np.pi * np.arange(deg + 1) / deg)


def cheb_coefficients(values: np.ndarray) -> np.ndarray:
    """Chebyshev coefficients (deg+1, m) of the interpolant through values (deg+1, m) at the
    ascending Lobatto points (discrete cosine transform written out)."""
    deg = values.shape[0] - 1
    v = values[::-1]                      # descending t = cos(pi j/deg)
    j = np.arange(deg + 1)
    w = np.ones(deg + 1)
    w[0] = w[-1] = 0.5
    Tm = np.cos(np.pi * np.outer(j, j) / deg)      # T_k(t_j)
    c = (2.0 / deg) * Tm.T @ (w[:, None] * v)
    c[0] *= 0.5
    c[-1] *= 0.5
    return c


def cheb_eval(c: np.ndarray, t: float) -> np.ndarray:
    b1 = np.zeros(c.shape[1])
    b2 = np.zeros(c.shape[1])
    for k in range(c.shape[0] - 1, 0, -1):
        b1, b2 = 2.0 * t * b1 - b2 + c[k], b1
    return t * b1 - b2 + c[0]


def build_table():
    br = breakpoints()
    t = lobatto(DEG)
    coefs = np.zeros((len(br) - 1, DEG + 1, len(EXACT)))
    near = np.zeros(len(br) - 1, dtype=bool)
    node_cache = {}
    for p, (lo, hi) in enumerate(zip(br[:-1], br[1:])):
        near[p] = hi <= 0.0
        G = np.empty((DEG + 1, len(EXACT)))
        for j, tj in enumerate(t):
            u = lo + 0.5 * (hi - lo) * (tj + 1.0)
            if j == 0:
                u = lo
            if j == DEG:
                u = hi
            eps = math.exp(u)
            if u not in node_cache:
                node_cache[u] = exact(eps)
            d = node_cache[u]
            G[j] = to_remainder(eps, np.array([d[k] for k in EXACT]), near[p])
        coefs[p] = cheb_coefficients(G)
    return br, coefs, near, node_cache


def table_eval(br, coefs, near, eps: float) -> np.ndarray:
    u = math.log(eps)
    p = int(np.clip(np.searchsorted(br, u, side="right") - 1, 0, len(br) - 2))
    lo, hi = br[p], br[p + 1]
    tt = (2.0 * u - lo - hi) / (hi - lo)
    return from_remainder(eps, cheb_eval(coefs[p], tt), near[p])


# --------------------------------------------------------------------------------------
# near-contact expansion
# --------------------------------------------------------------------------------------
near_basis = m1.near_basis  # 1, eps L, eps, eps^2 L, eps^2, ... (L = ln(1/eps)); one definition


#: eps ln(1/eps) coefficients expected near contact: the lambda -> infinity limits of
#: 2 g3/(1 + lambda) of the two-sphere 11 forms (J&O 1984, Jeffrey 1992 via Townsend 2023, fs 2.4,
#: 3.3: e.g. Y11A g3 = (2/375)(16 - 45l + 58l^2 - 45l^3 + 16l^4)(1+l)^-3 -> 64/375), and for XC
#: Jeffery's -1/2 (fs 4.4)
C1_LIMIT = {"XA": 1 / 21, "YA": 64 / 375, "YB": -43 / 125, "XC": -0.5, "YC": 66 / 125,
            "XG": -13 / 14, "YG": 221 / 250, "YH": 1 / 125, "XM": -83 / 35}
FIT_WINDOW = (1e-4, 3e-2)    # near-contact fit: window and number of terms (c0, c1, 9 more)
FIT_TERMS = 11


def fit_near(window=FIT_WINDOW, nterms=FIT_TERMS, npts=80):
    eps = np.geomspace(*window, npts)
    F = np.array([[exact_f64(e)[k] for k in EXACT9] for e in eps])
    A = near_basis(eps, nterms)
    sc = np.abs(A).max(axis=0)
    out = np.zeros((len(EXACT9), nterms))
    res = np.zeros(len(EXACT9))
    for i, n in enumerate(EXACT9):
        a, b = SING[n]
        y = F[:, i] - a / eps - b * np.log(1.0 / eps)
        co, *_ = np.linalg.lstsq(A / sc, y, rcond=None)
        out[i] = co / sc
        res[i] = np.abs(A @ out[i] - y).max()
    return out, res


# --------------------------------------------------------------------------------------
# checks
# --------------------------------------------------------------------------------------
def check_f64_vs_mp(quick: bool) -> tuple[float, float]:
    """float64 (rewritten) vs mpmath (as printed) for the GCB functions and the KK functions."""
    keys = ("lamB", "XCpl", "Ft", "Tt", "Fr", "Tr", "Fs", "Ts") + EXACT9
    worst = 0.0
    eps_list = list(np.geomspace(1e-3, 2.0, 10))
    if not quick:
        eps_list += [1e-5, 1e-4]
    for e in eps_list:
        a, b = exact_f64(e), exact_mp(e)
        worst = max(worst, max(abs(a[k] - b[k]) / abs(b[k]) for k in keys))
    # near contact float64 vs float64 with more terms
    conv = 0.0
    for e in (1e-6, 1e-4, 1e-2, 0.3):
        a, b = exact_f64(e), exact_f64(e, factor=45.0)
        conv = max(conv, max(abs(a[k] - b[k]) / abs(b[k]) for k in keys))
    for e in (0.5, 10.0, 1000.0):
        a, b = exact_mp(e), exact_mp(e, factor=45.0)
        conv = max(conv, max(abs(a[k] - b[k]) / abs(b[k]) for k in keys))
    return worst, conv


def check_published(report: list) -> dict:
    """Max deviation from the printed tables in half-units of the last printed digit, with the
    entries found to be wrong in print (README, 'Typos') excluded and reported separately."""
    out = {}
    w = 0.0
    for al, *vals in GCB1:
        d = exact9(eps_of(al))
        for key, v in zip(("Ft", "Tt", "Fr", "Tr"), vals):
            dev = abs(d[key] - float(v)) / half_ulp(v)
            if (al, key) == (3.0, "Tt"):
                out["gcb1_alpha3_Tt"] = d[key]
                report.append(f"GCB I Table 1 alpha=3 T*_t: ours {d[key]:.7e} vs printed {v} "
                              f"({dev:.1f} half-units; F*_r/T*_t = 4/3 holds to 1e-12)")
                continue
            w = max(w, dev)
    out["gcb1_halfulp"] = w
    w = 0.0
    for al, v in BRENNER:
        lam = exact9(eps_of(al))["lamB"]
        if al == 2.0:
            out["brenner_alpha2"] = lam - float(v)
            continue
        w = max(w, abs(lam - float(v)) / float(v))
    out["brenner_rel"] = w
    w = 0.0
    for al, fs, ts in GCB2:
        d = exact9(eps_of(al))
        w = max(w, abs(d["Fs"] - float(fs)) / half_ulp(fs), abs(d["Ts"] - float(ts)) / half_ulp(ts))
    out["gcb2_halfulp"] = w
    w = 0.0
    for al, st, sr in SHAT:
        d = exact9(eps_of(al))
        dev = max(abs(d["YG"] - float(st)) / half_ulp(st), abs(-d["YH"] - float(sr)) / half_ulp(sr))
        if al == 0.05:
            out["shat_alpha005"] = (d["YG"], -d["YH"])
            report.append(f"fs 5.1 h/a=1.00125 (alpha=0.05): ours Shat_t {d['YG']:.6f}, Shat_r "
                          f"{-d['YH']:.6f} vs printed {st}, {sr} (the printed pair is what N = 200 "
                          "unknowns give: not converged)")
            continue
        w = max(w, dev)
    out["shat_halfulp"] = w
    return out


def two_sphere_comparison() -> list:
    """Sign/normalization check against wallsd.hydro.twosphere at lambda = 10 (rows for the README)."""
    from wallsd.hydro.twosphere import FUNCTION_NAMES, resistance_scalars
    idx = {n: k for k, n in enumerate(FUNCTION_NAMES)}
    lam = 10.0
    rows = []
    r = 1.01
    for eps in (1e-4, 1e-2):
        xi = 2 * eps / (1 + lam)
        f2, f2b = resistance_scalars(2 + xi, lam), resistance_scalars(2 + xi * r, lam)
        fw, fwb = exact(eps), exact(eps * r)
        for n in EXACT:
            s2 = -(f2b[idx[n + "11"]] - f2[idx[n + "11"]]) / math.log(r)
            sw = -(fwb[n] - fw[n]) / math.log(r)
            rows.append((eps, n, fw[n], f2[idx[n + "11"]], sw, s2))
    return rows


def check_far_field() -> dict:
    """Exact functions vs the inverse of the one-wall FTS mobility (Swan & Brady 2007 App. B with
    the sign corrections of fs 6.2): max relative difference per function at h/a = 10, 100."""
    out = {}
    for h in (10.0, 100.0):
        d = exact(h - 1.0)
        sb = swan_brady_scalars(h)
        out[h] = {n: abs(sb[n] - d[n]) / abs(d[n]) for n in EXACT}
        out[h]["XM-1"] = abs((sb["XM"] - 1.0) - d["XM-1"]) / abs(d["XM-1"])
        for n in ("YM", "ZM"):
            out[h][n + "-1"] = abs((sb[n] - 1.0) - d[n + "-1"]) / abs(d[n + "-1"])
    return out


def check_free_sphere() -> list:
    """fs 4.9: force- and torque-free sphere in shear, U/(gamma h) and a Omega/gamma (paper)."""
    rows = []
    for al in (3.0, 1.0):           # h/a = 10.0677, 1.5431
        h = 1.0 + eps_of(al)
        d = exact9(eps_of(al))
        # 6 (U Ft + Om Fr) + 6 h Fs = 0 ; 8 (U Tt + Om Tr) + 4 Ts = 0   (gamma = a = 1)
        M = np.array([[d["Ft"], d["Fr"]], [2 * d["Tt"], 2 * d["Tr"]]])
        U, Om = np.linalg.solve(M, [-h * d["Fs"], -d["Ts"]])
        rows.append((h, U / h, Om))
    return rows


# --------------------------------------------------------------------------------------
# main
# --------------------------------------------------------------------------------------
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="checks only, do not write the table")
    ap.add_argument("--quick", action="store_true", help="skip the slow mpmath near-contact cross-check")
    ap.add_argument("--out", default=os.path.join(ROOT, "wallsd", "data", "sphere_wall_resistance.npz"))
    args = ap.parse_args(argv)
    t_start = time.time()
    notes = []
    report = []

    log("float64 (cancellation-free) vs mpmath (as printed), and truncation ...")
    w, conv = check_f64_vs_mp(args.quick)
    log(f"  max rel difference {w:.1e}; 30/alpha vs 45/alpha terms: {conv:.1e}")
    notes.append(f"float64 vs mpmath-as-printed (eps 1e-5..2): max rel {w:.1e}")
    notes.append(f"truncation 40+30/alpha vs 40+45/alpha terms: max rel {conv:.1e}")
    if w > 1e-11 or conv > 1e-12:
        raise SystemExit("exact solutions not converged / float64 forms disagree")

    log("published tables ...")
    pub = check_published(report)
    for line in report:
        log("  NOTE " + line)
    log(f"  GCB I Tables 1-2: max |ours - printed| = {pub['gcb1_halfulp']:.2f} half-units of the last digit")
    log(f"  Brenner Table 1 (alpha != 2): max rel {pub['brenner_rel']:.1e}; alpha = 2: ours - printed = "
        f"{pub['brenner_alpha2']:.2e}")
    log(f"  fs 4.8 GCB II table: {pub['gcb2_halfulp']:.2f} half-units; fs 5.1 Shat table: "
        f"{pub['shat_halfulp']:.2f} half-units")
    notes.append(f"GCB I Tables 1-2 reproduced to {pub['gcb1_halfulp']:.2f} half-units of the last printed "
                 f"digit except alpha=3 T*_t (ours {pub['gcb1_alpha3_Tt']:.6e}, printed 8.7744e-6)")
    notes.append(f"Brenner Table 1 max rel {pub['brenner_rel']:.1e} (alpha=2 entry off by "
                 f"{pub['brenner_alpha2']:.1e})")
    notes.append(f"fs 4.8 / 5.1 tables: {max(pub['gcb2_halfulp'], pub['shat_halfulp']):.2f} half-units "
                 f"except fs 5.1 alpha=0.05 (ours {pub['shat_alpha005'][0]:.6f}, {pub['shat_alpha005'][1]:.6f}; "
                 "printed 3.76100, 0.575064 = under-converged)")

    log("reciprocity F*_r / T*_t = 4/3, far field (Swan & Brady inverse), free sphere ...")
    rec = 0.0
    for e in np.geomspace(1e-6, 1e3, 40):
        d = exact9(float(e))
        rec = max(rec, abs(d["YB_rot"] / d["YB"] - 1.0))
    log(f"  reciprocity: max |YB(rotation)/YB(translation) - 1| = {rec:.1e}")
    notes.append(f"reciprocity F*_r/T*_t=4/3: max rel {rec:.1e}")
    recg = 0.0
    for e in np.geomspace(1e-6, 1e3, 40):
        d = exact9(float(e))
        recg = max(recg, abs(d["XG_t"] / d["XG"] - 1.0))
    log(f"  XG: force of the strain problem vs stresslet (wall tractions) of the translation problem: "
        f"max rel {recg:.1e}")
    notes.append(f"XG force route (strain) vs wall-traction stresslet route (translation): max rel {recg:.1e}")
    if rec > 1e-10 or recg > 1e-10:
        raise SystemExit("reciprocity violated")
    ff = check_far_field()
    for h, dd in ff.items():
        log(f"  h/a = {h:g}: " + " ".join(f"{k} {v:.1e}" for k, v in dd.items()))
    notes.append("exact vs inverse of Swan-Brady one-wall FTS mobility, max rel: h=10 "
                 f"{max(ff[10.0].values()):.1e}, h=100 {max(ff[100.0].values()):.1e}")
    for h, uh, om in check_free_sphere():
        log(f"  free sphere h/a={h:.6g}: U/(gamma h) = {uh:.6f}, a Omega/gamma = {om:.6f}")

    log("two-sphere lambda = 10 comparison (value, -df/dln eps) ...")
    for row in two_sphere_comparison():
        log("  eps={:g} {:3s} wall {: .5g} two-sphere {: .5g}  slope wall {: .4f} two-sphere {: .4f}".format(*row))

    log("near-contact expansion fit ...")
    near_c, near_res = fit_near()
    alt, _ = fit_near(window=(1e-6, 1e-2), nterms=9)
    dc0 = np.abs(near_c[:, 0] - alt[:, 0])
    dc1 = np.array([abs(near_c[i, 1] - C1_LIMIT[n]) for i, n in enumerate(EXACT9)])
    for i, n in enumerate(EXACT9):
        log(f"  {n}: c0 = {near_c[i, 0]: .9f} (+-{dc0[i]:.0e}), c1 (eps L) = {near_c[i, 1]: .8f} "
            f"(two-sphere limit {C1_LIMIT[n]:.8f}), fit residual {near_res[i]:.1e}")
    notes.append("near-contact constants c0 (XA YA YB XC YC YG YH): "
                 + " ".join(f"{c:.9f}" for c in near_c[:, 0])
                 + f" (window change {dc0.max():.0e}); eps ln(1/eps) coefficients vs the lambda->inf "
                 f"limits of the two-sphere g3: max abs {dc1.max():.0e}")
    if dc1.max() > 1e-6 or dc0.max() > 1e-8:
        raise SystemExit("near-contact expansion inconsistent")
    log("YM, ZM (dense m = 1, 2 solutions, m1_field.py) ...")
    ym = m1.checks(ym_fit_nodes(), ym_near(), ym_dense, exact9)
    for line in ym["lines"]:
        log("  " + line)
    notes.append("YM, ZM: " + "; ".join(ym["lines"]))
    near_c = np.vstack((near_c, ym_near()["YM"][None, :], ym_near()["ZM"][None, :]))

    log("table ...")
    br, coefs, near, nodes = build_table()
    log(f"  {len(br) - 1} panels, degree {DEG}, {len(nodes)} exact evaluations")
    rng = np.random.default_rng(7)
    interp = np.zeros(len(EXACT))
    for p in range(len(br) - 1):
        for tt in np.concatenate((rng.uniform(-1, 1, 6), [-0.999, 0.999])):
            u = br[p] + 0.5 * (br[p + 1] - br[p]) * (tt + 1)
            e = math.exp(u)
            f = exact_vec(e)
            interp = np.maximum(interp, np.abs(table_eval(br, coefs, near, e) - f) / np.abs(f))
    log("  interpolation, max rel error at random points: " + " ".join(
        f"{n} {v:.1e}" for n, v in zip(EXACT, interp)))
    notes.append("interpolation max rel error (" + " ".join(EXACT) + "): "
                 + " ".join(f"{v:.1e}" for v in interp))
    if interp.max() > 1e-9:
        raise SystemExit("interpolation error too large")
    if args.check:
        return 0

    elapsed = time.time() - t_start
    prov = (f"wallsd sphere-plane resistance table; generator tools/sphere_wall/generate.py; date "
            f"{datetime.date.today().isoformat()}; exact bipolar solutions: Brenner 1961 (XA), Jeffery 1915 "
            f"(XC), O'Neill 1964 (YA, YB), Dean & O'Neill 1963 as corrected by GCB 1967 I (YC, YB check), "
            f"fixed sphere in shear fs 4.8 / GCB 1967 II + reciprocal theorem fs 5.1 (YG, YH), "
            f"Stimson-Jeffery 1926 / Brenner 1961 stream function for the m = 0 strain and translation "
            f"(XG from the force, XM from the wall tractions; axisym.py); YM, ZM from dense "
            f"Papkovich-Neuber solutions in bipolar harmonics (m1_field.py, stresslet by quadrature of "
            f"the sphere tractions) for eps >= {m1.EPS_DENSE:g} and its fitted near-contact expansion "
            f"below (m1_strain.py); ZM likewise from the m = 2 strain; float64 "
            f"cancellation-free forms for eps < {EPS_MP}, mpmath {DPS} digits (formulas as printed) above; "
            f"truncation 40+30/alpha; KK normalization, on-fluid sign, d from sphere to wall; "
            f"{len(br) - 1} Chebyshev panels (degree {DEG}) in u = ln(eps) on {EPS_RANGE}; "
            f"generator wall time {elapsed:.0f} s. Checks: " + "; ".join(notes))
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    np.savez_compressed(
        args.out,
        format_version=np.int64(FORMAT_VERSION),
        function_names=np.array(EXACT),
        breaks=br,
        coefs=coefs,
        near=near,
        sing=np.array([SING[n] for n in EXACT]),
        far=np.array([FAR[n] for n in EXACT], dtype=float),
        near_expansion=near_c,
        gap_range=np.array(EPS_RANGE),
        provenance=np.array(prov),
    )
    log(f"wrote {args.out} ({os.path.getsize(args.out) / 1e3:.1f} kB) in {elapsed:.0f} s")
    log(prov)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
