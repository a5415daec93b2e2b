"""Far-field self mobility of one sphere near one plane wall (Blake image system, FTS level).

Swan & Brady 2007 (Phys. Fluids 19, 113306), Appendix B: the DBB87 operators applied to
Blake's (1971) image of a Stokeslet give the image part of the self mobility of a sphere of
radius ``a`` whose centre is at a distance ``h a`` from a wall; added to the isolated-sphere
mobility it is the one-wall analogue of M-infinity ("RPY + Blake").

Printed signs (checked symbolically against the definitions (A1)-(A9) with Blake's image, eq. 5,
in the project's formula notes): B1, B3 and B6 are correct as printed; **B2, B4 and B5 carry
the wrong sign in print** and are used here with the sign reversed. The physical checks that
fix the signs: a sphere pushed parallel to the wall turns in the rolling sense (far field of
Goldman, Cox & Brenner 1967 I, eq. 2.64: T*_t = (3/32)(a/h)^4); a force towards the wall gives
an image strain E_nn > 0.

wallsd uses this matrix for two things:

* as the **far field that the particle-wall lubrication correction subtracts** (the exact
  sphere-plane resistance minus the inverse of this mobility; `wallsd.wall_lubrication`), and
* as an independent check of the patch walls (a sphere near one wall of a wide cell).

The formulas are evaluated in `wallsd._kernels.wall.blake_self_mobility` (one place, shared with
the particle-wall near field's kernel).

Conventions: internal DBB87 signs, ``(U - U_inf, Omega - Omega_inf, -E_inf) = M (F, L, S)``
with F, L, S exerted on the fluid; the 11 local components of `wallsd.dofs` (U, Omega, five
strain components in the orthonormal basis). The wall normal ``n`` points from the wall into
the fluid (``+e_y`` for the bottom wall y = 0, ``-e_y`` for the top wall); the formulas are
written with ``n`` so that they hold for either wall (the top wall is the bottom wall turned
by a proper rotation).
"""

from __future__ import annotations

import numpy as np

from .._kernels.wall import blake_self_mobilities


def one_wall_self_mobility_unit(h, n) -> np.ndarray:
    """`one_wall_self_mobility` of unit-radius spheres at centre distances ``h`` (K,) [radii]
    from the wall with normal ``n``: (K, 11, 11), one vectorised evaluation."""
    h = np.atleast_1d(np.asarray(h, float))
    if not (np.all(np.isfinite(h)) and np.all(h > 0)):
        raise ValueError(f"one_wall_self_mobility: need h > 0, got {h!r}")
    out = np.empty((len(h), 11, 11))
    blake_self_mobilities(h, np.ascontiguousarray(n, dtype=float), out)
    return out


def one_wall_self_mobility(a: float, h: float, n) -> np.ndarray:
    """Far-field FTS self mobility (11, 11) of a sphere of radius ``a`` [length] whose centre is
    ``h`` [length] from one plane wall with unit normal ``n`` into the fluid: the isolated
    sphere plus the Blake image terms (Swan & Brady 2007 App. B, signs as in the module
    docstring), in the full local layout of `wallsd.dofs`, internal DBB87 signs. The radius
    enters as M(a) = D^-1 M(1; h/a) D^-1 with D = (a^1/2 for U, a^3/2 for Omega and E).
    """
    if not (np.isfinite(h) and h > 0 and np.isfinite(a) and a > 0):
        raise ValueError(f"one_wall_self_mobility: need a > 0 and h > 0, got a={a!r}, h={h!r}")
    D = 1.0 / np.r_[np.full(3, np.sqrt(a)), np.full(8, a**1.5)]
    return D[:, None] * one_wall_self_mobility_unit(h / a, n)[0] * D[None, :]
