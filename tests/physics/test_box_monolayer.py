"""The unbounded monolayer in the plane of shear (issue 29; Brady & Bossis, J. Fluid Mech. 155, 1985):
``[box] monolayer = true`` solves the layer periodic in x and y as the box with a long Lz, and
counts its stress per slab 2a.

References used here (independent of the code under test):
- a lone force- and torque-free sphere in a linear flow has the stresslet S = (20/3) pi mu a^3 E
  (Batchelor 1970), so per slab 2a of a layer of area fraction phi_A the dilute viscosity is
  eta_r = 1 + (5/3) phi_A (the walls' monolayer convention, design note "Couette-cell identities");
- the mirror z -> 2 z0 - z maps the layer and its images onto themselves: no z motion, no
  rotation about x or y;
- the images of the layer across z couple only through its in-plane fluctuations, which decay
  like exp(-2 pi Lz / L): the non-uniform velocities and the stress of the far field converge
  geometrically in Lz;
- g(r): pair counts by brute force over the 3 x 3 images of the sheared lattice.
"""

import itertools
import math

import numpy as np
import pytest

import wallsd
from wallsd.analysis.pairs import plane_pair_correlation
from wallsd.analysis.rheology import box_observables
from wallsd.errors import SceneError
from wallsd.experiments.suspensions import box_monolayer_scene, random_box_monolayer
from wallsd.geometry import PeriodicBox
from wallsd.scene import Scene


def layer_scene(pos, radii, L, Lz, monolayer=True, lubrication=True):
    p = np.array(pos, float)
    p[:, 2] = 0.5 * Lz
    d = {"spheres": {"positions": p.tolist(), "radii": list(radii)},
         "box": {"lengths": [L, L, Lz], "shear_rate": 1.0, "monolayer": monolayer}}
    if lubrication:
        d["lubrication"] = {"cutoff": 2.0}
    return Scene.from_dict(d)


@pytest.fixture(scope="module")
def layer():
    return random_box_monolayer(0.4, (8.0, 8.0), n=8, seed=4)


def test_dilute_layer_is_five_thirds_phi_a():
    L = 30.0
    sc = layer_scene([[3.0, 4.0, 0.0]], [1.0], L, 2 * L, lubrication=False)
    m = wallsd.Model(sc)
    s = m.solve()
    phi_a = math.pi / L**2
    eta = box_observables(m, s)["eta_stresslet"]
    # the lattice corrections are O(phi_A^(3/2)) ~ 1e-4 relative here
    assert (eta - 1.0) / (5.0 / 3.0 * phi_a) == pytest.approx(1.0, abs=2e-3)
    # the same solve counted per box volume (monolayer off) differs by Lz / 2a exactly
    m3 = wallsd.Model(layer_scene([[3.0, 4.0, 0.0]], [1.0], L, 2 * L, monolayer=False, lubrication=False))
    eta3 = box_observables(m3, m3.solve())["eta_stresslet"]
    assert (eta - 1.0) / (eta3 - 1.0) == pytest.approx(2 * L / 2.0, rel=1e-12)


def test_mirror_symmetry_no_motion_out_of_the_plane(layer):
    pos, radii, (L, _, Lz) = layer
    s = wallsd.Model(layer_scene(pos, radii, L, Lz)).solve()
    scale = np.abs(s.velocities).max()
    assert np.abs(s.velocities[:, 2]).max() < 1e-12 * scale
    assert np.abs(s.angular_velocities[:, :2]).max() < 1e-12 * scale
    assert np.abs(s.stresslets[:, [0, 1], 2]).max() < 1e-12 * np.abs(s.stresslets).max()


@pytest.mark.parametrize("lubrication", [False, True])
def test_images_across_z_decouple(layer, lubrication):
    pos, radii, (L, _, _) = layer
    sols = {}
    for f in (2.0, 3.0, 4.0, 7.0):
        m = wallsd.Model(layer_scene(pos, radii, L, f * L, lubrication=lubrication))
        s = m.solve()
        sols[f] = (s.velocities, box_observables(m, s)["eta_stresslet"])
    U7, e7 = sols[7.0]

    def rest(f):  # the velocities beyond a uniform translation (the box's frame)
        d = sols[f][0] - U7
        return np.abs(d - d.mean(axis=0)).max()

    if not lubrication:  # the far field alone: geometric, exp(-2 pi Lz / L) per unit of Lz / L
        assert rest(2.0) < 1e-5 and rest(3.0) < 1e-2 * rest(2.0) and rest(4.0) < 1e-2 * rest(3.0)
        assert abs(sols[3.0][1] - e7) < 1e-8 and abs(sols[4.0][1] - e7) < 1e-11
    else:  # with pair lubrication a slower tail remains, 1e-6 of the velocities (measured, not explained)
        assert rest(2.0) < 3e-5 and rest(3.0) < 5e-6
        assert abs(sols[2.0][1] - e7) < 2e-6 and abs(sols[3.0][1] - e7) < 5e-7


def test_random_layer_fraction_plane_and_gaps(layer):
    pos, radii, (L, Ly, Lz) = layer
    assert L == Ly and Lz == pytest.approx(3 * L, rel=1e-14)
    assert math.pi * np.sum(radii**2) / L**2 == pytest.approx(0.4, rel=1e-13)
    assert np.all(pos[:, 2] == 0.0)  # z = 0: the mirror reduction applies
    assert (pos[:, :2] >= 0).all() and (pos[:, :2] < L).all()
    shifts = np.array(list(itertools.product((-1, 0, 1), repeat=2)), float) * L
    d = pos[None, :, None, :2] - pos[:, None, None, :2] + shifts[None, None]
    r = np.linalg.norm(d, axis=-1).min(axis=-1)
    iu = np.triu_indices(len(pos), 1)
    assert (r[iu] - 2.0).min() >= 1e-2


def test_scene_builder_and_run_file_round_trip():
    sc = box_monolayer_scene(0.3, (10.0, 10.0), seed=1, repulsion=(0.02, 227.0))
    assert sc.box.monolayer and sc.lubrication is not None and sc.interparticle.tau == 227.0
    assert Scene.from_dict(sc.to_dict()).box == sc.box


@pytest.mark.parametrize("box, message", [
    ({"lengths": [10, 10, 15], "monolayer": True}, "expected Lz >= 2 max"),
    ({"lengths": [10, 10, 30], "monolayer": 1}, "expected true or false"),
])
def test_bad_monolayer_boxes(box, message):
    with pytest.raises(SceneError, match=message):
        Scene.from_dict({"spheres": {"positions": [[1.0, 1.0, 5.0]]}, "box": box})


def test_layer_off_one_plane_is_refused():
    with pytest.raises(SceneError, match="one plane z = z0"):
        Scene.from_dict({"spheres": {"positions": [[1.0, 1.0, 5.0], [5.0, 5.0, 5.5]]},
                         "box": {"lengths": [10, 10, 30], "monolayer": True}})


def test_plane_pair_correlation_counts_and_uniform_reference():
    rng = np.random.default_rng(0)
    L, T, n = 10.0, 40, 30
    pos = np.zeros((T, n, 3))
    pos[..., :2] = rng.uniform(0, L, (T, n, 2))
    cells = [PeriodicBox((L, L, 30.0), strain=0.37 * k) for k in range(T)]
    pc = plane_pair_correlation(pos, cells, 5.0, 10)
    # brute force: the nearest of the 3 x 3 images of the sheared lattice
    want = np.zeros(10, int)
    for frame, cell in zip(pos, cells):
        A = cell.lattice
        for i, j in zip(*np.triu_indices(n, 1)):
            d = frame[j] - frame[i]
            r = min(np.linalg.norm(d + a * A[0] + b * A[1] + c * A[2]) for a in (-1, 0, 1) for b in (-1, 0, 1)
                    for c in (0,))
            if r < 5.0:
                want[int(r / 0.5)] += 1
    assert np.array_equal(pc.pairs, want)
    # uniform points: g = 1 within the counting noise (each bin holds > 300 pairs)
    assert np.all(np.abs(pc.g - 1.0) < 5.0 / np.sqrt(pc.expected))
    with pytest.raises(SceneError, match="beyond min"):
        plane_pair_correlation(pos, cells, 5.5, 10)


def test_a_monolayer_run_stays_in_its_plane_and_records_the_slab_viscosity(tmp_path):
    """A short run (Heun, across the Lees-Edwards offset wrap at strain 0.5): the centres keep
    their z exactly (the mirror symmetry), and the run file's eta_stresslet is the slab count of a
    fresh solve of the recorded frame."""
    from wallsd.dynamics.simulation import Simulation
    from wallsd.io.hdf5 import H5Writer
    from wallsd.io.runfile import read_run
    from wallsd.model.model import Driving

    pos, radii, L = random_box_monolayer(0.35, (7.0, 7.0), n=4, seed=3, lz_factor=2.0)
    d = {"spheres": {"positions": pos.tolist(), "radii": radii.tolist()},
         "box": {"lengths": list(L), "shear_rate": 1.0, "monolayer": True}, "lubrication": {"cutoff": 2.0},
         "run": {"dt": 0.1, "duration": 0.7, "integrator": "rk2", "output_every": 1}}
    sc = Scene.from_dict(d)
    model = wallsd.Model(sc)
    sim = Simulation(model, writers=[H5Writer(tmp_path / "m.h5", model)])
    state = sim.run()
    assert state.time == pytest.approx(0.7) and np.all(state.positions[:, 2] == pos[0, 2])
    r = read_run(tmp_path / "m.h5")
    k = r.n_frames - 1
    m = wallsd.Model(sc)
    s = m.solve(np.asarray(r.positions)[k], Driving(strain=float(r.strains[k])))
    assert np.asarray(r.observables["eta_stresslet"])[k] == pytest.approx(box_observables(m, s)["eta_stresslet"],
                                                                            rel=1e-10)


def test_the_mirror_reduction_of_a_layer_at_z_0_is_the_full_solve(layer):
    """A layer at z = 0 takes the monolayer reduction ([numerics] symmetry = "auto": U_x, U_y,
    Omega_z and the in-plane stresslet only); the same layer at z = Lz / 2 the full 11 unknowns per
    sphere. The box lattice is mirror symmetric about either plane, so the two are one solve."""
    pos, radii, (L, _, Lz) = layer
    full = wallsd.Model(layer_scene(pos, radii, L, Lz))
    p = np.array(pos)
    p[:, 2] = 0.0
    red = wallsd.Model(Scene.from_dict({"spheres": {"positions": p.tolist(), "radii": list(radii)},
                                        "box": {"lengths": [L, L, Lz], "shear_rate": 1.0, "monolayer": True},
                                        "lubrication": {"cutoff": 2.0}}))
    assert red.dofs.symmetry == "monolayer" and full.dofs.symmetry == "none"
    a, b = full.solve(), red.solve()
    assert np.abs(a.velocities - b.velocities).max() < 1e-12 * np.abs(a.velocities).max()
    assert np.abs(a.stresslets - b.stresslets).max() < 1e-12 * np.abs(a.stresslets).max()
