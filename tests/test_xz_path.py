"""The user path of a 3D suspension in the cell periodic in x and z (issue 28 item 3): ``wallsd
run`` with lubrication (pairs and walls) and repulsion, the run file's periods and cell, an exact
resume, ``wallsd report`` (both viscosity routes, N1, N2, the wall-normal stress, the layering),
the VTK walls over one period, the oblique offscreen picture with the periodic images in x and z,
a wall program, a sweep and ``wallsd plan``."""

from __future__ import annotations

import itertools
import json

import h5py
import meshio
import numpy as np
import pytest

from tests.conftest import assert_split_run_resumes_exactly
from wallsd.cli import main
from wallsd.geometry import SlitCell

H, LX, LZ = 6.0, 6.0, 8.0
# sphere 0 crosses x = 0 and z = 0 (a corner: three images), sphere 2 crosses z = Lz
SCENE = f"""
name = "xz3"
[spheres]
positions = [[0.5, 2.0, 0.6], [3.0, 3.2, 3.0], [4.6, 4.4, 7.4]]
[walls]
height = {H}
period = [{LX}, {LZ}]
top_velocity = [1.0, 0.0, 0.0]
patch_size = 2.0
[lubrication]
cutoff = 2.0
[interparticle]
F0 = 1.0
tau = 50.0
[run]
dt = 0.05
steps = 4
output = "xz3.h5"
"""


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("xz")
    (d / "s.toml").write_text(SCENE)
    assert main(["run", str(d / "s.toml"), "-q", "--output", str(d / "xz3.h5")]) == 0
    return d / "xz3.h5"


def test_the_run_file_keeps_both_periods(run_file):
    from wallsd.io.runfile import read_run

    run = read_run(run_file)
    assert run.periods == (LX, LZ) and run.period == LX and run.period_z == LZ
    assert run.cell == SlitCell(H, LX, LZ)
    assert run.scene.walls.cell == run.cell  # the stored scene is the cell itself
    with h5py.File(run_file) as f:
        assert json.loads(f.attrs["scene"])["walls"]["period"] == [LX, LZ]
        x = f["frames/positions"][...]
        ob = {k: f[f"frames/{k}"][...] for k in ("eta_wall", "eta_stresslet", "N1", "N2", "wall_normal_stress")}
    # wrapped into the cell in x and z, every frame
    assert (x[..., 0] >= 0).all() and (x[..., 0] < LX).all() and (x[..., 2] >= 0).all() and (x[..., 2] < LZ).all()
    np.testing.assert_allclose(ob["eta_stresslet"], ob["eta_wall"], rtol=1e-11)
    assert all(np.isfinite(v).all() for v in ob.values())


def test_x_periodic_run_files_still_read_one_period(tmp_path, monkeypatch):
    from wallsd.io.runfile import read_run

    monkeypatch.chdir(tmp_path)
    (tmp_path / "x.toml").write_text(f"""
[spheres]
positions = [[0.5, 2.0, 0.0], [3.0, 3.2, 0.0]]
[walls]
height = {H}
period = {LX}
top_velocity = [1.0, 0.0, 0.0]
patch_size = 2.0
patch_growth = 2.0
half_width = 6.0
[run]
steps = 1
output = "x.h5"
""")
    assert main(["run", "x.toml", "-q"]) == 0
    run = read_run("x.h5")
    assert run.periods == (LX, None) and run.period_z is None and run.cell == SlitCell(H, LX)


def test_resume_is_exact(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert_split_run_resumes_exactly(tmp_path, SCENE.replace("steps = 4", "steps = 6"), "xz3.h5", first_steps=3)


def test_report(run_file, capsys, tmp_path):
    assert main(["report", str(run_file), "--plots", str(tmp_path / "p")]) == 0
    out = capsys.readouterr().out
    for name in ("eta_wall", "eta_stresslet", "N1", "N2", "wall_normal_stress", "slip_bottom", "slip_top"):
        assert f"\n{name} " in out, name
    phi = 3 * 4.0 / 3.0 * np.pi / (LX * H * LZ)
    assert f"per Lx Lz = {LX * LZ:g}): mean {phi:.4g}" in out
    assert "layers near the bottom wall (nearest first): y = " in out and "layers near the top wall" in out
    assert (tmp_path / "p" / "xz3_concentration_profile.png").is_file()


def test_vtk_walls_cover_the_cell(run_file, tmp_path):
    from wallsd.io.vtk import read_pvd

    assert main(["vtk", str(run_file), "--out", str(tmp_path), "-q"]) == 0
    entries = read_pvd(tmp_path / "xz3.pvd")
    for label in ("bottom", "top"):
        m = meshio.read(tmp_path / f"xz3_wall_{label}.vtu")
        p = m.points
        # 3 x 4 patches of edge 2 over one period, moved into the cell the spheres are in
        np.testing.assert_allclose(p.min(axis=0), [0.0, 0.0 if label == "bottom" else H, 0.0], atol=1e-12)
        np.testing.assert_allclose(p.max(axis=0), [LX, 0.0 if label == "bottom" else H, LZ], atol=1e-12)
        cells = m.cells[0].data
        assert len(cells) == 12 and m.cell_data["patch_area"][0].sum() == pytest.approx(LX * LZ, rel=1e-12)
        centres = p[cells].mean(axis=1)
        assert ((centres[:, 2] > 0) & (centres[:, 2] < LZ)).all()
        assert len(np.unique(np.round(centres, 9), axis=0)) == 12  # every patch once: they tile the period
    spheres = meshio.read(entries[0]["file"])
    assert spheres.points.shape == (3, 3)


def test_wall_patches_move_by_whole_periods():
    """`in_cell_z` with an odd count of patches along z: the middle patch stays, the others move
    by +Lz or not at all, and the moved mesh tiles one period."""
    from wallsd.io.vtk import in_cell_z
    from wallsd.walls.xzslit import uniform_walls

    w = uniform_walls(SlitCell(4.0, 3.0, 5.0), 1.0)  # 3 x 5 patches per wall
    m = w.bottom
    pts, cells = in_cell_z(m.points, m.cells, 5.0)
    before, after = m.points[m.cells].mean(axis=1), pts[cells].mean(axis=1)
    shift = after - before
    assert np.allclose(shift[:, :2], 0.0) and set(np.round(shift[:, 2], 12)) == {0.0, 5.0}
    assert ((after[:, 2] >= 0) & (after[:, 2] < 5.0)).all()
    assert pts[:, 2].min() == pytest.approx(-0.5) and pts[:, 2].max() == pytest.approx(4.5)


def explicit_images(pos, r, Lx, Lz):
    """Every sphere and periodic image (shifts -1, 0, 1 periods in x and z, independent of the
    code) whose extent overlaps the cell along both x and z: {(sphere, shift x, shift z)}."""
    out = set()
    for i, (p, a) in enumerate(zip(pos, r)):
        x, z = np.mod(p[0], Lx), np.mod(p[2], Lz)
        for sx, sz in itertools.product((-1, 0, 1), repeat=2):
            cx, cz = x + sx * Lx, z + sz * Lz
            if cx - a < Lx and cx + a > 0 and cz - a < Lz and cz + a > 0:
                out.add((i, sx, sz))
    return out


def test_periodic_images_in_x_and_z():
    from wallsd.render import periodic_images

    rng = np.random.default_rng(2)
    pos = np.column_stack([rng.uniform(-2, 9, 30), rng.uniform(1, 5, 30), rng.uniform(-3, 10, 30)])
    r = rng.uniform(0.3, 1.2, 30)
    p, src = periodic_images(pos, r, (7.0, 6.5))
    want = explicit_images(pos, r, 7.0, 6.5)
    got = {(int(s), int(round((q[0] - np.mod(pos[s, 0], 7.0)) / 7.0)), int(round((q[2] - np.mod(pos[s, 2], 6.5)) / 6.5)))
           for q, s in zip(p, src)}
    assert got == want and len(p) == len(want) > 30
    np.testing.assert_array_equal(src[:30], np.arange(30))
    np.testing.assert_allclose(p[:, 1], pos[src, 1])
    # a period of None along z: the x images only, as the x-periodic cell has them
    p1, s1 = periodic_images(pos, r, (7.0, None))
    p0, s0 = periodic_images(pos, r, 7.0)
    np.testing.assert_array_equal(p1, p0)
    np.testing.assert_array_equal(s1, s0)


@pytest.fixture(scope="module")
def offscreen():
    from wallsd.render import offscreen_problem

    why = offscreen_problem()
    if why is not None:
        pytest.skip(f"offscreen rendering unavailable here: {why}")


def test_oblique_picture(run_file, tmp_path, offscreen):
    from PIL import Image

    from wallsd.io.runfile import read_run
    from wallsd.render import SPHERE_COLOR, render_frames
    from wallsd.render.frames import _drawn_frames

    (png,) = render_frames(run_file, tmp_path, frames=[-1], size=(320, 240), color_by="none", show_time=False)
    img = np.asarray(Image.open(png).convert("RGB")).astype(float)
    assert img.shape == (240, 320, 3) and img.var() > 0
    chroma = img / np.maximum(np.linalg.norm(img, axis=-1), 1e-9)[..., None]

    def share(rgb, tol):
        c = np.asarray(rgb, float) / np.linalg.norm(rgb)
        return float((np.linalg.norm(chroma - c, axis=-1) < tol).mean())

    assert share(SPHERE_COLOR, 0.05) > 0.01  # the spheres
    # the plates: lit translucent grey-blue over the white background (blue above red; the
    # spheres are orange, the arrows and edges grey)
    rgb = img.astype(int)
    assert (((rgb[..., 2] - rgb[..., 0]) >= 5) & (rgb.sum(axis=-1) < 3 * 245)).mean() > 0.1
    # cluster pictures: labels of the xz cell (spheres 0 and 2 are 1.3 a apart, surface to surface,
    # through the x and z boundaries, sphere 1 1.7 a from sphere 0: two clusters at the gap 1.5)
    from wallsd.analysis.observables import clusters
    from wallsd.render.frames import _PALETTE

    run = read_run(run_file)
    lab = clusters(run.positions[-1], run.radii, None, 1.5, cell=run.cell)
    assert lab[0] == lab[2] != lab[1]
    (cpng,) = render_frames(run_file, tmp_path / "c", frames=[-1], size=(320, 240), color_by="cluster",
                            clusters=lab, arrows=False, show_time=False)
    img = np.asarray(Image.open(cpng).convert("RGB")).astype(float)
    chroma = img / np.maximum(np.linalg.norm(img, axis=-1), 1e-9)[..., None]
    assert share(_PALETTE[lab[0] % 10], 0.05) > 0.005 and share(_PALETTE[lab[1] % 10], 0.05) > 0.005
    # every sphere and every image that crosses a face of the cell is drawn (then clipped)
    for t, p in _drawn_frames(run, [0, run.n_frames - 1], None, size=(160, 120), color_by="none", arrows=True,
                              arrow_scale=None, background="white", show_time=False, resolution=8):
        drawn = [m for m in p.meshes if "id" in m.point_data and "speed" in m.point_data]
        assert len(drawn) == 1
        n_drawn = len(np.unique(drawn[0].point_data["id"]))
        want = explicit_images(run.positions[t], run.radii, LX, LZ)
        assert n_drawn == len(want) and n_drawn >= 3 + 3 + 1, t  # the corner sphere's three images, sphere 2's one


def test_side_view_unchanged_for_the_x_periodic_cell():
    """The x-periodic cell keeps its camera along -z (the oblique view is the xz cell's only)."""
    from types import SimpleNamespace

    from wallsd.render.views import ObliqueView, SideView, view_for

    class Run(SimpleNamespace):
        pass

    side = Run(height=4.0, period=6.0, period_z=None, periods=(6.0, None), radii=np.ones(2),
               positions=np.zeros((1, 2, 3)), velocities=np.zeros((1, 2, 3)))
    xz = Run(height=4.0, period=6.0, period_z=5.0, periods=(6.0, 5.0), radii=np.ones(2))
    v = view_for(side, [0], 0.0)
    assert isinstance(v, SideView) and np.array_equal(v.toward, [0.0, 0.0, 1.0])
    o = view_for(xz, [0], 0.0)
    assert isinstance(o, ObliqueView)
    # its camera looks from +z and above, y up in the picture, an orthonormal frame
    B = np.array([o.right, o.up, o.toward])
    np.testing.assert_allclose(B @ B.T, np.eye(3), atol=1e-14)
    assert o.toward[2] > 0 and o.toward[1] > 0 and o.up[1] > 0 and o.right[1] == 0.0
    # the whole cell in the picture
    corners = np.array(list(itertools.product((0.0, 6.0), (0.0, 4.0), (0.0, 5.0))))
    col, row = o.to_pixel(200, 150, corners, colorbar=False, label=False)
    assert (col > 0).all() and (col < 200).all() and (row > 0).all() and (row < 150).all()


def test_a_wall_program_in_the_xz_cell(tmp_path, monkeypatch):
    """The run file's /program summary of an xz run (it crashed on the period list before)."""
    monkeypatch.chdir(tmp_path)
    body = SCENE[:SCENE.index("[lubrication]")].replace("top_velocity = [1.0, 0.0, 0.0]\n", "")
    (tmp_path / "p.toml").write_text(body + "[walls.program]\nkind = \"oscillatory_strain\"\namplitude = 0.01\n"
                                     "period = 0.4\nsteps_per_cycle = 8\n[run]\ndt = 0.05\nduration = 0.8\n"
                                     "output_every = 4\noutput = \"xz3.h5\"\n")
    assert main(["run", "p.toml", "-q"]) == 0
    with h5py.File("xz3.h5") as f:
        assert f["program"]["stroboscopic_msd"].shape == (2,) and np.isfinite(f["program"]["strain"][...]).all()
    assert main(["report", "xz3.h5"]) == 0


def test_sweep_over_the_z_period(tmp_path):
    from wallsd.sweep import load_sweep, run_sweep

    (tmp_path / "scene.toml").write_text(SCENE.replace("steps = 4", "steps = 2"))
    (tmp_path / "sweep.toml").write_text('base = "scene.toml"\n[grid]\n"walls.period" = [[6.0, 8.0], [6.0, 7.0]]\n')
    sw = load_sweep(tmp_path / "sweep.toml")
    res = run_sweep(sw.replace(processes=0))
    assert res.ok and [r["steps"] for r in res.members] == [2, 2]
    from wallsd.io.runfile import read_run

    periods = [read_run(sw.output_dir / r["file"]).periods for r in res.members]
    assert periods == [(6.0, 8.0), (6.0, 7.0)]
    assert all(r["stats"]["eta_wall"] is not None for r in res.members)


def test_plan_prints_patches_memory_and_time(tmp_path, capsys):
    """The estimates themselves are checked against measured steps by benchmarks/plan_estimate.py
    (``--only xz10,xz30``): estimate / measured 1.03 and 1.23 per step (refitted 2026-12-25; one far-field
    build of 3 to 30 spheres, 32 to 800 patches, measured 0.47 to 1.04 times the earlier estimate)."""
    (tmp_path / "s.toml").write_text(SCENE)
    assert main(["plan", str(tmp_path / "s.toml")]) == 0
    out = capsys.readouterr().out
    assert "24 patches over one period 6 x 8" in out and "(3 x 4 patches per wall)" in out
    assert "counted over the period's area Lx Lz = 48" in out
    assert "estimated memory:" in out and "estimated time on one core:" in out
    assert "lubrication" in out and "interparticle" in out
