"""YM, ZM: sphere-plane stresslets of the m = 1 and m = 2 strain problems (driver of `m1_field.py`).

Part of the generator of ``wallsd/data/sphere_wall_resistance.npz`` (README.md beside this
file).  Paper frame (wall z = 0, d = -e_z), a = mu = 1.  The sphere (fixed) has the surface
velocity E'.(x - x_c) with E'_xz = E'_zx = 1, the wall is at rest, the fluid at rest far away.
In the KK tensor forms (on the fluid, d from the sphere to the wall) its force, torque and
stresslet are

    F_x = -8 pi YG,   L_y = 16 pi YH   (R_FE = R_SU^T: checks of the field),
    S_xz = (20/3) pi YM                (S with the -(u n + n u) term: YM -> 1 far away).

ZM likewise from the m = 2 strain E' = e_x e_x - e_y e_y (in the wall plane): S_xx = (20/3) pi ZM
(no force, no torque; ZM -> 1 far away, -> a finite constant at contact).

`m1_field` solves the problem densely (cost ~ N^3, N = 20 + 30/alpha), which is affordable for
eps >= EPS_DENSE.  Below, YM is the near-contact expansion

    YM = (24/25) L + c0 + c1 eps L + c2 eps + c3 eps^2 L + ...,      L = ln(1/eps),
    ZM =             c0 + c1 eps L + ...

with (24/25) and 0 fixed (the lambda -> infinity limits of Jeffrey 1992's Y11M, Z11M,
formulas.md 5.2) and c0, c1, ... fitted to the dense solutions on FIT_WINDOW.  The same fit applied to the exact YG
(same nodes, same basis) measures the extrapolation error (`extrapolation_check`).
"""
from __future__ import annotations

import math

import numpy as np

import m1_field as mf

EPS_DENSE = 2.6e-3           # dense solutions for eps >= EPS_DENSE
FIT_WINDOW = (EPS_DENSE, 0.15)
FIT_TERMS = 11
YM_LOG = 24.0 / 25.0
#: eps ln(1/eps) coefficient of the lambda -> infinity limit of Jeffrey's Y11M
#: (g3 = (1/625)(24 - 201l + 882l^2 - 1182l^3 + 591l^4)(1+l)^-3, xi = 2 eps/(1 + l)):  2*591/625
YM_C1_LIMIT = 1182.0 / 625.0
#: the same for Z11M: g3 = -(3/10)(l^2 + l^4)(1+l)^-3 -> 2 g3/(1 + l) -> -3/5
ZM_C1_LIMIT = -0.6
LOG = {"YM": YM_LOG, "ZM": 0.0}
C1_LIMIT = {"YM": YM_C1_LIMIT, "ZM": ZM_C1_LIMIT}


def alpha_of(eps: float) -> float:
    return 2.0 * math.asinh(math.sqrt(0.5 * eps))


def m1_dense(eps: float, factor: float = 30.0) -> dict:
    """YM, ZM and the two symmetry checks (force/(-8 pi), torque/(16 pi) of the m = 1 strain
    solution) from the dense solutions."""
    al = alpha_of(eps)
    N = int(20 + factor / al)
    m = 20 * math.pi / 3
    coef, N, res = mf.solve(al, "s", N=N)
    mo = mf.sphere_moments(al, "s", coef, N)
    coef2, _, res2 = mf.solve(al, "z", N=N)
    mz = mf.sphere_moments(al, "z", coef2, N)
    return {"YM": mo["S"][0, 2] / m, "YM-1": (mo["S"][0, 2] - m) / m,
            "ZM": mz["S"][0, 0] / m, "ZM-1": (mz["S"][0, 0] - m) / m,
            "YG_force": -mo["F"][0] / (8 * math.pi), "YH_torque": mo["L"][1] / (16 * math.pi),
            "ZM_force_torque": float(max(np.abs(mz["F"]).max(), np.abs(mz["L"]).max())),
            "residual": max(res, res2), "N": N}


def near_basis(eps, nterms):
    """1, eps L, eps, eps^2 L, eps^2, ..."""
    eps = np.asarray(eps, dtype=float)
    L = np.log(1.0 / eps)
    cols = [np.ones_like(eps)]
    k = 1
    while len(cols) < nterms:
        cols.append(eps**k * L)
        if len(cols) < nterms:
            cols.append(eps**k)
        k += 1
    return np.array(cols).T


def fit(eps, values, b, nterms=FIT_TERMS):
    """Least-squares coefficients c0, c1, ... of f - b L on the given nodes."""
    eps = np.asarray(eps, dtype=float)
    A = near_basis(eps, nterms)
    sc = np.abs(A).max(axis=0)
    co, *_ = np.linalg.lstsq(A / sc, np.asarray(values) - b * np.log(1.0 / eps), rcond=None)
    return co / sc


def evaluate(coef, eps, b):
    eps = np.asarray(eps, dtype=float)
    return b * np.log(1.0 / eps) + near_basis(eps, len(coef)) @ coef


def extrapolation_check(eps_nodes, yg_nodes, yg_exact, nterms=FIT_TERMS):
    """Fit the exact YG (-0.7 L) on the YM nodes and compare the extrapolation with YG itself
    on eps in [1e-6, EPS_DENSE]: max relative error."""
    co = fit(eps_nodes, yg_nodes, 0.7, nterms)
    test = np.geomspace(1e-6, EPS_DENSE, 25)
    ref = np.array([yg_exact(e) for e in test])
    return float(np.max(np.abs(evaluate(co, test, 0.7) - ref) / np.abs(ref))), co


def checks(nodes, coef, dense, ref) -> dict:
    """Checks of YM for the generator's log and provenance.

    nodes: the fit nodes; coef: {"YM": ..., "ZM": ...} fitted near-contact coefficients; dense(eps): cached
    `m1_dense`; ref(eps): dict of the closed-form functions (YG, YH) at eps.
    """
    lines = []
    sym_g = sym_h = 0.0
    for e in list(nodes) + [0.3, 1.0, 3.0, 10.0]:
        d, r = dense(float(e)), ref(float(e))
        sym_g = max(sym_g, abs(d["YG_force"] / r["YG"] - 1))
        sym_h = max(sym_h, abs(d["YH_torque"] / r["YH"] - 1))
    lines.append(f"force and torque of the m = 1 strain solution vs the exact YG, YH (R symmetry), "
                 f"eps {nodes[0]:.2g}..10: max rel {sym_g:.1e}, {sym_h:.1e}")
    ft = max(dense(float(e))["ZM_force_torque"] for e in nodes)
    lines.append(f"m = 2 strain solution: |force|, |torque| <= {ft:.1e} (zero by symmetry)")
    conv = 0.0
    for e in (0.01, 1.0, 100.0):
        d45 = m1_dense(e, 45.0)
        conv = max(conv, *(abs(d45[n] / dense(e)[n] - 1) for n in ("YM", "ZM")))
    lines.append(f"truncation 20+30/alpha vs 20+45/alpha: max rel {conv:.1e}")
    for name, co in coef.items():
        res = max(abs(float(evaluate(co, e, LOG[name])) / dense(float(e))[name] - 1) for e in nodes)
        lines.append(f"{name} near-contact fit ({len(co)} terms, {len(nodes)} nodes on eps {nodes[0]:.3g}.."
                     f"{nodes[-1]:.3g}): c0 = {co[0]:.9f}, c1 = {co[1]:.6f} (lambda->inf limit of "
                     f"Jeffrey's {name[0]}11M g3: {C1_LIMIT[name]:.6f}), max rel residual {res:.1e}")
    nt = len(coef["YM"])
    err, _ = extrapolation_check(nodes, [ref(float(e))["YG"] for e in nodes], lambda e: ref(e)["YG"], nt)
    lines.append(f"the same fit applied to the exact YG extrapolates to eps = 1e-6 with max rel error {err:.1e}")
    e3 = 1e-3
    d3 = m1_dense(e3, 20.0)
    lines.append(f"dense solutions at eps = 1e-3 (N = {int(20 + 20 / alpha_of(e3))}) vs the fits: rel "
                 + ", ".join(f"{n} {abs(float(evaluate(coef[n], e3, LOG[n])) / d3[n] - 1):.1e}" for n in coef))
    return {"lines": lines, "sym": (sym_g, sym_h), "conv": conv, "extrap": err}
