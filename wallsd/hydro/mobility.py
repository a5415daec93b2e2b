"""Grand mobility assembly.

``M`` maps force-like unknowns (F, L, S exerted *on the fluid* by each sphere, DBB87's
convention) to velocity-like ones (U - U_inf, Omega - Omega_inf, -E_inf):

    (U - U_inf, Omega - Omega_inf, -E_inf) = M . (F, L, S)

Rows and columns are ordered by `wallsd.dofs.DofMap`. Walls (patches, far-wall term) join
this module in a later layer; the particle-particle part is Durlofsky, Brady & Bossis (1987).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._kernels.mobility import fill_grand_mobility
from ..dofs import DofMap

__all__ = ["GrandMatrix", "mobility_matrix"]


@dataclass(frozen=True, eq=False)
class GrandMatrix:
    """A grand mobility or resistance matrix with its labelling.

    Attributes
    ----------
    matrix : (n, n) float
        mobility: rows velocity-like, columns force-like; resistance: the transpose labelling.
    rows, cols : tuple of str
        one label per row/column, e.g. ``"U.x[3]"`` (x-velocity of sphere 3 relative to the
        ambient flow), ``"E.xy[0]"`` (minus the ambient strain component on basis tensor
        (xy + yx)/sqrt 2 at sphere 0), ``"F.x[3]"``, ``"S.xx-yy[1]"``; basis in `wallsd.dofs`.
    dofs : DofMap
    kind : {"mobility", "resistance"}
    """

    matrix: np.ndarray
    rows: tuple
    cols: tuple
    dofs: DofMap
    kind: str

    def __array__(self, dtype=None, copy=None):
        return self.matrix if dtype is None else self.matrix.astype(dtype)

    @property
    def shape(self):
        return self.matrix.shape


def mobility_matrix(positions: np.ndarray, radii: np.ndarray, dofs: DofMap) -> np.ndarray:
    """Far-field grand mobility M-infinity for spheres at ``positions`` (N, 3) [length] with
    ``radii`` (N,) [length], laid out by ``dofs``; (n, n) float, symmetric positive definite
    for non-overlapping spheres. Units: mu = 1."""
    pos = np.ascontiguousarray(positions, dtype=float)
    rad = np.ascontiguousarray(radii, dtype=float)
    out = np.empty((dofs.size, dofs.size))
    fill_grand_mobility(pos, rad, dofs.local, out)
    return out
