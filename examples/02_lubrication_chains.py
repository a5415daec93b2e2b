"""Example 02: lubrication makes a chain of spheres move as one slender body.

Nondimensionalization: radius a = 1, viscosity mu = 1, force scale F; velocities in F/(mu a).
A chain of N spheres with gaps of 1e-5 a is pulled along its axis by a force on one end
sphere. With two-sphere lubrication (R = M^-1 + R2B - R2B_inf) the chain is rigid and its
speed follows slender-body theory (Batchelor 1970, cylinder of half-length N a); far-field
Stokesian dynamics without lubrication lets the chain stretch. Runs in about a second.
"""

import wallsd
from wallsd.experiments.chains import chain_axial_scene, sbt_axial_velocity


def main(smoke: bool = False) -> dict:
    rows = []
    for n in ([5, 10] if smoke else [2, 3, 5, 8, 10, 15, 20]):
        lub = wallsd.solve(chain_axial_scene(n, 1e-5)).velocities[:, 0]
        far = wallsd.solve(chain_axial_scene(n, 1e-5, lubrication=False)).velocities[:, 0]
        usb = sbt_axial_velocity(n, 1.0)
        rows.append((n, lub.mean() / usb, (lub.max() - lub.min()) / lub.mean(), far.mean() / usb,
                     (far.max() - far.min()) / far.mean()))
        print(f"N = {n:2d}: with lubrication U/U_SB = {rows[-1][1]:.4f} (spread {rows[-1][2]:.1e}); "
              f"far field only U/U_SB = {rows[-1][3]:.4f} (spread {rows[-1][4]:.2f})")
    return {"rows": rows}


if __name__ == "__main__":
    main()
