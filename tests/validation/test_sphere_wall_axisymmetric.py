"""Validation of the axisymmetric sphere-plane stresslet functions XG and XM (wallsd.spherewall).

XG (stresslet from normal translation = normal force from the axisymmetric strain) and XM
(stresslet of a sphere held fixed in the axisymmetric strain E' = e diag(-1, -1, 2), normal z)
are recomputed here with a separate implementation of the Stimson & Jeffery (1926) stream
function in bipolar coordinates, the method Brenner (1961, Chem. Eng. Sci. 16, 242) used for
the normal drag:

* the sphere data (cosh xi - t)^(3/2) psi_s are projected onto the Gegenbauer functions
  C_{n+1}^{-1/2} by Gauss-Legendre quadrature with their orthogonality (weight 1/(1 - t^2), norm
  2/(n(n+1)(2n+1))) for eps >= 0.05 (the generator uses Brenner's closed-form expansion instead),
  and with the closed form for eps < 0.05 (checked against the projection where both apply);
* the stresslet comes from the tractions on the wall (divergence theorem: S_sphere =
  -ST int_wall (x - x_c) f dS, no far-field contribution for m = 0), the wall shear integral by
  quadrature here (closed form in the generator);
* the force from Stimson & Jeffery's coefficient sum, F_z = -(2 sqrt2 pi/c) sum (a+b+c+d); this
  solution reproduces Brenner's drag lambda_B (checked below against the table's XA).

Independent of this representation:

* [SB07] Swan & Brady 2007, Phys. Fluids 19, 113306, App. B one-wall self mobility (B4 and B6
  with the sign corrections of the formula sheet, section 6.2), inverted: converges to XG and
  XM - 1 like (a/h)^5;
* [J92] Jeffrey 1992, Phys. Fluids A 4, 16 (two-sphere X11G, X11M near-field forms as given by
  Townsend 2023; formula sheet 3.3): their lambda -> infinity limits give the sphere-plane
  coefficients 3/2, -6/5 (XG) and 3/5, -27/25 (XM) of 1/eps and ln(1/eps), and -13/14, -83/35
  of eps ln(1/eps);
* reciprocity R_FE = R_SU^T: XG from the force of the strain problem equals XG from the
  stresslet of the translation problem.
"""

import math

import numpy as np
import pytest

from wallsd.hydro.spherewall import FUNCTION_NAMES, near_contact_expansion, resistance_scalars

IDX = {n: k for k, n in enumerate(FUNCTION_NAMES)}
S2 = math.sqrt(2.0)


def _legendre_all(nmax, t):
    P = np.empty((nmax + 2, t.size))
    P[0] = 1.0
    P[1] = t
    for k in range(1, nmax + 1):
        P[k + 1] = ((2 * k + 1) * t * P[k] - k * P[k - 1]) / (k + 1)
    return P


def _gegenbauer(nmax, t):
    """C_{n+1}^{-1/2}(t) = (P_{n-1} - P_{n+1})/(2n+1), rows n = 1..nmax."""
    P = _legendre_all(nmax, t)
    n = np.arange(1, nmax + 1)[:, None]
    return (P[0:nmax] - P[2:nmax + 2]) / (2 * n + 1)


def _data(alpha, kind, N, project):
    """g_n(alpha), g_n'(alpha), n = 1..N, of (cosh xi - t)^(3/2) psi_s; a = 1, c = sinh alpha."""
    c, h = math.sinh(alpha), math.cosh(alpha)
    n = np.arange(1, N + 1, dtype=float)
    if project:
        t, w = np.polynomial.legendre.leggauss(2 * N + 60)
        rho = math.cosh(alpha) - t
        s = 1 - t * t
        if kind == "t":          # psi_s = r^2/2, r = c sin(eta)/rho
            F = 0.5 * c * c * s * rho**-0.5
            dF = -0.25 * c * c * s * math.sinh(alpha) * rho**-1.5
        else:                    # psi_s = r^2 (z - h), z = c sinh(xi)/rho
            z = c * math.sinh(alpha) / rho
            dz = c * (math.cosh(alpha) * rho - math.sinh(alpha) ** 2) / rho**2
            F = c * c * s * rho**-0.5 * (z - h)
            dF = c * c * s * (-0.5 * math.sinh(alpha) * rho**-1.5 * (z - h) + rho**-0.5 * dz)
        C = _gegenbauer(N, t)
        norm = n * (n + 1) * (2 * n + 1) / 2
        return norm * (C @ (w * F / s)), norm * (C @ (w * dF / s))
    p, q = n - 0.5, n + 1.5
    k = S2 * n * (n + 1) * (np.exp(-p * alpha) / (2 * n - 1) - np.exp(-q * alpha) / (2 * n + 3))
    k1 = S2 * n * (n + 1) * (-np.exp(-p * alpha) + np.exp(-q * alpha)) / 2
    k2 = S2 * n * (n + 1) * (p * np.exp(-p * alpha) - q * np.exp(-q * alpha)) / 2
    if kind == "t":
        return 0.5 * c * c * k, 0.5 * c * c * k1
    return c * c * (-2 * c * k1 - h * k), c * c * (-2 * c * k2 - h * k1)


def stream_function_solution(eps, kind, project):
    """(F_z on the sphere, S_zz on the fluid) for unit translation along +z ('t') or the strain
    ('s'), paper frame (wall z = 0 below the sphere)."""
    alpha = 2 * math.asinh(math.sqrt(eps / 2))
    N = int(40 + 30 / alpha)
    c, h = math.sinh(alpha), math.cosh(alpha)
    g, g1 = _data(alpha, kind, N, project)
    n = np.arange(1, N + 1, dtype=float)
    p, q = n - 0.5, n + 1.5
    # U_n = a (cosh p x - cosh q x) + b (sinh p x - (p/q) sinh q x): no slip on the wall x = 0
    f1 = -2 * np.sinh((n + 0.5) * alpha) * math.sinh(alpha)
    f2 = np.sinh(p * alpha) - p / q * np.sinh(q * alpha)
    d1 = p * np.sinh(p * alpha) - q * np.sinh(q * alpha)
    d2 = p * f1
    det = f1 * d2 - f2 * d1
    a = (g * d2 - f2 * g1) / det
    b = (f1 * g1 - d1 * g) / det
    Fz = -2 * S2 * math.pi / c * np.sum(b * (1 - p / q))
    # wall shear stress: psi_zz = (1 - t)^(1/2) sum U_n''(0) C_{n+1}(t) / c^2, U_n''(0) = -2(2n+1) a_n;
    # int_0^inf psi_zz r dr = int (1 - t)^(-3/2) sum U_n''(0) C dt: by Gauss-Legendre in
    # t = cos(theta) when projecting, else with int (1 - t)^(-3/2) C_{n+1} dt = 4 sqrt2/(2n+1)
    if project:
        th, wt = np.polynomial.legendre.leggauss(max(400, 3 * N))
        th = 0.5 * math.pi * (th + 1)
        wt = 0.5 * math.pi * wt
        t = np.cos(th)
        series = (-2 * (2 * n + 1) * a) @ _gegenbauer(N, t)
        integral = np.sum(wt * np.sin(th) * (1 - t) ** -1.5 * series)
    else:
        integral = -8 * S2 * np.sum(a)
    Szz = 2.0 / 3.0 * h * Fz + 2 * math.pi / 3 * integral
    return Fz, Szz


def independent(eps, project):
    Ft, St = stream_function_solution(eps, "t", project)
    Fs, Ss = stream_function_solution(eps, "s", project)
    return {"XA": -Ft / (6 * math.pi), "XG": Fs / (8 * math.pi), "XG_t": -St / (8 / 3 * math.pi),
            "XM": Ss / (40 / 3 * math.pi)}


PROJECTED = [0.05, 0.2, 1.0, 3.0, 10.0, 30.0, 100.0]
CLOSED = [1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.05]


@pytest.mark.parametrize("eps", PROJECTED)
def test_xg_xm_against_projected_stream_function(eps):
    """Projection + wall quadrature here vs the table: XG (force route) and XM to 2e-8 (measured
    <= 3e-12 up to h = 11, 5.6e-10 / 2.2e-11 at h = 31, 8.8e-9 / 6.9e-11 at h = 101, where this
    float64 evaluation loses digits: XG ~ h^-2 is a difference of O(1) sums), XG from the
    translation stresslet (reciprocity) to 1e-8 up to h = 11 (measured 2.0e-9; at h = 31 and 101
    the float64 cancellation here, 4.6e-8 and 1.6e-6, limits it: 5e-6), and the translation
    drag reproduces XA (Brenner) -- the solution method itself is right."""
    ref = independent(eps, project=True)
    f = resistance_scalars(eps)
    assert abs(ref["XA"] / f[IDX["XA"]] - 1) < 1e-10
    for key, name, tol in (("XG", "XG", 2e-8), ("XG_t", "XG", 1e-8 if eps <= 10 else 5e-6), ("XM", "XM", 2e-8)):
        assert abs(ref[key] / f[IDX[name]] - 1) < tol, (key, ref[key], f[IDX[name]])


@pytest.mark.parametrize("eps", CLOSED)
def test_xg_xm_near_contact(eps):
    """Near contact (closed-form data, 40 + 30/alpha modes = 21 250 at eps = 1e-6): XG by both
    routes and XM equal the table to 1e-9; at eps = 0.05 the closed form equals the projection."""
    ref = independent(eps, project=False)
    f = resistance_scalars(eps)
    for key, name in (("XA", "XA"), ("XG", "XG"), ("XG_t", "XG"), ("XM", "XM")):
        assert abs(ref[key] / f[IDX[name]] - 1) < 1e-9, (key, ref[key], f[IDX[name]])
    if eps == 0.05:
        pr = independent(eps, project=True)
        assert all(abs(pr[k] / ref[k] - 1) < 1e-11 for k in ref)     # measured 3.5e-12


def _swan_brady_axisymmetric(h):
    """[SB07] normal block (F_z, S on (xx + yy - 2zz)/sqrt6) -> (U_z, -E on the same component)
    of the one-wall self mobility, a = mu = 1, wall normal z: B1 (normal part), B4 with the
    sign correction of the formula sheet 6.2 (only its t2, t3 terms survive for F_z) and B6
    (a1, a2, a3, a5 terms; a4 vanishes on this component); returns (XG, XM - 1) of its inverse."""
    r6 = math.sqrt(6.0)
    muf = 1 - (9 / h - 4 / h**3 + 1 / h**5) / 8
    t1 = -(3 / 160) * (15 / h**2 - 12 / h**4 + 5 / h**6)
    t2 = (3 / 32) * (3 / h**2 - 3 / h**4 + 1 / h**6)
    t3 = -(3 / 16) * (3 / h**2 - 3 / h**4 + 1 / h**6)
    # E_ij from F_z: -(t2 P_ij + t3 e_i e_j) (the t1 term has P_iz = 0); on B4 = (P - 2 e e)/sqrt6
    mef = -(2 * t2 - 2 * t3) / r6
    a1 = -(3 / 640) * (10 / h**3 - 24 / h**5 + 9 / h**7)
    a2 = -(9 / 640) * (10 / h**3 - 8 / h**5 + 3 / h**7)
    a3 = (3 / 160) * (20 / h**3 - 24 / h**5 + 9 / h**7)
    a5 = -(3 / 80) * (20 / h**3 - 24 / h**5 + 9 / h**7)
    # B4 : B6 : B4 = 0.9 + a1 (B4:P)^2 + 2 a2 tr(P B4 P B4) + 2 a3 (B4:P)(B4:ee) + a5 (B4:ee)^2
    bp, bn = 2 / r6, -2 / r6
    mes = 0.9 + a1 * bp * bp + 2 * a2 * (2 / 6) + 2 * a3 * bp * bn + a5 * bn * bn
    M = np.array([[muf, mef], [mef, mes]]) / (6 * math.pi)
    R = np.linalg.inv(M)
    return R[1, 0] * r6 / (8 * math.pi), R[1, 1] / (20 * math.pi / 3) - 1


@pytest.mark.parametrize("h", [10.0, 20.0, 50.0, 100.0])
def test_far_field_against_swan_brady_inverse(h):
    """[SB07] inverse, independent of the bipolar solution: relative differences of XG and of
    XM - 1 decay like (a/h)^5 (measured at h = 10 / 20 / 100: XG 9.7e-6 / 3.0e-7 / 9.6e-11,
    XM - 1 1.5e-5 / 4.6e-7 / 4.4e-10)."""
    xg, xm1 = _swan_brady_axisymmetric(h)
    f = resistance_scalars(h - 1.0)
    assert abs(xg / f[IDX["XG"]] - 1) < 1.0 * h**-5
    assert abs(xm1 / (f[IDX["XM"]] - 1) - 1) < 1.6 * h**-5 + 5e-10    # + float64 noise of [SB07]
    # leading far field: XG ~ (a/h)^2 coefficient and XM - 1 ~ (a/h)^3 coefficient of [SB07]
    assert f[IDX["XG"]] > 0 and f[IDX["XM"]] > 1


def test_near_contact_singular_terms_and_two_sphere_limits():
    """[J92] lambda -> infinity limits (formula sheet 5.2): XG ~ (3/2)/eps - (6/5) L,
    XM ~ (3/5)/eps - (27/25) L, L = ln(1/eps): the remainder after them is smooth (its secant
    slope in ln eps between 1e-6 and 1e-5 vanishes to 3e-4, the size of the eps L terms there:
    measured 4e-5 and 1.03e-4; a wrong singular coefficient would leave it O(1) or 1e5);
    the fitted eps L coefficients equal 2 g3/(1 + lam) of J92 19b and 48b for lam -> infinity,
    -13/14 and -83/35 (measured 4e-7 and 2e-7)."""
    e1, e2 = 1e-6, 1e-5
    for name, (a, b) in (("XG", (1.5, -1.2)), ("XM", (0.6, -1.08))):
        r1 = resistance_scalars(e1)[IDX[name]] - a / e1 - b * math.log(1 / e1)
        r2 = resistance_scalars(e2)[IDX[name]] - a / e2 - b * math.log(1 / e2)
        assert abs((r2 - r1) / math.log(e2 / e1)) < 3e-4, name
        assert near_contact_expansion()[name][:2] == (a, b)
    l = 1e7
    g3_xg = (5 + 181 * l - 453 * l**2 + 566 * l**3 - 65 * l**4) / 140 / (1 + l) ** 3
    g3_xm = (5 + 272 * l - 831 * l**2 + 1322 * l**3 - 415 * l**4) / 350 / (1 + l) ** 3
    ex = near_contact_expansion()
    assert abs(ex["XG"][3] - 2 * g3_xg / (1 + l)) < 2e-6
    assert abs(ex["XM"][3] - 2 * g3_xm / (1 + l)) < 2e-6
    # the constants: XG 0.46047, XM 2.53167 (fitted to the exact solution; the table at 1e-6 agrees)
    for name, c0 in (("XG", 0.4604694), ("XM", 2.5316735)):
        assert abs(ex[name][2] - c0) < 1e-6
        a, b = ex[name][:2]
        assert abs(resistance_scalars(1e-6)[IDX[name]] - a * 1e6 - b * math.log(1e6) - c0) < 1e-4
