"""Generate the wall patch meshes shipped in meshes/ (see meshes/README.md).

Each mesh is the near region 0 <= x <= L, |z| <= Zc of one wall, axis-aligned quads, graded in z
(edge h_min at z = 0 growing by `growth`), uniform in x with edge ~h_min; written with meshio as
VTU. Run: python tools/make_meshes.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wallsd.walls.mesh import graded_edges, strip_mesh

OUT = Path(__file__).resolve().parents[1] / "meshes"

# name: (H, L, Zc, h_min, growth)
MESHES = {
    "couette_H14_L14": (14.0, 14.0, 28.0, 1.0, 1.4),      # a 25-sphere cell at phi_A = 0.4 (the default scene, 49 spheres at H = L = 19.6, meshes its walls itself)
    "couette_H19.6_L19.6": (19.6, 19.6, 39.2, 0.5, 1.3),  # Durlofsky & Brady 1989 cell (N = 49, phi_A = 0.4)
}


def main():
    OUT.mkdir(exist_ok=True)
    for name, (H, L, Zc, h, g) in MESHES.items():
        ze = graded_edges(Zc, h, g)
        nx = max(1, int(round(L / h)))
        for wall, y in (("bottom", 0.0), ("top", H)):
            m = strip_mesh(y, L, Zc, z_edges=ze, nx=nx)
            path = OUT / f"{name}_{wall}.vtu"
            m.write(path)
            print(f"{path.name}: {m.n_patches} patches, y = {y:g}, L = {L:g}, Zc = {Zc:g}, h_min = {h:g}, growth = {g:g}")


if __name__ == "__main__":
    main()
