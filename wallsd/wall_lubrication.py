"""Particle-wall lubrication: each sphere near a wall gets the exact sphere-plane resistance in
place of the far field of the patch model.

For sphere ``i`` and wall ``w`` with scaled gap ``eps = (h - a)/a < wall_cutoff`` (h the
centre-to-wall distance) the correction added to ``R = M^-1 + ...`` is a one-body term in the
sphere's velocity relative to the wall (the walls' own motion is the ambient Couette flow, so
``U - U_inf`` etc. are the right arguments):

    dR_iw = R_plane(eps) - R_plane,ff(eps),   R_plane,ff = (M0 + M_Blake(h))^-1

``R_plane`` is the sphere-plane resistance (11 x 11, FTS, local layout of `wallsd.dofs`) built
from the scalar functions of `wallsd.spherewall` with the tensor forms of the two-sphere
functions (the wall plays the role of a second sphere of infinite radius, direction ``d`` from
the sphere towards the wall); ``M0 + M_Blake`` is the far-field one-wall mobility of a lone
sphere (`wallsd.blake`), the limit our patch walls converge to (checked in
tests/validation/test_slit_one_sphere.py). A lone sphere near one wall is therefore exact up to
the patch model's own far-field error (measured in the tests), and R stays symmetric.

Both sides are decomposed into the 11 scalar functions ``XA YA YB XC YC XG YG YH XM YM ZM`` (KK
normalization); the correction is ``T(f_plane - f_ff)`` with ``T`` the linear tensor assembly.
For the functions with an exact sphere-plane solution (`wallsd.spherewall.EXACT`) the difference
is exact. For XG, XM, YM (ZM has no singular term) no exact sphere-plane solution is available:
the correction adds their near-contact singular terms (the lambda -> infinity limits of the
two-sphere lubrication forms), switched off smoothly by ``(1 - eps)^2`` at ``eps = 1``. These
enter only the stresslets of spheres pushed towards a wall (XG) or strained next to it (XM, YM).

The force of the gap acts on the wall: it is part of the spheres' force, torque and stresslet
on the fluid, and enters the wall force through the reciprocal theorem
(`wallsd.resistance.wall_forces_reciprocal`) like every other part of them.
"""

from __future__ import annotations

import numpy as np

from ._kernels.lubrication import _row_blocks
from ._kernels.mobility import _basis
from .blake import one_wall_self_mobility
from .dofs import DofMap
from .errors import OverlapError

#: Order of the scalar functions (as in `wallsd.spherewall`).
NAMES = ("XA", "YA", "YB", "XC", "YC", "XG", "YG", "YH", "XM", "YM", "ZM")
#: Functions that get only their singular near-contact terms (see the module docstring).
APPROXIMATE = ("XG", "XM", "YM", "ZM")

_T_CACHE: dict = {}


def basis_tensors(d) -> np.ndarray:
    """(11, 11, 11): ``T[k]`` is the unit-radius sphere-plane resistance (local full layout, rows
    F, L, S; columns U, Omega, -E_inf) for scalar function ``k`` equal to 1 and all others 0,
    for the unit direction ``d`` from the sphere towards the wall."""
    key = tuple(np.round(np.asarray(d, float), 15))
    if key in _T_CACHE:
        return _T_CACHE[key]
    d = np.asarray(d, float)
    B = _basis()
    G = np.empty((3, 3, 3))
    H = np.empty((3, 3, 3))
    Mt = np.empty((3, 3, 3, 3))
    off = np.array([0, 11, 0], dtype=np.int64)
    T = np.zeros((11, 11, 11))
    for k in range(11):
        f = np.zeros(22)
        f[2 * k] = 1.0
        out = np.zeros((11, 22))
        _row_blocks(d, 1.0, f, off, B, out, G, H, Mt)
        R = out[:, :11].copy()
        R[0:3, 3:6] = R[3:6, 0:3].T
        R[0:3, 6:11] = R[6:11, 0:3].T
        R[3:6, 6:11] = R[6:11, 3:6].T
        T[k] = R
    _T_CACHE[key] = T
    return T


def scalars_of(R: np.ndarray, d) -> tuple[np.ndarray, float]:
    """Least-squares scalar functions (11,) of a unit-radius sphere-plane resistance ``R``
    (11, 11) and the relative residual of the fit (0 for a matrix with the symmetry of a sphere
    near a plane)."""
    T = basis_tensors(d).reshape(11, -1).T
    f, *_ = np.linalg.lstsq(T, R.ravel(), rcond=None)
    res = np.linalg.norm(T @ f - R.ravel()) / np.linalg.norm(R)
    return f, float(res)


def far_field_scalars(eps: float, d) -> np.ndarray:
    """The scalar functions of ``(M0 + M_Blake)^-1`` at scaled gap ``eps`` (unit radius)."""
    d = np.asarray(d, float)
    Mb = one_wall_self_mobility(1.0, 1.0 + eps, -d)
    R = np.linalg.inv(Mb)
    return scalars_of(0.5 * (R + R.T), d)[0]


def approximate_taper(eps):
    """Switch for the approximate (singular-term) functions: ``(1 - eps)^2`` below 1, else 0."""
    eps = np.asarray(eps, float)
    return np.where(eps < 1.0, (1.0 - np.minimum(eps, 1.0)) ** 2, 0.0)


def correction_scalars(eps, d) -> np.ndarray:
    """``f_plane - f_ff`` (11,) at scaled gap ``eps`` for direction ``d`` (unit radius), the
    approximate functions replaced by their tapered singular terms."""
    from .spherewall import resistance_scalars

    f_ex = np.asarray(resistance_scalars(np.asarray([eps], float)))[0]
    df = f_ex - far_field_scalars(eps, d)
    w = float(approximate_taper(eps))
    for name in APPROXIMATE:
        k = NAMES.index(name)
        df[k] = w * f_ex[k]
    return df


def _scale(a: float) -> np.ndarray:
    """Diagonal D with R(a) = D R(1) D (A ~ a, B and G ~ a^2, C, H, M ~ a^3)."""
    return np.r_[np.full(3, np.sqrt(a)), np.full(8, a**1.5)]


def lone_sphere_correction(a: float, eps: float, d) -> np.ndarray:
    """The full local (11, 11) correction ``dR`` for one sphere of radius ``a`` at scaled gap
    ``eps`` from a wall in direction ``d``."""
    T = basis_tensors(d)
    dR = np.tensordot(correction_scalars(eps, d), T, axes=1)
    D = _scale(a)
    dR = D[:, None] * dR * D[None, :]
    return 0.5 * (dR + dR.T)


def near_wall_items(scene, cutoff: float):
    """(sphere index, wall 0 bottom / 1 top, scaled gap) of every sphere within ``cutoff``
    (scaled gap) of a wall. Raises OverlapError for a sphere touching or crossing a wall."""
    x = scene.spheres.positions
    a = scene.spheres.radii
    H = float(scene.walls.height)
    gaps = np.stack([x[:, 1] - a, H - x[:, 1] - a], axis=1) / a[:, None]
    if (gaps <= 0).any():
        i, w = np.unravel_index(np.argmin(gaps), gaps.shape)
        raise OverlapError(
            f"sphere {i} touches or crosses the {'bottom' if w == 0 else 'top'} wall (scaled gap "
            f"{gaps[i, w]:.3g}); particle-wall lubrication needs a positive gap; reduce the time "
            "step or add a repulsive force"
        )
    ii, ww = np.nonzero(gaps < cutoff)
    return ii, ww, gaps[ii, ww]


def wall_correction(scene, dofs: DofMap) -> np.ndarray:
    """Dense (n, n) sum of the particle-wall corrections of a scene between walls, laid out by
    ``dofs`` (only the diagonal sphere blocks are non-zero)."""
    n = dofs.size
    R = np.zeros((n, n))
    ii, ww, eps = near_wall_items(scene, float(scene.lubrication.wall_cutoff))
    if len(ii) == 0:
        return R
    a = scene.spheres.radii
    base = np.arange(6) if dofs.level == "FT" else np.arange(11)
    sel = np.asarray(dofs.local)
    m = dofs.per_sphere
    for i, w, e in zip(ii, ww, eps):
        d = np.array([0.0, -1.0, 0.0]) if w == 0 else np.array([0.0, 1.0, 0.0])
        dR = lone_sphere_correction(float(a[i]), float(e), d)
        dR = dR[np.ix_(base, base)][np.ix_(np.searchsorted(base, sel), np.searchsorted(base, sel))]
        R[i * m:(i + 1) * m, i * m:(i + 1) * m] += dR
    return R
