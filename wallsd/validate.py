"""`wallsd validate`: exact-reference checks of the installed engine, as an error table.

Each check compares a wallsd result with a published exact value or an independent
computation (sums written out here, not the package's tables) and returns
``(name, reference, error, tolerance)``. The test suite asserts these and many more
(README, "Accuracy"); this is the quick self-check a user runs after installing.
"""

from __future__ import annotations

import numpy as np


def _brenner(alpha: float) -> float:
    """Brenner (1961) eqs. 2.18-2.19: normal-translation resistance of a sphere near a plane."""
    n = np.arange(1, 4000, dtype=float)
    sh = np.sinh(alpha)
    with np.errstate(over="ignore", invalid="ignore"):
        num = 2 * np.sinh((2 * n + 1) * alpha) + (2 * n + 1) * np.sinh(2 * alpha)
        den = 4 * np.sinh((n + 0.5) * alpha) ** 2 - (2 * n + 1) ** 2 * sh**2
        term = n * (n + 1) / ((2 * n - 1) * (2 * n + 3)) * (num / den - 1)
    term = term[np.isfinite(term)]
    return float(4 / 3 * sh * term.sum())


def _jeffery(alpha: float) -> float:
    """Jeffery (1915): rotation about the normal, X^C = sinh^3(alpha) sum cosech^3(n alpha)."""
    n = np.arange(1, 4000, dtype=float)
    with np.errstate(over="ignore"):
        t = 1.0 / np.sinh(n * alpha) ** 3
    return float(np.sinh(alpha) ** 3 * t[np.isfinite(t)].sum())


def run_checks(quick: bool = False) -> list[tuple[str, str, float, float]]:
    import wallsd
    from wallsd.hydro.spherewall import gcb_functions, resistance_scalars

    rows = []
    sc = wallsd.Scene.from_dict({"spheres": {"positions": [[0, 0, 0]], "radius": 1.0, "forces": [[1, 0, 0]]}})
    u = wallsd.solve(sc).velocities[0, 0]
    rows.append(("one sphere: Stokes drag", "U = F / (6 pi mu a)", abs(u * 6 * np.pi - 1), 1e-12))
    for eps in (1e-3, 0.5):
        alpha = float(np.arccosh(1 + eps))
        xa = float(resistance_scalars(np.array([eps]))[0, 0])
        rows.append((f"sphere-plane X^A, gap {eps:g} a", "Brenner 1961 series", abs(xa / _brenner(alpha) - 1), 1e-6))
        xc = float(resistance_scalars(np.array([eps]))[0, 3])
        rows.append((f"sphere-plane X^C, gap {eps:g} a", "Jeffery 1915 sum", abs(xc / _jeffery(alpha) - 1), 1e-6))
    g = gcb_functions(np.array([np.cosh(1.0) - 1]))
    rows.append(("sphere-plane F*_t, alpha = 1", "GCB 1967 I Table 1: -1.5675", abs(float(np.ravel(g["Ft"])[0]) / -1.5675 - 1), 1e-4))
    if quick:
        return rows
    H, L, h = 40.0, 20.0, 1.5431
    sc = wallsd.Scene.from_dict({
        "spheres": {"positions": [[L / 2, h, 0.0]], "radius": 1.0},
        "walls": {"height": H, "period": L, "top_velocity": [H, 0.0, 0.0], "patch_size": 1.0, "patch_growth": 1.4},
        "lubrication": {"cutoff": 2.0},
    })
    sol = wallsd.solve(sc)
    rows.append(("free sphere in shear at h = 1.5431 a", "GCB 1967 I+II: U/(gamma h) = 0.92187",
                 abs(sol.velocities[0, 0] / h / 0.92187 - 1), 2e-4))
    from wallsd.analysis.rheology import observables

    H = 40.0
    sc = wallsd.Scene.from_dict({
        "spheres": {"positions": [[H / 2, H / 2, 0.0]], "radius": 1.0},
        "walls": {"height": H, "period": H, "top_velocity": [1.0, 0.0, 0.0], "patch_size": 2.0, "patch_growth": 1.4},
    })
    ob = observables(sc, wallsd.solve(sc))
    rows.append(("one sphere mid-channel, H = 40 a", "Einstein (eta_r - 1)/phi_A = 5/3",
                 abs((ob["eta_wall"] - 1) / (np.pi / H**2) / (5 / 3) - 1), 1e-3))
    rows.append(("wall-force vs stresslet viscosity", "reciprocal theorem", abs(ob["eta_wall"] - ob["eta_stresslet"]), 1e-12))
    from wallsd.dofs import DofMap
    from wallsd.walls.slit import graded_walls, wall_corrected_mobility

    H, L = 10.0, 40.0
    walls = graded_walls(H, L, 20.0, 0.5, 1.3, x_centre=L / 2)
    M = wall_corrected_mobility(np.array([[L / 2, H / 2, 0.0]]), np.ones(1), DofMap(1, "FTS", "none"), walls)
    nor = 1 - 2.90314 / H + 6.32610 / H**3 - 7.06805 / H**5
    rows.append(("one sphere mid-channel H = 10 a: normal mobility", "Swan & Brady 2010", abs(6 * np.pi * M[1, 1] / nor - 1), 1e-3))
    return rows
