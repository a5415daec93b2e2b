"""Linear chains of spheres against slender-body theory (seed: Brady & Bossis 1988, fig. 2;
Durlofsky, Brady & Bossis 1987, sec. 5).

Slender-body references for a straight circular cylinder of half-length l and radius R0,
``eps = 1 / ln(2 l / R0)`` (Batchelor 1970, J. Fluid Mech. 44, 419; Batchelor 1971, J. Fluid
Mech. 46, 813):

* axial translation: ``F = 4 pi mu l U eps (1 + 0.807 eps + 0.829 eps^2)``
* rod along p in a pure strain E: stresslet
  ``S = (4 pi mu l^3 / 3) f(eps) (p.E.p)(p p - I/3)``,
  ``f(eps) = eps (1 + 0.64 eps)/(1 - 1.5 eps) + 1.659 eps^3``

A chain of N touching spheres of radius a is modelled as l = N a, R0 = a. It is not a
cylinder, so SD/SBT ratios tend to a constant close to (not exactly) 1 as N grows; what SD must
reproduce is the slender-body *trend* (the ln(2N) scaling), which pairwise-additive far-field
mobilities miss.
"""

from __future__ import annotations

import numpy as np

from ..scene import Scene


def slender_eps(n: int) -> float:
    return 1.0 / np.log(2.0 * n)


def sbt_axial_velocity(n: int, force: float, a: float = 1.0, mu: float = 1.0) -> float:
    """Axial velocity of a chain of n spheres (l = n a, R0 = a) under total axial force."""
    e = slender_eps(n)
    return force / (4 * np.pi * mu * n * a * e * (1 + 0.807 * e + 0.829 * e**2))


def sbt_stresslet_xy(n: int, e_xy: float, a: float = 1.0, mu: float = 1.0) -> float:
    """S_xy of a chain along the compressional axis (1, -1, 0)/sqrt 2 of the strain with only
    E_xy = E_yx = e_xy nonzero."""
    e = slender_eps(n)
    l = n * a
    p = np.array([1.0, -1.0, 0.0]) / np.sqrt(2)
    E = np.zeros((3, 3))
    E[0, 1] = E[1, 0] = e_xy
    pEp = p @ E @ p
    f = e * (1 + 0.64 * e) / (1 - 1.5 * e) + 1.659 * e**3
    S = (4 * np.pi * mu * l**3 / 3) * f * pEp * (np.outer(p, p) - np.eye(3) / 3)
    return S[0, 1]


def chain_positions(n: int, gap: float, direction, a: float = 1.0) -> np.ndarray:
    d = np.asarray(direction, float)
    d = d / np.linalg.norm(d)
    s = (np.arange(n) - (n - 1) / 2) * (2 * a + gap * a)
    return s[:, None] * d[None, :]


def chain_axial_scene(n: int, gap: float, *, lubrication: bool = True, force: float = 1.0) -> Scene:
    """Chain along x with an axial force on one end sphere (the others force-free)."""
    pos = chain_positions(n, gap, (1.0, 0.0, 0.0))
    F = np.zeros((n, 3))
    F[-1, 0] = force
    d = {"spheres": {"positions": pos.tolist(), "radius": 1.0, "forces": F.tolist()}}
    if lubrication:
        d["lubrication"] = {"cutoff": 2.0}
    return Scene.from_dict(d)


def chain_strain_scene(n: int, gap: float, *, lubrication: bool = True, e_xy: float = 0.5) -> Scene:
    """Chain along the compressional axis of the pure strain E_xy = E_yx = e_xy."""
    pos = chain_positions(n, gap, (1.0, -1.0, 0.0))
    E = [[0.0, e_xy, 0.0], [e_xy, 0.0, 0.0], [0.0, 0.0, 0.0]]
    d = {"spheres": {"positions": pos.tolist(), "radius": 1.0}, "flow": {"strain": E}}
    if lubrication:
        d["lubrication"] = {"cutoff": 2.0}
    return Scene.from_dict(d)
