"""One-line conveniences for a single configuration: build the scene's `Model` and solve, or
return its grand mobility or resistance matrix. For many configurations of one scene (a run, a
sweep over positions) build the `Model` once and call ``model.solve(positions)``."""

from __future__ import annotations

from ..hydro.mobility import GrandMatrix
from ..scene import Scene
from .model import Model, Solution

__all__ = ["solve", "grand_mobility", "grand_resistance"]


def solve(scene: Scene, *, route: str | None = None) -> Solution:
    """Solve a scene's configuration (`Model.solve`); ``route`` ("mobility" or "resistance")
    overrides the automatic choice (the mobility route uses M directly, only without
    lubrication)."""
    return Model(scene, route=route).solve()


def grand_mobility(scene: Scene) -> GrandMatrix:
    """The far-field grand mobility of a scene's configuration, at the scene's level and symmetry:
    M-infinity, or between walls the wall-corrected mobility (patches eliminated). It never
    includes lubrication: with ``[lubrication]`` on, `grand_resistance` is M^-1 plus the pair
    corrections, not the inverse of this matrix.

    Returns
    -------
    GrandMatrix with ``kind = "mobility"``: rows velocity-like labels, columns force-like.
    """
    m = Model(scene)
    d = m.dofs
    return GrandMatrix(m.far_field_matrix(scene.spheres.positions), d.velocity_labels(), d.force_labels(), d,
                       "mobility")


def grand_resistance(scene: Scene) -> GrandMatrix:
    """The grand resistance matrix of a scene's configuration.

    Returns
    -------
    GrandMatrix with ``kind = "resistance"``: rows force-like labels (F, L, S on the fluid),
    columns velocity-like labels (U - U_inf, Omega - Omega_inf, -E_inf), so that
    ``P = R V`` in `wallsd.model.model`'s notation.
    """
    m = Model(scene, route="resistance")
    d = m.dofs
    R = m.resistance_matrix(scene.spheres.positions)
    return GrandMatrix(R, d.force_labels(), d.velocity_labels(), d, "resistance")
