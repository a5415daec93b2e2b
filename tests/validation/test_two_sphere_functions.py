"""Validation of the exact two-sphere resistance scalars (wallsd.twosphere).

References (every number below is copied from the source named next to it):

* [JO84] Jeffrey & Onishi 1984, J. Fluid Mech. 139, 261: near-contact constants, Tables 2,
  4, 5, 6 (4 decimals; 12 constants in J&O scaling).
* [J92] Jeffrey 1992, Phys. Fluids A 4, 16 (G, H, M); [T23] Townsend 2023, Phys. Fluids 35,
  127126 (corrected near-field forms).
* [REF3] the exact equal-sphere values collected in the project's reference list
  (references.md section 3: s' = 2.01, 2.5, 4.0 at lambda = 1), from J&O 1984 / Jeffrey
  1992 / Townsend 2023 (Lamb's-method data).
* [LAMB] H. Wilson's Lamb's-method two-sphere solver as tabulated in Pecnut/stokesian-dynamics,
  ``find_resistance_scalars/scalars_general_resistance_midfield.txt`` (KK normalization,
  convergence tolerance 1e-6 .. 1e-8).
* [BG72] Batchelor & Green 1972, J. Fluid Mech. 56, 401: ``1 - A ~ 4.077 xi``.
* [SJ26] Stimson & Jeffery 1926, Proc. R. Soc. A 111, 110, and [B61] Brenner 1961, Chem. Eng.
  Sci. 16, 242 (section 3): exact bispherical solutions for two equal spheres moving along
  their line of centres with equal (SJ) or opposite (B) velocities; [JE15] Jeffery 1915,
  Proc. London Math. Soc. 14, 327, eq. 12: two spheres rotating about their line of centres.
  These three are implemented independently below (plain numpy) and checked against the
  far field before they are used near contact.
* [CO69] Cooley & O'Neill 1969: A11X(1) = 0.99536, A12X(1) = -0.35022 (5 digits).
"""

import math

import numpy as np
import pytest

from wallsd.hydro.twosphere import (
    FUNCTION_NAMES,
    join_separations,
    near_field_constants,
    near_field_expansion,
    resistance_scalars,
)

IDX = {n: k for k, n in enumerate(FUNCTION_NAMES)}
ZETA3 = 1.2020569031595942854

#: published tables: relative tolerance, with an absolute floor of half a unit in the last
#: printed digit (the tables are rounded)
PUB_RTOL = 1e-4


def _tol_printed(v: str) -> float:
    """Half a unit in the last printed digit of a decimal string such as '-0.0084855'."""
    mant = v.lower().split("e")[0]
    dec = len(mant.split(".")[1]) if "." in mant else 0
    exp = int(v.lower().split("e")[1]) if "e" in v.lower() else 0
    return 0.5 * 10.0 ** (exp - dec)


def F(s, lam, name):
    return resistance_scalars(s, lam)[..., IDX[name]]


# ----------------------------------------------------------------------------------------
# independent exact solutions (plain numpy), used as references
# ----------------------------------------------------------------------------------------
def _sinh_minus_x(x):
    """sinh(x) - x without cancellation for small x (Taylor series below 0.5)."""
    x = np.asarray(x, dtype=float)
    out = np.sinh(x) - x
    small = x < 0.5
    xs = x[small]
    x2 = xs * xs
    out[small] = xs * x2 / 6 * (1 + x2 / 20 * (1 + x2 / 42 * (1 + x2 / 72 * (1 + x2 / 110 * (1 + x2 / 156)))))
    return out


def brenner_approach(s):
    """[B61] X11A - X12A for equal spheres approaching each other, cosh(alpha) = s/2."""
    al = math.acosh(s / 2.0)
    n = np.arange(1, int(60.0 / al) + 10, dtype=float)
    k = n * (n + 1) / ((2 * n - 1) * (2 * n + 3))
    num = 4 * np.cosh((n + 0.5) * al) ** 2 + (2 * n + 1) ** 2 * math.sinh(al) ** 2
    # 2 sinh(N al) - N sinh(2 al) = 2 f(N al) - N f(2 al), f(x) = sinh x - x (no cancellation)
    N = 2 * n + 1
    den = 2 * _sinh_minus_x(N * al) - N * _sinh_minus_x(np.array([2 * al]))[0]
    return 4.0 / 3.0 * math.sinh(al) * np.sum(k * (num / den - 1.0))


def stimson_jeffery(s):
    """[SJ26] X11A + X12A for equal spheres translating together along the line of centres."""
    al = math.acosh(s / 2.0)
    n = np.arange(1, int(60.0 / al) + 10, dtype=float)
    k = n * (n + 1) / ((2 * n - 1) * (2 * n + 3))
    num = 4 * np.sinh((n + 0.5) * al) ** 2 - (2 * n + 1) ** 2 * math.sinh(al) ** 2
    den = 2 * np.sinh((2 * n + 1) * al) + (2 * n + 1) * math.sinh(2 * al)
    return 4.0 / 3.0 * math.sinh(al) * np.sum(k * (1.0 - num / den))


def jeffery_xc(s, lam):
    """[JE15] (X11C, X12C) in KK normalization, radii a1 = 1, a2 = lam."""
    a1, a2 = 1.0, lam
    r = s * (a1 + a2) / 2.0
    # focal length c from r = sqrt(a1^2 + c^2) + sqrt(a2^2 + c^2)
    c2 = ((r * r - a1 * a1 - a2 * a2) ** 2 - 4 * a1 * a1 * a2 * a2) / (4 * r * r)
    c = math.sqrt(c2)
    x1, x2 = math.asinh(c / a1), -math.asinh(c / a2)
    m = np.arange(0, int(40.0 / (x1 - x2)) + 10, dtype=float)
    s11 = np.sum(1.0 / np.sinh((m + 1) * x1 - m * x2) ** 3)
    s12 = np.sum(1.0 / np.sinh((m + 1) * (x1 - x2)) ** 3)
    k = math.sinh(x1) ** 3
    return k * s11, -k * s12


def test_function_names_and_shapes():
    assert len(FUNCTION_NAMES) == 22
    assert FUNCTION_NAMES[:4] == ("XA11", "XA12", "YA11", "YA12")
    assert FUNCTION_NAMES[-2:] == ("ZM11", "ZM12")
    assert resistance_scalars(2.5, 1.0).shape == (22,)
    assert resistance_scalars([2.5, 3.0, 10.0], 0.5).shape == (3, 22)
    assert resistance_scalars(np.full((2, 3), 3.0), np.array([1.0, 2.0, 0.5])).shape == (2, 3, 22)


def test_independent_references_against_far_field():
    """The three bispherical references agree with the series where it converges fast, so they
    can be trusted near contact (and the series' normalization and signs are confirmed)."""
    for s in (2.5, 3.0, 4.0, 6.0):
        f = resistance_scalars(s, 1.0)
        assert abs((f[IDX["XA11"]] - f[IDX["XA12"]]) - brenner_approach(s)) < 1e-11
        assert abs((f[IDX["XA11"]] + f[IDX["XA12"]]) - stimson_jeffery(s)) < 1e-11
    for lam in (0.1, 0.5, 1.0, 3.0, 10.0):
        for s in (2.5, 3.0):
            f = resistance_scalars(s, lam)
            x11, x12 = jeffery_xc(s, lam)
            assert abs(f[IDX["XC11"]] - x11) < 1e-11
            assert abs(f[IDX["XC12"]] - x12) < 1e-11 * max(1.0, abs(x12))


# ----------------------------------------------------------------------------------------
# published values
# ----------------------------------------------------------------------------------------
# [REF3] equal spheres; rows: (s', which, values in the order XA YA YB XC YC XG YG YH XM YM ZM)
REF3 = [
    (2.5, "11", "1.7227 1.1649 -0.12415 1.0070 1.0527 0.78409 0.045714 -0.0032529 1.2506 1.0454 1.0024"),
    (4.0, "12", "-0.42721 -0.20448 0.098152 -0.015631 0.008458 -0.25539 -0.0084855 0.019701 "
                "0.074249 -0.031356 -0.001953"),
]
#: [REF3] s' = 2.01 row: these numbers are the four-term near-contact forms of [T23]
#: (a/xi + b L + c + d xi L, with Townsend's constants), not the exact functions.
REF3_201 = "27.033 1.7658 -0.91813 1.0460 1.6325 38.595 0.43737 0.044272 16.344 1.4383 1.0216"
FAM11 = ("XA", "YA", "YB", "XC", "YC", "XG", "YG", "YH", "XM", "YM", "ZM")


@pytest.mark.parametrize("s,which,vals", REF3)
def test_equal_spheres_published_values(s, which, vals):
    """[REF3] lambda = 1 at s' = 2.5 and 4.0: to 1e-4 relative or half a unit in the last
    printed digit, whichever is larger."""
    f = resistance_scalars(s, 1.0)
    for fam, v in zip(FAM11, vals.split()):
        got = f[IDX[fam + which]]
        tol = max(PUB_RTOL * abs(float(v)), _tol_printed(v))
        assert abs(got - float(v)) <= tol, (fam + which, s, got, v)


# [T23] equal-sphere constants as quoted in references.md (Townsend's script, sums to m = 100-150)
T23 = {"XA11": 0.995419, "XA12": -0.350153, "YA11": 0.998317, "YA12": -0.273652, "YB11": 0.238920,
       "YB12": -0.001623, "YC11": 0.702834, "YC12": -0.027464, "XG11": -0.469211, "XG12": 0.195508,
       "YG11": -0.141157, "YG12": 0.102501, "YH11": -0.074012, "YH12": -0.029290, "XM11": 0.716800,
       "XM12": -0.145424, "YM11": 0.884671, "YM12": -0.207581, "ZM11": 1.025097, "ZM12": -0.072311}


def test_equal_spheres_near_contact_form_at_2_01():
    """[REF3] s' = 2.01 row = the truncated four-term near-contact form of [T23]: our
    singular coefficients a, b, d with Townsend's constants [T23] reproduce it to 1e-4
    relative or the printed digits.  The exact functions differ from this form by the O(xi)
    terms it omits: X11C(2.01) = 1.046775 (Jeffery's exact solution, checked below) vs the
    tabulated 1.0460."""
    xi = 0.01
    L = math.log(1 / xi)
    e = near_field_expansion(1.0)
    for fam, v in zip(FAM11, REF3_201.split()):
        a, b, c, d = e[fam + "11"]
        c = T23.get(fam + "11", c)   # XC11: exact 7 zeta(3)/8 on both sides
        tol = max(PUB_RTOL * abs(float(v)), _tol_printed(v))
        assert abs(a / xi + b * L + c + d * xi * L - float(v)) <= tol, fam
    x11, _ = jeffery_xc(2.01, 1.0)
    assert abs(F(2.01, 1.0, "XC11") - x11) < 1e-9
    assert abs(x11 - 1.0460) > 5e-4


def test_townsend_constants_to_their_precision():
    """[T23] constants at lambda = 1.  Townsend truncates oscillating sums at m = 100-150,
    which costs up to ~6e-4 (XM11); our constants (converged series, checked against the
    exact XA and XC solutions to 1e-8) must agree within that."""
    c = near_field_constants(1.0)
    for k, v in T23.items():
        assert abs(c[k] - v) < 6e-4, (k, c[k], v)


# [LAMB] (s', lambda, 11 or 12, 11 values XA .. ZM)
LAMB = [
    (2.025, 1.0, "11", "1.18308730e+01 1.61590039e+00 -7.02024331e-01 1.04199643e+00 1.46432992e+00 "
                       "1.58037971e+01 3.29727734e-01 2.54866110e-02 7.23050573e+00 1.33312338e+00 1.01928914e+00"),
    (2.025, 1.0, "12", "-1.11842820e+01 -8.89093248e-01 9.35578689e-01 -1.37879292e-01 1.62461604e-01 "
                       "-1.60759364e+01 -3.67331831e-01 3.45628585e-01 6.36992242e+00 -8.38299159e-02 -6.42243096e-02"),
    (2.5, 1.0, "11", "1.72266708e+00 1.16486469e+00 -1.24149048e-01 1.00701563e+00 1.05273781e+00 "
                     "7.84088068e-01 4.57144728e-02 -3.25291049e-03 1.25058564e+00 1.04540970e+00 1.00236341e+00"),
    (2.5, 1.0, "12", "-1.04975157e+00 -4.01078913e-01 2.97030705e-01 -6.48467947e-02 4.17153952e-02 "
                     "-1.02307749e+00 -6.77859677e-02 9.01032647e-02 3.76042609e-01 -8.59622478e-02 -2.05042076e-02"),
    (2.5, 0.1, "11", "1.10764334e+00 1.04612516e+00 -5.72436458e-02 1.00015057e+00 1.02397668e+00 "
                     "1.61957700e-01 1.55379522e-02 6.29399911e-03 1.06508574e+00 1.00461959e+00 1.00004406e+00"),
    (2.5, 0.1, "12", "-1.19479240e-01 -7.12004483e-02 8.80826948e-02 -3.85237308e-04 2.19547040e-04 "
                     "-1.79429556e-01 -2.36263861e-02 4.91078201e-04 1.14978881e-03 -1.05064810e-04 -2.05915596e-04"),
    (4.0, 0.1, "11", "1.04286242e+00 1.01357004e+00 -1.15351432e-02 1.00000887e+00 1.00329535e+00 "
                     "4.58704871e-02 1.23648148e-03 3.29428234e-04 1.01312231e+00 1.00014424e+00 1.00000042e+00"),
    (4.0, 0.1, "12", "-6.73912321e-02 -3.71206096e-02 3.15527880e-02 -9.39160218e-05 4.83580420e-05 "
                     "-7.19486641e-02 -3.31391240e-03 1.17556572e-04 3.68162539e-04 -1.56215600e-04 -1.95980362e-05"),
    (4.0, 10.0, "11", "1.06206757e+00 1.01800774e+00 -1.35999247e-03 1.00001766e+00 1.00009563e+00 "
                      "8.87128786e-03 8.19256493e-04 -3.01827364e-05 1.00044757e+00 1.00016317e+00 1.00001085e+00"),
    (4.0, 10.0, "12", "-6.73912321e-01 -3.71206096e-01 3.14902036e-02 -9.39160218e-02 4.83580420e-02 "
                      "-6.70306321e-02 -5.66671552e-03 1.18257162e-01 3.68162539e-01 -1.56215600e-01 -1.95980362e-02"),
]
LAMB_RTOL = 2e-5
LAMB_ATOL = 1e-9


@pytest.mark.parametrize("s,lam,which,vals", LAMB)
def test_lambs_method_table(s, lam, which, vals):
    """[LAMB] unequal and equal spheres, KK normalization, to 2e-5 relative (abs. floor 1e-9
    for the tiny lambda = 0.1 cross terms); s' = 2.025 exercises the fitted near-contact form.
    The table itself is good to ~1e-5 there: at s' = 2.025 its XA11 = 11.8308730 differs from
    the exact [B61]/[SJ26] value 11.8309540 (= ours) by 6.8e-6 relative."""
    f = resistance_scalars(s, lam)
    for fam, v in zip(FAM11, vals.split()):
        if fam == "ZM" and s < 2.1:
            continue  # see test_zm_lamb_table_near_contact
        got = f[IDX[fam + which]]
        assert abs(got - float(v)) <= LAMB_RTOL * abs(float(v)) + LAMB_ATOL, (fam + which, s, lam, got, v)


def test_zm_lamb_table_near_contact():
    """[LAMB] Z^M near contact: the Lamb's-method table differs from the converged series by
    2e-4 at s' = 2.025 (lambda = 1), decreasing like exp(-15 sqrt(xi)) (2.2e-5 at 2.1, 4e-7 at
    2.3) -- the signature of a fixed multipole truncation in the Lamb's-method solver, whereas
    the twin-multipole series is converged there (300 vs 400 terms agree to 1e-9) and every
    other function agrees with the table to 1e-7.  Documented here so that a change on
    either side is noticed."""
    got = F(np.array([2.025, 2.1, 2.3]), 1.0, "ZM11")
    lamb = np.array([1.01928914, 1.01215611, 1.00491701])
    d = got - lamb
    assert 1.5e-4 < d[0] < 3e-4 and 1e-5 < d[1] < 4e-5 and abs(d[2]) < 2e-6


# [JO84] near-contact constants, J&O scaling of the 12 terms; (lambda, A11X, A12X, A11Y, A12Y,
# B11Y, B12Y, C11Y, C12Y)
JO84 = [
    (1.0, 0.9954, -0.3502, 0.9983, -0.2737, 0.2390, -0.0017, 0.7028, -0.0274),
    (0.5, 1.0881, -0.2957, 1.0193, -0.2246, 0.1201, 0.0817, 0.8489, -0.0349),
    (0.25, 1.0836, -0.1880, 1.0073, -0.1181, 0.0620, 0.0593, 0.9280, -0.0349),
]


@pytest.mark.parametrize("row", JO84)
def test_jeffrey_onishi_constants(row):
    """[JO84] Tables 2, 4, 5, 6 (4 decimals; J&O summed their oscillating series only to
    m ~ 100-300, so 1e-4 absolute is the honest tolerance)."""
    lam = row[0]
    c = near_field_constants(lam)
    k1, k2, k3 = 2 / (1 + lam), 4 / (1 + lam) ** 2, 8 / (1 + lam) ** 3   # KK -> J&O for 12
    got = (c["XA11"], k1 * c["XA12"], c["YA11"], k1 * c["YA12"],
           c["YB11"], k2 * c["YB12"], c["YC11"], k3 * c["YC12"])
    for g, v in zip(got, row[1:]):
        assert abs(g - v) <= 1e-4, (lam, got, row)


def test_constants_six_digits_equal_spheres():
    """A11X, A12X at lambda = 1 to 6 digits from the exact [SJ26] and [B61] solutions
    (independent of the series), consistent with [CO69] 0.99536 / -0.35022; X11C, X12C exact
    7 zeta(3)/8, -zeta(3)/8 [JE15]."""
    # [SJ26] at contact: X11A + X12A -> A11 + A12 (log terms cancel), O(xi) error
    sj = stimson_jeffery(2.0 + 1e-7)
    # [B61]: X11A - X12A = 2 g1/xi + 2 g2 L + (A11 - A12) + 2 g3 xi L + O(xi)
    s = 2.0 + 1e-6
    xi = s - 2.0          # the xi that the sum sees (not exactly 1e-6)
    L = math.log(1 / xi)
    b = brenner_approach(s) - (2 * 0.25 / xi + 2 * 9 / 40 * L + 2 * 3 / 112 * xi * L)
    a11_ref, a12_ref = 0.5 * (sj + b), 0.5 * (sj - b)
    c = near_field_constants(1.0)
    assert abs(c["XA11"] - a11_ref) < 1e-6
    assert abs(c["XA12"] - a12_ref) < 1e-6
    assert abs(round(c["XA11"], 5) - 0.99536) < 1e-12 and abs(round(c["XA12"], 5) + 0.35022) < 1e-12
    assert abs(c["XC11"] - 7 * ZETA3 / 8) < 1e-12
    assert abs(c["XC12"] + ZETA3 / 8) < 1e-12


@pytest.mark.parametrize("xi", [1e-7, 1e-5, 1e-3, 0.01, 0.03, 0.064, 0.066, 0.3])
def test_xa_near_contact_against_exact(xi):
    """X11A -+ X12A (lambda = 1) near contact vs [B61] and [SJ26]: the fitted near-contact
    form (xi < 0.065) and the series agree with the exact solutions to 1e-8 relative
    (measured: 4e-10)."""
    f = resistance_scalars(2.0 + xi, 1.0)
    b, sj = brenner_approach(2.0 + xi), stimson_jeffery(2.0 + xi)
    assert abs((f[IDX["XA11"]] - f[IDX["XA12"]]) - b) < 1e-8 * b
    assert abs((f[IDX["XA11"]] + f[IDX["XA12"]]) - sj) < 1e-8 * sj


@pytest.mark.parametrize("lam", [0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 10.0, 0.37, 6.3])
@pytest.mark.parametrize("xi", [1e-6, 1e-4, 1e-2, 0.05, 0.2])
def test_xc_against_jeffery_exact(lam, xi):
    """X11C and X12C vs Jeffery's exact bispherical solution [JE15] for any lambda, from
    near contact to the series region, to 2e-7 relative to |X11C| (about 1; measured
    4e-8 at lambda = 10, 1e-10 at lambda <= 2).  The XC contact constants themselves are the
    exact ones, so this checks the fitted higher-order terms, the series and the join."""
    f = resistance_scalars(2.0 + xi, lam)
    x11, x12 = jeffery_xc(2.0 + xi, lam)
    assert abs(f[IDX["XC11"]] - x11) < 2e-7 * abs(x11)
    assert abs(f[IDX["XC12"]] - x12) < 2e-7 * max(abs(x11), abs(x12))


def test_batchelor_green_limit():
    """[BG72] A = (4/(3 s'))(X11G - X12G)/(X11A - X12A), 1 - A -> 4.077 xi as xi -> 0
    (equal spheres), to 1e-3 relative at xi = 1e-6; also the limit from the constants."""
    xi = 1e-6
    s = 2.0 + xi
    f = resistance_scalars(s, 1.0)
    A = 4.0 / (3.0 * s) * (f[IDX["XG11"]] - f[IDX["XG12"]]) / (f[IDX["XA11"]] - f[IDX["XA12"]])
    assert abs((1.0 - A) / xi / 4.077 - 1.0) < 1e-3
    # exact limit: (1 - A)/xi -> 1/2 - (4/3)(G11 - G12) + 2 (A11 - A12) with the constants
    c = near_field_constants(1.0)
    lim = 0.5 - (4.0 / 3.0) * (c["XG11"] - c["XG12"]) + 2.0 * (c["XA11"] - c["XA12"])
    assert abs(lim / 4.077 - 1.0) < 2e-4


@pytest.mark.parametrize("lam", [0.1, 0.3, 1.0, 2.5, 10.0])
def test_reciprocity_lambda_inverse(lam):
    """Symmetry of the dimensional resistance matrix (A_12 = A_21^T, C_12 = C_21^T,
    M_12 = M_21^T) with F21(s, lam) = F12(s, 1/lam) in KK scaling:
    a1 XA12(s, lam) = a2 XA12(s, 1/lam), a1^3 XC12(s, lam) = a2^3 XC12(s, 1/lam), etc."""
    s = np.array([2.0 + 1e-6, 2.0001, 2.003, 2.02, 2.05, 2.3, 3.0, 5.0, 50.0])
    f = resistance_scalars(s, lam)
    g = resistance_scalars(s, 1.0 / lam)
    for name, p in (("XA12", 1), ("YA12", 1), ("XC12", 3), ("YC12", 3), ("XM12", 3), ("YM12", 3), ("ZM12", 3)):
        a = f[:, IDX[name]]
        b = lam**p * g[:, IDX[name]]
        scale = np.maximum(np.abs(a), 1e-3 * max(1.0, lam**p))
        assert np.all(np.abs(a - b) <= 2e-6 * scale), (name, lam, a, b)


@pytest.mark.parametrize("lam", [0.1, 0.2, 0.5, 1.0, 1.7, 4.0, 10.0])
def test_continuity_at_joins(lam):
    """No jump where the near-contact form hands over to the series, nor where the split
    series hands over to the plain one (s = 4)."""
    s_near, s_far = join_separations(lam)
    for sj in (s_near, s_far):
        lo = resistance_scalars(sj * (1 - 1e-13), lam)
        hi = resistance_scalars(sj * (1 + 1e-13), lam)
        scale = np.maximum(np.abs(hi), 1e-3)
        assert np.all(np.abs(lo - hi) <= 1e-8 * scale), (lam, sj, np.abs(lo - hi) / scale)  # measured <= 3e-10


@pytest.mark.parametrize("lam", [0.1, 1.0, 10.0])
def test_smooth_across_near_join(lam):
    """Third differences across the near/far join are small (no kink)."""
    s_near, _ = join_separations(lam)
    h = 1e-3 * (s_near - 2.0)
    s = s_near + h * np.arange(-3, 4)
    f = resistance_scalars(s, lam)
    d3 = np.diff(f, 3, axis=0)
    scale = np.maximum(np.abs(f).max(axis=0), 1e-3)
    assert np.all(np.abs(d3) <= 1e-8 * scale)


@pytest.mark.parametrize("lam", [0.1, 1.0, 3.0])
def test_large_separation_limits(lam):
    """First terms of the series: XA11 -> 1 + 9 lam/((1+lam)^2 s^2), XA12 ~ -3 lam/((1+lam) s),
    YA12 ~ -(3/2) lam/((1+lam) s), YB12 ~ 6 lam/((1+lam)^2 s^2), XC12 ~ -8 lam^3/((1+lam)^3 s^3)
    (J&O 1984 f_0..f_3); all 11 functions with an isolated value -> 1, the others -> 0."""
    s = 1e4
    f = resistance_scalars(s, lam)
    l1 = 1 + lam
    assert abs((f[IDX["XA11"]] - 1) / (9 * lam / (l1**2 * s**2)) - 1) < 1e-5
    assert abs(f[IDX["XA12"]] / (-3 * lam / (l1 * s)) - 1) < 1e-6
    assert abs(f[IDX["YA12"]] / (-1.5 * lam / (l1 * s)) - 1) < 1e-6
    assert abs(f[IDX["YB12"]] / (6 * lam / (l1**2 * s**2)) - 1) < 1e-6
    assert abs(f[IDX["XC12"]] / (-8 * lam**3 / (l1**3 * s**3)) - 1) < 1e-6
    inf = resistance_scalars(np.inf, lam)
    for k, name in enumerate(FUNCTION_NAMES):
        one = name.endswith("11") and name[:2] in ("XA", "YA", "XC", "YC", "XM", "YM", "ZM")
        assert inf[k] == (1.0 if one else 0.0)
        assert abs(resistance_scalars(1e8, lam)[k] - inf[k]) < 1e-7


def test_near_field_expansion_leading_terms():
    """The singular coefficients returned are the J&O / Jeffrey / Townsend ones at lambda = 1
    (formulas.md 2.4, 3.3): X11A 1/(4 xi) + (9/40) L, X11G 3/(8 xi) + (27/80) L, X12M
    3/(20 xi) + (27/200) L, Y11B -(1/4) L - (1/8) xi L, Z11M - (3/40) xi L."""
    e = near_field_expansion(1.0)
    assert np.allclose(e["XA11"][:2], (0.25, 9 / 40)) and np.allclose(e["XA12"][:2], (-0.25, -9 / 40))
    assert np.allclose(e["XG11"][:2], (3 / 8, 27 / 80)) and np.allclose(e["XG12"][:2], (-3 / 8, -27 / 80))
    assert np.allclose(e["XM12"][:2], (3 / 20, 27 / 200))
    assert np.allclose((e["YB11"][1], e["YB11"][3]), (-0.25, -0.125))
    assert np.allclose(e["ZM11"][3], -3 / 40) and np.allclose(e["ZM12"][3], 3 / 40)
    # the returned expansion reproduces the function near contact
    xi = 1e-5
    f = resistance_scalars(2 + xi, 1.0)
    L = math.log(1 / xi)
    for name, (a, b, c, d) in e.items():
        assert abs(f[IDX[name]] - (a / xi + b * L + c + d * xi * L)) < 20 * xi  # O(xi) remainder


def test_ym12_xi_log_coefficient_corrected():
    """Y12M's xi ln(1/xi) coefficient is (3/2500) l (221 - 748 l + 1902 l^2 - 748 l^3 + 221 l^4)
    (1+l)^-3, not the '-728' of the formula sheet (Jeffrey 1992 eq. 64b via [T23]): a free
    fit of the converged twin-multipole series gives 0.127211 at lambda = 1, 0.043173 at 0.5,
    0.345382 at 2 (tools/two_sphere/README.md, section 3)."""
    for lam, fitted in ((1.0, 0.127211), (0.5, 0.043173), (2.0, 0.345382)):
        d = near_field_expansion(lam)["YM12"][3]
        assert abs(d - fitted) < 5e-4 * fitted  # free-fit precision ~4e-4
        assert abs(d - 3 / 2500 * lam * (221 - 728 * lam + 1902 * lam**2 - 728 * lam**3 + 221 * lam**4)
                   / (1 + lam) ** 3) > 1e-3


def test_errors():
    from wallsd.errors import OverlapError

    with pytest.raises(OverlapError, match="touch or overlap"):
        resistance_scalars(2.0, 1.0)
    with pytest.raises(ValueError, match="touch or overlap"):
        resistance_scalars([3.0, 1.9], 1.0)
    with pytest.raises(ValueError, match="NaN"):
        resistance_scalars(np.nan, 1.0)
    with pytest.raises(ValueError, match=r"outside the supported range \[0.1, 10"):
        resistance_scalars(3.0, 20.0)
    with pytest.raises(ValueError, match="outside the supported range"):
        resistance_scalars(3.0, 0.05)
    with pytest.raises(ValueError, match="NaN or inf"):
        resistance_scalars(3.0, np.nan)
    with pytest.raises(ValueError, match="broadcast"):
        resistance_scalars([3.0, 4.0], [1.0, 2.0, 0.5])
    with pytest.raises(ValueError, match="outside the supported range"):
        near_field_constants(11.0)
