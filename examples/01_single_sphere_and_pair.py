"""Example 01: one sphere and a pair of spheres in unbounded fluid (far-field FTS).

Nondimensionalization: radius a = 1, viscosity mu = 1; forces in mu a U, times in a/U.
Shows the drag of one sphere (U = F/(6 pi)), the stresslet of a sphere in shear
(S_xy = (10/3) pi gamma), and how a neighbour changes the mobility of a pair along the line
of centres (1 - 15/(4 r^4) far away, Batchelor 1976). Runs in well under a second.
"""

import wallsd  # noqa: F401  (first, before numpy: it sets OpenBLAS's spin time, see wallsd/__init__.py)
import numpy as np



def main(smoke: bool = False) -> dict:
    one = wallsd.Scene.from_dict(
        {"spheres": {"positions": [[0.0, 0.0, 0.0]], "radius": 1.0, "forces": [[1.0, 0.0, 0.0]]},
         "flow": {"shear_rate": 1.0}}
    )
    sol = wallsd.solve(one)
    drag = 1.0 / sol.velocities[0, 0]
    sxy = sol.stresslets[0, 0, 1]
    print(f"one sphere: F/U = {drag:.6f} (6 pi = {6 * np.pi:.6f}); S_xy = {sxy:.6f} ((10/3) pi = {10 * np.pi / 3:.6f})")
    seps = [2.5, 4.0, 8.0] if smoke else [2.1, 2.5, 3.0, 4.0, 6.0, 8.0, 16.0]
    rows = []
    for r in seps:
        pair = wallsd.Scene.from_dict(
            {"spheres": {"positions": [[0.0, 0, 0], [r, 0, 0]], "radius": 1.0,
                         "forces": [[1.0, 0, 0], [1.0, 0, 0]]}}
        )
        u = wallsd.solve(pair).velocities[0, 0] * 6 * np.pi
        rows.append((r, u))
        print(f"pair pulled along its axis, r = {r:5.2f}: 6 pi U / F = {u:.6f}")
    return {"drag": drag, "stresslet_xy": sxy, "pair_mobility": rows}


if __name__ == "__main__":
    main()
