"""Sphere forces and wall patch forces in the run file, and the wall traction in the VTK files."""

import meshio
import numpy as np

import wallsd
from wallsd.io.vtk import read_pvd, write_vtk
from wallsd.analysis.rheology import wall_forces_direct


def test_patch_forces_in_frames_and_tractions_in_vtk(tmp_path):
    from wallsd.io.hdf5 import H5Writer

    sc = wallsd.Scene.from_dict({
        "spheres": {"positions": [[3.0, 2.5, 0.0], [6.0, 5.0, 0.0]], "radius": 1.0, "forces": [[0.2, -0.5, 0.0], [0, 0, 0]]},
        "walls": {"height": 8.0, "period": 10.0, "top_velocity": [1.0, 0.0, 0.0], "patch_size": 1.5, "patch_growth": 1.6},
        "run": {"steps": 2, "dt": 0.1, "wall_tractions": True},
    })
    h5 = tmp_path / "r.h5"
    model = wallsd.Model(sc)
    sim = wallsd.Simulation(model, writers=[H5Writer(h5, model)])
    sim.run()
    run = wallsd.read_run(h5)
    assert run.forces.shape == (3, 2, 3) and np.allclose(run.forces[:, 0], [0.2, -0.5, 0.0])
    assert run.wall_patch_forces.shape[0] == 3
    # frame 0: the patch forces sum to the direct wall forces of the same configuration
    sol0 = wallsd.solve(sc)
    direct = wall_forces_direct(sc, sol0)
    nb = len(run.wall_patch_forces[0]) // 2
    assert np.allclose(run.wall_patch_forces[0, :nb].sum(axis=0), direct[0], atol=1e-10)
    pvd = write_vtk(h5, tmp_path / "vtk")
    tops = [e for e in read_pvd(pvd) if e["part"] == 2]
    m = meshio.read(tops[0]["file"])
    trac, area = m.cell_data["traction"][0], m.cell_data["patch_area"][0]
    # integrated over the top wall: the Couette force mu dU/H x area plus the excess
    total = (trac * area[:, None]).sum(axis=0)
    couette = np.array([1.0 / 8.0, 0, 0]) * area.sum()
    assert np.allclose(total, couette + direct[1], atol=1e-9)
