"""Pairwise lubrication: ``R = (M-infinity)^-1 + sum over close pairs (R2B - R2B_inf)``.

``R2B`` is the exact two-sphere resistance (Jeffrey & Onishi 1984; Jeffrey 1992; near field
as corrected by Townsend 2023), built from the scalar functions of `wallsd.twosphere`;
``R2B_inf`` is the inverse of the two-sphere far-field grand mobility at the *same level* as
M-infinity (DBB87), so that an isolated pair is exact by construction and only the
near-field part is added (Durlofsky, Brady & Bossis 1987; Brady & Bossis 1988 eq. 18).
Pairs with a scaled gap ``xi = (r - a_i - a_j)/a_mean`` below the scene's cutoff are
corrected; beyond it the far field alone is used.
"""

from __future__ import annotations

import numpy as np

from .._kernels.lubrication import pair_corrections_kernel, scatter_pairs
from .._kernels.plane import PLANE_LOCAL, plane_pair_corrections
from ..dofs import DofMap
from ..errors import OverlapError, SceneError, SolverError
from .linalg import UNPHYSICAL
from ..forces import near_pairs
from ..geometry import SlitCell

#: Size ratios for which the two-sphere functions are tabulated (wallsd.twosphere).
RATIO_RANGE = (0.1, 10.0)


def pair_corrections(x1, a1, x2, a2, dofs_local: np.ndarray, level: str, *, coplanar: bool = False) -> np.ndarray:
    """``R2B - R2B_inf`` for P pairs, (P, 2m, 2m) in the local layout ``dofs_local`` (m entries
    per sphere, sphere 1 then sphere 2).

    ``coplanar``: every pair has z2 = z1 and ``dofs_local`` holds the components even under
    z -> -z (the monolayer layout): the two-sphere mobility is then block diagonal in the
    z-parity, so the inverse of its kept block is the kept block of its inverse and only that
    block (12 x 12 instead of 22 x 22 at FTS) is inverted, each pair in its own frame
    (`wallsd._kernels.plane`); other pairs by the general kernel.

    Parameters
    ----------
    x1, x2 : (P, 3) centres [length]; a1, a2 : (P,) radii [length]
    dofs_local : (m,) full local components kept (wallsd.dofs.DofMap.local)
    level : "FTS" or "FT"; at FT level both R2B and R2B_inf are the FT (A, B, C) parts.
    """
    from .twosphere import resistance_scalars

    x1 = np.ascontiguousarray(x1, float)
    x2 = np.ascontiguousarray(x2, float)
    a1 = np.ascontiguousarray(a1, float)
    a2 = np.ascontiguousarray(a2, float)
    P = len(a1)
    r = np.linalg.norm(x2 - x1, axis=1)
    s = 2.0 * r / (a1 + a2)
    f1 = np.ascontiguousarray(resistance_scalars(s, a2 / a1))
    f2 = f1 if np.array_equal(a1, a2) else np.ascontiguousarray(resistance_scalars(s, a1 / a2))
    loc = np.asarray(dofs_local, np.int64)
    if coplanar:  # in each pair's own frame (`wallsd._kernels.plane`)
        D = np.empty((P, 2 * len(loc), 2 * len(loc)))
        bad = plane_pair_corrections(x1, a1, x2, a2, f1, f2, np.searchsorted(PLANE_LOCAL, loc).astype(np.int64), D)
    else:
        D, bad = _general_corrections(x1, a1, x2, a2, f1, f2, loc, level)
    if bad >= 0:
        raise SolverError(f"the two-sphere far-field mobility of pair {bad} (of {P}) is not positive definite "
                          f"(scaled distance {s[bad]:.6g}); {UNPHYSICAL}")
    return D


def _general_corrections(x1, a1, x2, a2, f1, f2, dofs_local, level):
    """(D, bad) of `pair_corrections` by the general kernel (any directions): the pair's far field
    inverted on all its components of the level, then the kept ones selected."""
    P = len(a1)
    if level == "FT":
        keep22 = np.r_[0:6, 11:17]
    else:
        keep22 = np.arange(22)
    # the kept components (in the level's own layout)
    full_local = np.asarray(dofs_local)
    base = np.arange(6) if level == "FT" else np.arange(11)
    pos = np.searchsorted(base, full_local)
    nb = len(base)
    sel = np.r_[pos, nb + pos]
    D = np.empty((P, len(sel), len(sel)))
    bad = pair_corrections_kernel(x1, a1, x2, a2, f1, f2, keep22.astype(np.int64), sel.astype(np.int64), D)
    return D, bad


def lubrication_pairs(positions: np.ndarray, radii: np.ndarray, dofs: DofMap, cutoff: float,
                      period: float | None = None, *, cell: SlitCell | None = None):
    """The pairs with ``xi < cutoff`` and their ``R2B - R2B_inf``: ``(i, j, D)`` with D (P, 2m, 2m)
    laid out by ``dofs`` (sphere i then sphere j; j's centre is the minimum image in the periodic
    directions of ``cell``, or in x with ``period``: `wallsd.forces.near_pairs`).

    Raises
    ------
    OverlapError
        a pair touches or overlaps (xi <= 0).
    SceneError
        a close pair's radius ratio is outside the tabulated range `RATIO_RANGE`.
    """
    m = dofs.per_sphere
    i, j, rvec, r, xi = near_pairs(positions, radii, cutoff, period, cell=cell)
    if len(i) == 0:
        return i.astype(np.int64), j.astype(np.int64), np.zeros((0, 2 * m, 2 * m))
    if (xi <= 0).any():
        k = int(np.argmin(xi))
        raise OverlapError(
            f"spheres {i[k]} and {j[k]} touch or overlap (scaled gap {xi[k]:.3g}); lubrication "
            "needs a positive gap; reduce the time step or add a repulsive force"
        )
    lam = radii[j] / radii[i]
    bad = (lam < RATIO_RANGE[0] * (1 - 1e-12)) | (lam > RATIO_RANGE[1] * (1 + 1e-12))
    if bad.any():
        k = int(np.nonzero(bad)[0][0])
        raise SceneError(
            f"spheres {i[k]} and {j[k]} have radius ratio {lam[k]:.4g}; two-sphere lubrication is "
            f"tabulated for ratios {RATIO_RANGE[0]} to {RATIO_RANGE[1]}; lower the lubrication cutoff "
            "or change the radii"
        )
    # ratios within round-off of the ends of the range are evaluated at the end (e.g. 0.3/3.0)
    ri, rj = radii[i], np.clip(radii[j], radii[i] * RATIO_RANGE[0], radii[i] * RATIO_RANGE[1])
    D = pair_corrections(positions[i], ri, positions[i] + rvec, rj, dofs.local, dofs.level,
                         coplanar=dofs.symmetry == "monolayer" and not np.any(rvec[:, 2]))
    # (a monolayer in the periodic box has pairs with its own z-images, out of the plane: their
    # full blocks are computed and the kept ones selected, exact since the sum over +-Lz is even)
    return i.astype(np.int64), j.astype(np.int64), D


def lubrication_correction(positions: np.ndarray, radii: np.ndarray, dofs: DofMap, cutoff: float,
                           period: float | None = None, out: np.ndarray | None = None, *,
                           cell: SlitCell | None = None) -> np.ndarray:
    """Dense (n, n) sum over pairs with ``xi < cutoff`` of ``R2B - R2B_inf`` (`lubrication_pairs`),
    laid out by ``dofs``; added into ``out`` (n, n) in place and returned when given (no dense
    temporary)."""
    n = dofs.size
    R = np.zeros((n, n)) if out is None else out
    i, j, D = lubrication_pairs(positions, radii, dofs, cutoff, period, cell=cell)
    if len(i):
        scatter_pairs(D, i, j, dofs.per_sphere, R)
    return R
