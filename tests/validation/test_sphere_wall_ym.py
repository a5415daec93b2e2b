"""YM and ZM of `wallsd.hydro.spherewall` (exact since table format 3) against a separate computation.

YM is the stresslet of a sphere held fixed next to a plane wall whose surface moves with the
strain E'.(x - x_c), E' = t n + n t (t parallel to the wall, n its normal; wall at rest, fluid
at rest far away), normalized by (20/3) pi mu a^3.  The generator (tools/sphere_wall/m1_field.py)
solves that problem with a Papkovich-Neuber representation in bipolar harmonics and integrates
the tractions over the sphere.  This file re-solves it with its own code and takes the stresslet
by a **different route**:

* the harmonics w^(1/2) {cosh, sinh}((n+1/2) xi) P_n^m(cos eta) with their gradients from
  the conformal map xi - i eta = ln((zeta + c)/(zeta - c)), zeta = z + i r (the generator uses
  the Jacobian of the inverse map and complex steps), least squares on the no-slip conditions
  at Gauss points;
* the stresslet from the **far field** alone: a wall-bounded flow decays like r^-2,
  u = (3/(2 pi mu)) D x z x/r^5, whose strength is the first moment about the wall of the
  equivalent singularities, D = h F_x + S_xz + L_y/2 (force, stresslet, torque on the fluid,
  centre at height h; Blake 1971's far field of a Stokeslet parallel to a wall, here measured
  numerically for the translation and rotation problems too, whose S_xz are -4 pi YG and
  8 pi YH).  With F_x = -8 pi YG, L_y = 16 pi YH for the strain problem (R_FE = R_SU^T),
  S_xz = (20/3) pi YM follows from the measured D.

ZM (the m = 2 strain E' = e_x e_x - e_y e_y in the wall plane): the same field construction at
order 2 and the stresslet from the **wall shear stress** (`_Field.wall_moment`): the symmetric
traceless first moment of the tractions is conserved between sphere and wall, and the m = 2 far
field (~ r^-3) carries none of it, so S_xx = int_wall x sigma_xz dS (the generator integrates the
sphere tractions instead).

Independent of the generator's code (velocity field, gradients, stresslet route); not
independent of the idea (bipolar harmonics, Papkovich-Neuber).  Near contact (eps < 2.6e-3)
the table holds the fitted near-contact expansion, checked here by its limits: the (24/25)
ln(1/eps) slope and Jeffrey 1992's lambda -> infinity eps ln(1/eps) coefficient.
"""

import contextlib
import math

import numpy as np
import pytest

from wallsd.hydro.spherewall import FUNCTION_NAMES, near_contact_expansion, resistance_scalars

IDX = {n: i for i, n in enumerate(FUNCTION_NAMES)}


def _one_thread():
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:      # pragma: no cover
        return contextlib.nullcontext()
    return threadpool_limits(1)


class _Field:
    """m = 1 Stokes flows between the sphere xi = alpha and the wall xi = 0 (a = mu = 1)."""

    def __init__(self, eps, N=None, order=1):
        self.order = order
        self.al = 2 * math.asinh(math.sqrt(eps / 2))
        self.c, self.h = math.sinh(self.al), 1.0 + eps
        self.N = N or int(20 + (20 if eps < 0.01 else 30) / self.al)

    def bipolar(self, r, z):
        zeta = z + 1j * r
        f = np.log((zeta + self.c) / (zeta - self.c))
        return f.real, -f.imag

    def harmonics(self, r, z, m):
        """Values and (r, z) gradients, (npts, 2N') each, of w^(1/2) g(xi) P_n^m(cos eta) with
        g = e^{-k(alpha - xi)} (1 - e^{-2 k xi}) and e^{-k xi} - e^{-k(2 alpha - xi)}
        (sphere- and wall-localized), k = n + 1/2, P_n^1 = sin(eta) P_n'."""
        zeta = z + 1j * r
        fp = -2 * self.c / (zeta**2 - self.c**2)            # d(xi - i eta)/d zeta
        xi, eta = self.bipolar(r, z)
        xz, ez, xr, er = fp.real, -fp.imag, -fp.imag, -fp.real
        t, s = np.cos(eta)[:, None], np.sin(eta)[:, None]
        n = np.arange(0, self.N + 1)
        P = np.zeros((4, len(r), self.N + 2))        # P_n and its first three derivatives
        P[0, :, 0], P[0, :, 1], P[1, :, 1] = 1.0, t[:, 0], 1.0
        for j in range(1, self.N + 1):
            P[0, :, j + 1] = ((2 * j + 1) * t[:, 0] * P[0, :, j] - j * P[0, :, j - 1]) / (j + 1)
            P[1:, :, j + 1] = P[1:, :, j - 1] + (2 * j + 1) * P[:-1, :, j]
        P, D, D2, D3 = P[..., :-1]
        if m == 0:
            Q, Qe = P, -s * D
        elif m == 1:
            Q, Qe = s * D, -t * D + n * (n + 1) * P
        else:
            Q, Qe = s * s * D2, 2 * s * t * D2 - s**3 * D3
        Q, Qe, k = Q[:, m:], Qe[:, m:], n[m:] + 0.5
        w = np.cosh(xi) - np.cos(eta)
        sw = np.sqrt(w)[:, None]
        X = xi[:, None]
        e1, e2 = np.exp(-k * (self.al - X)), np.exp(-2 * k * X)
        g1, d1 = e1 * (1 - e2), k * e1 * (1 + e2)
        e3, e4 = np.exp(-k * X), np.exp(-k * (2 * self.al - X))
        g2, d2 = e3 - e4, -k * (e3 + e4)
        out = []
        for g, dg in ((g1, d1), (g2, d2)):
            f = sw * g * Q
            fx = (np.sinh(xi) / (2 * np.sqrt(w)))[:, None] * g * Q + sw * dg * Q
            fe = (np.sin(eta) / (2 * np.sqrt(w)))[:, None] * g * Q + sw * g * Qe
            out.append((f, fx * xr[:, None] + fe * er[:, None], fx * xz[:, None] + fe * ez[:, None]))
        return [np.hstack(v) for v in zip(*out)]

    def velocity_columns(self, r, z):
        """(npts, 3, ncols): (u_r, u_phi, u_z) amplitudes of u = grad(x.B + chi) - 2B with
        B = (beta, 0, gamma cos phi), chi cos phi; beta of order m = 0, gamma, chi m = 1 (order 1),
        or B_x + i B_y = beta e^{-i phi}, B_z = gamma cos 2phi, chi cos 2phi; beta m = 1,
        gamma, chi m = 2 (order 2: amplitudes of cos 2phi, sin 2phi, cos 2phi)."""
        cols = []
        k = self.order
        for m, kind in ((k - 1, "beta"), (k, "gamma"), (k, "chi")):
            f, fr, fz = self.harmonics(r, z, m)
            R, Z = r[:, None], z[:, None]
            if kind == "beta":      # x.B = r cos(k phi) beta
                u = (R * fr + f - 2 * f, (-f + 2 * f) * (k == 1), R * fz)
            elif kind == "gamma":   # x.B = z gamma cos(k phi)
                u = (Z * fr, -k * Z * f / R, Z * fz + f - 2 * f)
            else:
                u = (fr, -k * f / R, fz)
            cols.append(np.stack(u, axis=1))
        return np.concatenate(cols, axis=2)

    def solve(self, kind):
        x, wq = np.polynomial.legendre.leggauss(int(1.6 * self.N + 30))
        eta = np.arccos(x)
        rows, rhs = [], []
        for xi in (self.al, 0.0):
            w = np.cosh(xi) - x
            r, z = self.c * np.sin(eta) / w, self.c * np.sinh(xi) / w
            B = self.velocity_columns(r, z)
            zr = z - self.h
            data = {"t": (1 + 0 * r, -1 + 0 * r, 0 * r), "r": (zr, -zr, -r), "s": (zr, -zr, r),
                    "z": (r, -r, 0 * r)}[kind]
            wt = np.sqrt(wq / w)
            for comp in range(3):
                rows.append(B[:, comp, :] * wt[:, None])
                rhs.append((data[comp] if xi > 0 else 0 * r) * wt)
        A, y = np.vstack(rows), np.concatenate(rhs)
        sc = np.linalg.norm(A, axis=0)
        with _one_thread():
            co, *_ = np.linalg.lstsq(A / sc, y, rcond=1e-13)
        self.coef = co / sc
        return np.linalg.norm(A @ self.coef - y) / np.linalg.norm(y)

    def wall_moment(self):
        """S_xx (on the fluid) = int_wall x sigma_xz dS = (pi/2) int r^2 (u_r' - u_phi') dr
        (amplitudes, ' = d/dz at the wall, where u = 0 and sigma_xz = du_x/dz): the symmetric
        traceless first moment of the tractions is conserved between the sphere and the wall,
        and the m = 2 far field (~ r^-3) carries none of it."""
        x, wq = np.polynomial.legendre.leggauss(2 * self.N + 100)
        eta = 0.5 * np.pi * (x + 1)
        r = self.c / np.tan(eta / 2)
        dr = self.c / (2 * np.sin(eta / 2) ** 2) * 0.5 * np.pi * wq
        d = 1e-4 * (np.hypot(r, self.h) - 1)
        u1 = self.velocity_columns(r, d) @ self.coef
        u2 = self.velocity_columns(r, 2 * d) @ self.coef
        du = (4 * u1 - u2) / (2 * d[:, None])
        return 0.5 * np.pi * np.sum(r**2 * (du[:, 0] - du[:, 1]) * dr)

    def far_strength(self):
        """D = lim R^2 u_x(x = z = R/sqrt2) * 2 sqrt2 / (3/(2 pi)), fitted in 1/R."""
        R = (400.0 + 40 * self.h) * 2.0 ** np.arange(6)
        u = self.velocity_columns(R / math.sqrt(2), R / math.sqrt(2)) @ self.coef
        v = u[:, 0] * R**2 * 2 * math.sqrt(2)
        V = np.vander(1 / R, 4, increasing=True)
        return np.linalg.lstsq(V, v, rcond=None)[0][0] / (3 / (2 * math.pi))


@pytest.mark.parametrize("eps", [0.002, 0.005, 0.05, 0.5, 5.0, 50.0, 100.0])
def test_ym_from_the_far_field_equals_the_table(eps):
    """Measured relative agreement: 5.4e-8 (eps = 0.002, where the table holds the fitted
    near-contact expansion), 1.6e-8 (0.005), 4e-9 (0.05), 8e-11 (0.5), 2e-10 (5), ~1e-7 (50, 100:
    the far-field extrapolation); tolerance 1e-6.  Where affordable (eps >= 0.05) the translation
    and rotation problems reproduce their known stresslets (-4 pi YG, 8 pi YH) by the same route."""
    f = resistance_scalars(eps)
    YA, YB, YC, YG, YH = (f[IDX[n]] for n in ("YA", "YB", "YC", "YG", "YH"))
    fld = _Field(eps)
    h, pi = fld.h, math.pi
    if eps < 0.01:           # ~5 s each: the strain problem only
        assert fld.solve("s") < 1e-7
        S = fld.far_strength() - h * (-8 * pi * YG) - 8 * pi * YH
        assert S / (20 * pi / 3) == pytest.approx(f[IDX["YM"]], rel=1e-6)
        return
    # translation U = e_x: F_x = 6 pi YA, L_y = 4 pi YB, S_xz = -4 pi YG
    assert fld.solve("t") < 1e-8
    D = fld.far_strength()
    assert D == pytest.approx(h * 6 * pi * YA - 4 * pi * YG + 2 * pi * YB, rel=1e-6)
    # rotation Omega = e_y: F_x = 4 pi YB, L_y = 8 pi YC, S_xz = 8 pi YH
    assert fld.solve("r") < 1e-8
    D = fld.far_strength()
    assert D == pytest.approx(h * 4 * pi * YB + 8 * pi * YH + 4 * pi * YC, rel=1e-6)
    # strain E' = e_x e_z + e_z e_x
    assert fld.solve("s") < 1e-8
    S = fld.far_strength() - h * (-8 * pi * YG) - 8 * pi * YH
    assert S / (20 * pi / 3) == pytest.approx(f[IDX["YM"]], rel=1e-6)


def test_ym_limits():
    """Far away YM -> 1 with YM - 1 ~ (a/h)^3 (the Swan-Brady inverse agrees to 1.2e-5 of YM - 1
    at h = 10, generator log); near contact YM ~ (24/25) ln(1/eps) + c0 + c1 eps ln(1/eps) with
    c1 the lambda -> infinity limit of Jeffrey 1992's Y11M: 2 x 591/625 (formulas.md 3.3)."""
    eps = np.array([1e-6, 1.01e-6])
    f = resistance_scalars(eps)[:, IDX["YM"]]
    slope = -(f[1] - f[0]) / math.log(1.01)
    assert slope == pytest.approx(0.96, abs=1e-4)
    a, b, c0, c1 = near_contact_expansion()["YM"]
    assert (a, b) == (0.0, 0.96)
    assert c1 == pytest.approx(1182 / 625, rel=1e-4)
    L = math.log(1e6)
    assert f[0] == pytest.approx(0.96 * L + c0 + c1 * 1e-6 * L, abs=1e-7)     # + O(eps)
    for h in (10.0, 100.0, 1001.0):
        y = resistance_scalars(h - 1)[IDX["YM"]] - 1
        assert 0 < y * h**3 < 1.2
    # monotone decreasing from contact to the far field
    g = resistance_scalars(np.geomspace(1e-6, 1e3, 300))[:, IDX["YM"]]
    assert np.all(np.diff(g) < 0)


@pytest.mark.parametrize("eps", [0.002, 0.05, 0.5, 5.0, 50.0])
def test_zm_from_the_wall_shear_stress_equals_the_table(eps):
    """ZM (m = 2 strain E' = e_x e_x - e_y e_y in the wall plane) by a route the generator does
    not use: the wall shear stress moment (`_Field.wall_moment`) of a separately computed field.
    Measured relative agreement 3e-8..9e-8 (the O(delta^2) of the one-sided wall derivative;
    tolerance 1e-6)."""
    fld = _Field(eps, order=2)
    assert fld.solve("z") < 1e-7
    zm = fld.wall_moment() / (20 * math.pi / 3)
    assert zm == pytest.approx(resistance_scalars(eps)[IDX["ZM"]], rel=1e-6)


def test_zm_limits():
    """Far away ZM - 1 ~ (a/h)^3 (Swan-Brady inverse: generator log); near contact ZM tends to a
    finite constant with the eps ln(1/eps) coefficient -3/5, the lambda -> infinity limit of
    Jeffrey 1992's Z11M (g3 = -(3/10)(l^2 + l^4)(1+l)^-3, xi = 2 eps/(1+l))."""
    a, b, c0, c1 = near_contact_expansion()["ZM"]
    assert (a, b) == (0.0, 0.0)
    assert c1 == pytest.approx(-0.6, rel=1e-4)
    f = resistance_scalars(1e-6)[IDX["ZM"]]
    assert f == pytest.approx(c0 + c1 * 1e-6 * math.log(1e6), abs=2e-6)      # + c2 eps, c2 ~ 0.5
    assert 1.0 < c0 < 1.5
    for h in (10.0, 100.0, 1001.0):
        y = resistance_scalars(h - 1)[IDX["ZM"]] - 1
        assert 0 < y * h**3 < 1.0
    g = resistance_scalars(np.geomspace(1e-6, 1e3, 300))[:, IDX["ZM"]]
    assert np.all(np.diff(g[g.size // 10:]) < 0)
