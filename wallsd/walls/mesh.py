"""Wall patch meshes: PatchMesh (points, cells, centroids, areas), generation, meshio I/O and
validation.

A wall's *near region* is the strip ``0 <= x < L`` (periodic in x) by ``|z| <= Zc`` of the plane
``y = y_wall``; it is tiled into planar patches (quads or triangles) that each carry one uniform
traction. Graded meshes put small patches under the particle layer (z ~ 0) and let them grow
towards ``|z| = Zc``. Everything here is geometry; the hydrodynamics of patches lives in
`wallsd.mobility` and its kernels.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import MeshError

SUPPORTED_CELLS = ("quad", "triangle")
#: Relative tolerance of the geometric checks (in units of the strip size).
GEOM_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class PatchMesh:
    """Planar patches of one wall.

    Attributes
    ----------
    points : (V, 3) float [length], vertices (all with y = y_wall)
    cells : (P, k) int, vertex indices per patch, k = 4 (quad) or 3 (triangle), counter-clockwise
        seen from the fluid is not required
    cell_type : "quad" or "triangle"
    y_wall : float [length]
    period : float [length], L
    half_width : float [length], Zc
    """

    points: np.ndarray
    cells: np.ndarray
    cell_type: str
    y_wall: float
    period: float
    half_width: float

    @property
    def n_patches(self) -> int:
        return len(self.cells)

    @property
    def vertices(self) -> np.ndarray:
        """(P, k, 3) vertex coordinates per patch [length]."""
        return self.points[self.cells]

    @property
    def centroids(self) -> np.ndarray:
        """(P, 3) area centroids [length]."""
        v = self.vertices
        if self.cell_type == "triangle":
            return v.mean(axis=1)
        # quad: split into two triangles (0,1,2) and (0,2,3)
        t1 = v[:, [0, 1, 2]]
        t2 = v[:, [0, 2, 3]]
        a1 = _tri_area(t1)[:, None]
        a2 = _tri_area(t2)[:, None]
        return (a1 * t1.mean(1) + a2 * t2.mean(1)) / (a1 + a2)

    @property
    def areas(self) -> np.ndarray:
        """(P,) patch areas [length^2]."""
        v = self.vertices
        if self.cell_type == "triangle":
            return _tri_area(v)
        return _tri_area(v[:, [0, 1, 2]]) + _tri_area(v[:, [0, 2, 3]])

    def rectangles(self) -> np.ndarray:
        """(P, 4) ``(x0, x1, z0, z1)`` of axis-aligned rectangular patches.

        Raises MeshError if a cell is not an axis-aligned rectangle (the closed-form patch
        integrals of the wall hydrodynamics need them)."""
        v = self.vertices
        x0, x1 = v[:, :, 0].min(1), v[:, :, 0].max(1)
        z0, z1 = v[:, :, 2].min(1), v[:, :, 2].max(1)
        rect_area = (x1 - x0) * (z1 - z0)
        bad = (self.cell_type != "quad") | (np.abs(rect_area - self.areas) > 1e-9 * np.maximum(rect_area, 1e-300))
        if np.any(bad):
            c = int(np.nonzero(np.broadcast_to(bad, (len(v),)))[0][0])
            raise MeshError(
                f"patch {c} is not an axis-aligned rectangle ({self.cell_type}); the wall hydrodynamics "
                "needs axis-aligned rectangular quads (use walls.strip_mesh or a structured mesh)"
            )
        return np.column_stack([x0, x1, z0, z1])

    @property
    def sizes(self) -> np.ndarray:
        """(P,) patch diameter (largest vertex-vertex distance) [length]."""
        v = self.vertices
        d = np.linalg.norm(v[:, :, None, :] - v[:, None, :, :], axis=-1)
        return d.reshape(len(v), -1).max(axis=1)

    def to_meshio(self):
        import meshio

        return meshio.Mesh(self.points, [(self.cell_type, self.cells)])

    def write(self, path) -> None:
        """Write with meshio (format from the file extension, e.g. .vtu, .msh, .xdmf)."""
        self.to_meshio().write(str(path))

    @classmethod
    def read(cls, path, *, y_wall: float, period: float, half_width: float | None = None) -> "PatchMesh":
        """Read a mesh file with meshio and validate it for the wall ``y = y_wall``; with
        ``half_width=None`` the near region's Zc is the largest |z| of the mesh's cells."""
        m = read_meshio(path)
        return cls.from_meshio(m, y_wall=y_wall, period=period, half_width=half_width, source=str(path))

    @classmethod
    def from_meshio(cls, m, *, y_wall, period, half_width, source="mesh") -> "PatchMesh":
        kinds = [c.type for c in m.cells if len(c.data)]
        bad = [k for k in kinds if k not in SUPPORTED_CELLS + ("line", "vertex")]
        if bad:
            raise MeshError(f"{source}: cell type {bad[0]!r} is not supported; use {' or '.join(SUPPORTED_CELLS)}")
        surf = [c for c in m.cells if c.type in SUPPORTED_CELLS and len(c.data)]
        if not surf:
            raise MeshError(f"{source}: no quad or triangle cells found")
        if len({c.type for c in surf}) > 1:
            raise MeshError(f"{source}: mixed quads and triangles; split quads into triangles or use one type")
        cells = np.concatenate([c.data for c in surf]).astype(np.int64)
        pts = np.asarray(m.points, dtype=float)
        if pts.shape[1] == 2:
            raise MeshError(f"{source}: points are 2D; wall meshes need (x, y, z) with y = {y_wall}")
        if half_width is None:
            half_width = float(np.abs(pts[np.unique(cells), 2]).max()) if len(cells) else 1.0
        mesh = cls(pts, cells, surf[0].type, float(y_wall), float(period), float(half_width))
        validate_mesh(mesh, source=source)
        return mesh


def _tri_area(t: np.ndarray) -> np.ndarray:
    return 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)


def read_meshio(path):
    """``meshio.read`` with every failure (including readers that call sys.exit) as a MeshError."""
    import meshio

    p = Path(path)
    if not p.is_file():
        raise MeshError(f"mesh file {str(p)!r} not found")
    try:
        return meshio.read(str(p))
    except (Exception, SystemExit) as exc:  # meshio raises many types, some readers sys.exit
        why = "meshio cannot parse it as a file of its format" if isinstance(exc, SystemExit) else str(exc)
        raise MeshError(f"mesh file {str(p)!r} could not be read: {why}; check the file and its extension") from None


def graded_edges(half_width: float, h_min: float, growth: float) -> np.ndarray:
    """Patch edges in z on ``[-Zc, Zc]``, symmetric about 0: size ``h_min`` at the centre, each
    further patch ``growth`` times larger, the last ones stretched to end exactly at +-Zc.

    Returns (K+1,) increasing edges with edges[0] = -Zc and edges[-1] = +Zc. ``growth = 1``
    gives a uniform mesh (sizes rounded so they divide 2 Zc).
    """
    if not (h_min > 0 and half_width > 0 and growth >= 1):
        raise MeshError(f"graded mesh needs h_min > 0, Zc > 0, growth >= 1; got {h_min}, {half_width}, {growth}")
    if growth == 1.0:
        k = max(1, int(round(2 * half_width / h_min)))
        return np.linspace(-half_width, half_width, k + 1)
    # half-strip [0, Zc]: the centre patch straddles 0 (size h_min)
    e = [h_min / 2]
    size = h_min
    while e[-1] < half_width - 1e-12:
        size *= growth
        e.append(e[-1] + size)
    e = np.array(e)
    # stretch the outer part so the last edge is exactly Zc (keep the centre patch)
    if len(e) > 1:
        e[1:] = h_min / 2 + (e[1:] - h_min / 2) * (half_width - h_min / 2) / (e[-1] - h_min / 2)
    else:
        e[0] = half_width
    return np.concatenate([-e[::-1], e])


def strip_mesh(y_wall: float, period: float, half_width: float, *, z_edges: np.ndarray,
               nx: int | None = None, x_edges: np.ndarray | None = None) -> PatchMesh:
    """Quad mesh of the strip ``0 <= x <= L`` by ``z_edges[0] <= z <= z_edges[-1]`` on the wall
    ``y = y_wall`` with ``nx`` equal patches along x, or explicit ``x_edges`` from 0 to L."""
    if (nx is None) == (x_edges is None):
        raise MeshError("strip_mesh: give exactly one of nx (uniform in x) or x_edges")
    xe = np.linspace(0.0, period, nx + 1) if x_edges is None else np.asarray(x_edges, float)
    ze = np.asarray(z_edges, float)
    X, Z = np.meshgrid(xe, ze, indexing="ij")
    pts = np.column_stack([X.ravel(), np.full(X.size, float(y_wall)), Z.ravel()])
    nz = len(ze)
    cells = []
    for i in range(len(xe) - 1):
        for k in range(nz - 1):
            v0 = i * nz + k
            cells.append([v0, v0 + nz, v0 + nz + 1, v0 + 1])
    mesh = PatchMesh(pts, np.array(cells, dtype=np.int64), "quad", float(y_wall), float(period), float(half_width))
    validate_mesh(mesh, source="generated strip mesh")
    return mesh


def validate_mesh(mesh: PatchMesh, *, source: str = "mesh") -> None:
    """Check that ``mesh`` tiles its wall's near region exactly.

    Raises MeshError naming the first offending cell or point when: indices are out of range or
    repeated within a cell, points are not finite or not on the wall plane, a cell lies outside
    the strip ``0 <= x <= L``, ``|z| <= Zc``, a cell is degenerate (zero area) or not planar/convex
    (quads), the cells overlap or leave gaps (total area differs from ``2 L Zc``, or an interior
    edge is not shared by exactly two cells).
    """
    pts, cells = mesh.points, mesh.cells
    L, Zc, yw = mesh.period, mesh.half_width, mesh.y_wall
    scale = max(L, Zc)
    tol = GEOM_TOL * scale
    if cells.ndim != 2 or cells.shape[1] != (4 if mesh.cell_type == "quad" else 3):
        raise MeshError(f"{source}: cells have shape {cells.shape}; expected (P, 4) quads or (P, 3) triangles")
    if not np.all(np.isfinite(pts)):
        i = int(np.nonzero(~np.isfinite(pts).all(axis=1))[0][0])
        raise MeshError(f"{source}: point {i} is {pts[i].tolist()}; every coordinate must be finite")
    if cells.min() < 0 or cells.max() >= len(pts):
        c = int(np.nonzero((cells < 0).any(1) | (cells >= len(pts)).any(1))[0][0])
        raise MeshError(f"{source}: cell {c} refers to a point index outside 0..{len(pts) - 1}: {cells[c].tolist()}")
    for c in range(len(cells)):
        if len(set(cells[c].tolist())) != cells.shape[1]:
            raise MeshError(f"{source}: cell {c} repeats a vertex: {cells[c].tolist()}")
    used = np.unique(cells)
    off = np.abs(pts[used, 1] - yw) > tol
    if off.any():
        i = int(used[np.nonzero(off)[0][0]])
        raise MeshError(f"{source}: point {i} has y = {pts[i, 1]:.9g}, not on the wall y = {yw:.9g}; "
                        "the mesh must be planar and lie on its wall")
    v = mesh.vertices
    xmin, xmax = v[:, :, 0].min(1), v[:, :, 0].max(1)
    zmin, zmax = v[:, :, 2].min(1), v[:, :, 2].max(1)
    out = (xmin < -tol) | (xmax > L + tol) | (zmin < -Zc - tol) | (zmax > Zc + tol)
    if out.any():
        c = int(np.nonzero(out)[0][0])
        raise MeshError(f"{source}: cell {c} (x in [{xmin[c]:.6g}, {xmax[c]:.6g}], z in [{zmin[c]:.6g}, "
                        f"{zmax[c]:.6g}]) lies outside the near region 0 <= x <= {L:g}, |z| <= {Zc:g}")
    # signed areas in the (z, x) plane: orientation consistency and convexity of quads
    k = cells.shape[1]
    signed = np.zeros((len(cells), k))
    for j in range(k):
        a, b, c_ = v[:, j], v[:, (j + 1) % k], v[:, (j + 2) % k]
        signed[:, j] = (b[:, 0] - a[:, 0]) * (c_[:, 2] - b[:, 2]) - (b[:, 2] - a[:, 2]) * (c_[:, 0] - b[:, 0])
    areas = mesh.areas
    tiny = areas <= tol * scale
    if tiny.any():
        c = int(np.nonzero(tiny)[0][0])
        raise MeshError(f"{source}: cell {c} is degenerate (area {areas[c]:.3g})")
    conv = np.all(signed > 0, axis=1) | np.all(signed < 0, axis=1)
    if not conv.all():
        c = int(np.nonzero(~conv)[0][0])
        raise MeshError(f"{source}: cell {c} is not convex or its vertices are not in order: {v[c].tolist()}")
    total = areas.sum()
    target = 2.0 * L * Zc
    if abs(total - target) > 1e-7 * target:
        what = "overlap" if total > target else "leave gaps"
        raise MeshError(f"{source}: the cells {what}: total area {total:.9g} differs from the near region "
                        f"area 2 L Zc = {target:.9g}")
    # conforming check: every edge not on the strip boundary is shared by exactly two cells
    edges = {}
    for c in range(len(cells)):
        for j in range(k):
            a, b = int(cells[c, j]), int(cells[c, (j + 1) % k])
            key = (min(a, b), max(a, b))
            edges.setdefault(key, []).append(c)
    for (a, b), owners in edges.items():
        pa, pb = pts[a], pts[b]
        on_boundary = (
            (abs(pa[0]) < tol and abs(pb[0]) < tol)
            or (abs(pa[0] - L) < tol and abs(pb[0] - L) < tol)
            or (abs(abs(pa[2]) - Zc) < tol and abs(pa[2] - pb[2]) < tol)
        )
        if len(owners) > 2 or (len(owners) == 1 and not on_boundary):
            raise MeshError(
                f"{source}: edge between points {a} and {b} ({pa.tolist()} - {pb.tolist()}) belongs to "
                f"{len(owners)} cell(s) {owners[:3]}; the mesh has a gap, an overlap or a hanging node there"
            )
