"""Wall patch meshes: generation, meshio round trip, and MeshError for malformed meshes."""

import meshio
import numpy as np
import pytest

from wallsd.errors import MeshError
from wallsd.walls.mesh import PatchMesh, graded_edges, strip_mesh, validate_mesh

L, ZC = 20.0, 8.0


def test_graded_edges_symmetric_growing_and_exact_ends():
    e = graded_edges(ZC, 0.5, 1.3)
    assert e[0] == -ZC and e[-1] == ZC
    assert np.allclose(e, -e[::-1])
    h = np.diff(e)
    mid = len(h) // 2
    assert h[mid] == pytest.approx(0.5)
    assert np.all(np.diff(h[mid:]) > 0)  # grows away from the centre
    u = graded_edges(ZC, 1.0, 1.0)
    assert np.allclose(np.diff(u), 1.0)


@pytest.mark.parametrize("growth", [1.0, 1.25])
def test_strip_mesh_tiles_the_near_region(growth):
    m = strip_mesh(3.0, L, ZC, nx=10, z_edges=graded_edges(ZC, 0.8, growth))
    assert m.areas.sum() == pytest.approx(2 * L * ZC, rel=1e-12)
    assert np.allclose(m.centroids[:, 1], 3.0)
    assert (m.centroids[:, 0] > 0).all() and (m.centroids[:, 0] < L).all()


@pytest.mark.parametrize("ext", [".vtu", ".vtk", ".msh"])
def test_meshio_roundtrip(tmp_path, ext):
    m = strip_mesh(0.0, L, ZC, nx=8, z_edges=graded_edges(ZC, 1.0, 1.2))
    p = tmp_path / f"wall{ext}"
    m.write(p)
    m2 = PatchMesh.read(p, y_wall=0.0, period=L, half_width=ZC)
    assert np.allclose(m2.centroids, m.centroids) and np.allclose(m2.areas, m.areas)


def base():
    return strip_mesh(0.0, L, ZC, nx=4, z_edges=graded_edges(ZC, 2.0, 1.0))


def broken(**kw):
    m = base()
    pts = kw.get("points", m.points.copy())
    cells = kw.get("cells", m.cells.copy())
    return PatchMesh(pts, cells, kw.get("cell_type", "quad"), 0.0, L, ZC)


def test_not_on_wall_plane():
    m = base()
    pts = m.points.copy()
    pts[5, 1] = 0.01
    with pytest.raises(MeshError, match="point 5 has y = 0.01, not on the wall"):
        validate_mesh(broken(points=pts))


def test_outside_strip():
    pts = base().points.copy()
    pts[pts[:, 2] == ZC, 2] = ZC + 1
    with pytest.raises(MeshError, match="outside the near region"):
        validate_mesh(broken(points=pts))


def test_gap_and_overlap_detected():
    m = base()
    with pytest.raises(MeshError, match="leave gaps"):
        validate_mesh(broken(cells=m.cells[1:]))
    with pytest.raises(MeshError, match="overlap"):
        validate_mesh(broken(cells=np.vstack([m.cells, m.cells[:1]])))


def test_nonconvex_and_degenerate_and_bad_index():
    m = base()
    c = m.cells.copy()
    c[0] = c[0][[0, 2, 1, 3]]  # bow-tie
    with pytest.raises(MeshError, match="not convex"):
        validate_mesh(broken(cells=c))
    c = m.cells.copy()
    c[0, 1] = 10**6
    with pytest.raises(MeshError, match="outside 0.."):
        validate_mesh(broken(cells=c))
    c = m.cells.copy()
    c[0, 1] = c[0, 0]
    with pytest.raises(MeshError, match="repeats a vertex"):
        validate_mesh(broken(cells=c))
    pts = m.points.copy()
    pts[0, 0] = np.nan
    with pytest.raises(MeshError, match="finite"):
        validate_mesh(broken(points=pts))


def test_hanging_node_detected():
    """Split one quad into two without splitting its neighbour: areas add up but an edge is
    not shared (a hanging node)."""
    m = base()
    pts = m.points.copy()
    c0 = m.cells[0]
    v = pts[c0]
    mid_a = (v[0] + v[1]) / 2
    mid_b = (v[2] + v[3]) / 2
    pts = np.vstack([pts, mid_a, mid_b])
    ia, ib = len(pts) - 2, len(pts) - 1
    new = [[c0[0], ia, ib, c0[3]], [ia, c0[1], c0[2], ib]]
    cells = np.vstack([new, m.cells[1:]])
    with pytest.raises(MeshError, match="hanging node"):
        validate_mesh(broken(points=pts, cells=cells))


def test_unsupported_cell_type_and_unreadable(tmp_path):
    pts = np.array([[0.0, 0, 0], [1, 0, 0], [0, 0, 1], [0, 1, 0]])
    mm = meshio.Mesh(pts, [("tetra", [[0, 1, 2, 3]])])
    with pytest.raises(MeshError, match="'tetra' is not supported"):
        PatchMesh.from_meshio(mm, y_wall=0, period=L, half_width=ZC)
    p = tmp_path / "junk.vtu"
    p.write_text("not a mesh")
    with pytest.raises(MeshError, match="could not be read"):
        PatchMesh.read(p, y_wall=0, period=L, half_width=ZC)
    with pytest.raises(MeshError, match="not found"):
        PatchMesh.read(tmp_path / "none.vtu", y_wall=0, period=L, half_width=ZC)
