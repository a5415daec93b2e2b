"""The model of a [box] scene (issue 29): the Ewald far field through the scene/model path, the
stresslets of a strained simple cubic array, lubrication with a sphere's own images, and the
resistance's symmetry and positive definiteness."""

import numpy as np
import pytest

import wallsd
from wallsd.dynamics.simulation import Simulation
from wallsd.errors import SceneError
from wallsd.model.model import Model
from wallsd.scene import Scene

#: Hasimoto (J. Fluid Mech. 5, 1959) at the far-field (FTS) level of the Ewald record
#: (ARCHITECTURE.md): 6 pi a M_UF = 1 - 2.8372975 a/L + (4 pi/3)(a/L)^3 for the simple cubic array.
HASIMOTO_FAR = 2.8372975
EXY = [[0.0, 0.5, 0.0], [0.5, 0.0, 0.0], [0.0, 0.0, 0.0]]
EXX = [[0.5, 0.0, 0.0], [0.0, -0.5, 0.0], [0.0, 0.0, 0.0]]


def cubic(L, n=1, **tables):
    """The simple cubic array of spacing L, n^3 spheres in a box of n L."""
    pos = (np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), -1).reshape(-1, 3) * L + 0.3).tolist()
    return Scene.from_dict({"spheres": {"positions": pos}, "box": {"lengths": [n * L] * 3}, **tables})


@pytest.mark.parametrize("level", ["FTS", "FT"])
def test_one_sphere_under_a_force_gives_hasimoto(level):
    L = 20.0
    sc = Scene.from_dict({"spheres": {"positions": [[1.0, 2.0, 3.0]], "forces": [[0.0, 0.0, -6 * np.pi]]},
                          "box": {"lengths": [L, L, L]}, "numerics": {"level": level}})
    sol = wallsd.solve(sc)
    assert sol.velocities[0, 2] == pytest.approx(-(1 - HASIMOTO_FAR / L + 4 * np.pi / 3 / L**3), abs=3e-9)  # the constant has 8 digits
    assert np.abs(sol.velocities[0, :2]).max() < 1e-12 and "Ewald" in sol.plan.terms[0]


def test_strained_simple_cubic_array_stresslets_and_the_viscosity_coefficients():
    """A force- and torque-free simple cubic array in a pure strain stays at rest (symmetry) and its
    stresslet gives the particle stress n S = 2 (eta - 1) E; cubic symmetry leaves two
    coefficients (the off-diagonal E_xy and the diagonal E_xx - E_yy), both Einstein's 5/2 phi
    as phi -> 0 with different O(phi) terms (measured: (eta - 1)/(5/2 phi) = 1 - 0.85 phi and
    1 + 3.78 phi, converged in phi), and the
    same stresslet under the box's simple shear (the spheres rotate with the vorticity)."""
    out = {}
    for L in (40.0, 20.0):
        phi = 4 * np.pi / 3 / L**3
        for name, E in (("xy", EXY), ("xx", EXX)):
            sol = wallsd.solve(cubic(L, flow={"strain": E}))
            assert np.abs(sol.velocities - sol.positions @ np.asarray(E).T).max() < 1e-12
            assert np.abs(sol.angular_velocities).max() < 1e-12
            S = sol.stresslets[0] / L**3
            assert np.allclose(S, S[0, 1 if name == "xy" else 0] / 0.5 * np.asarray(E), atol=1e-12)
            eta1 = (S[0, 1] if name == "xy" else S[0, 0]) / (2 * 0.5)  # eta - 1 = n S / (2 E)
            out[L, name] = (eta1 / (2.5 * phi) - 1) / phi              # the O(phi) coefficient
    # measured: -0.854 (L = 40), -0.843 (L = 20) for E_xy; 3.782, 3.772 for E_xx - E_yy
    assert out[40.0, "xy"] == pytest.approx(out[20.0, "xy"], abs=0.02) and -1.0 < out[40.0, "xy"] < -0.7
    assert out[40.0, "xx"] == pytest.approx(out[20.0, "xx"], abs=0.02) and 3.6 < out[40.0, "xx"] < 3.9
    shear = wallsd.solve(cubic(4.0, box={"lengths": [4.0] * 3, "shear_rate": 1.0}))
    strain = wallsd.solve(cubic(4.0, flow={"strain": EXY}))
    assert np.allclose(shear.stresslets, strain.stresslets, atol=1e-12)
    assert np.allclose(shear.angular_velocities, [[0.0, 0.0, -0.5]], atol=1e-12)


def test_near_close_packing_the_array_viscosity_takes_the_lubrication_asymptotes():
    """The review's Figure 4 (Nunan & Keller, J. Fluid Mech. 142, 1984: the viscosity of a cubic
    array near close packing takes the asymptotic form of the lubrication between nearest
    neighbours). Independent reference: the leading two-sphere lubrication terms (Jeffrey & Onishi,
    J. Fluid Mech. 139, 1984: X^A_11 = 1/(4 xi), Y^A_11 = (1/6) log(1/xi) for equal spheres at the
    scaled gap xi = h/a) summed over the 6 nearest neighbours of the simple cubic array of spacing
    L = 2a + h with the stresslet as the pair virial: the diagonal strain E_xx = -E_yy squeezes the
    neighbours along x and y, eta - 1 -> 3 pi a^2 / (4 L h); the off-diagonal strain E_xy slides them
    without rotation, eta - 1 = (pi a / (2 L)) log(a/h) + O(1)."""
    eta = {}
    for h in (1e-3, 1e-4):
        L = 2.0 + h
        for name, E in (("xy", EXY), ("xx", EXX)):
            sol = wallsd.solve(cubic(L, flow={"strain": E}, lubrication={"cutoff": 2.0}))
            S = sol.stresslets[0] / L**3
            eta[h, name] = (S[0, 1] if name == "xy" else S[0, 0]) / (2 * 0.5)
    for h, tol in ((1e-3, 1e-2), (1e-4, 2e-3)):  # the correction is O(h log h): measured 7.0e-3, 9.1e-4
        assert eta[h, "xx"] / (3 * np.pi / (4 * (2.0 + h) * h)) == pytest.approx(1.0, abs=tol)
    slope = (eta[1e-4, "xy"] - eta[1e-3, "xy"]) / np.log(10.0)
    assert slope == pytest.approx(np.pi / (2 * 2.0), rel=1e-2)  # measured 0.786 against 0.785


def test_lubrication_with_a_spheres_own_images_equals_the_supercell():
    """A dense simple cubic array (phi = 0.45): one sphere with lubrication from its 13 pairs of
    images equals the 2 x 2 x 2 supercell, where the same pairs are between distinct spheres (and
    their images): the stresslet in strain and the sedimentation velocity."""
    L = 2.1
    lub = {"lubrication": {"cutoff": 2.0}}
    one = wallsd.solve(cubic(L, flow={"strain": EXY}, **lub))
    eight = wallsd.solve(cubic(L, 2, flow={"strain": EXY}, **lub))
    assert np.allclose(eight.stresslets, one.stresslets[0], rtol=1e-9, atol=1e-9)
    assert one.stresslets[0][0, 1] > 1.3 * wallsd.solve(cubic(L, flow={"strain": EXY})).stresslets[0][0, 1]
    f = {"forces": [[0.0, -1.0, 0.0]]}
    s1 = Scene.from_dict({"spheres": {"positions": [[0.3, 0.3, 0.3]], **f}, "box": {"lengths": [L] * 3}, **lub})
    s8 = cubic(L, 2, **lub)
    s8 = Scene.from_dict({**s8.to_dict(), "spheres": {"positions": s8.spheres.positions.tolist(),
                                                      "forces": [[0.0, -1.0, 0.0]] * 8}})
    u1, u8 = wallsd.solve(s1).velocities, wallsd.solve(s8).velocities
    assert np.allclose(u8, u1[0], rtol=1e-9, atol=1e-12)
    far = wallsd.solve(Scene.from_dict({**s1.to_dict(), "lubrication": {"enabled": False}})).velocities
    # a rigidly translating array: lubrication (no relative motion) lowers U/U0 a little (measured
    # 0.1012 -> 0.1008), above Zick & Homsy's exact 1/K = 1/28.1 at phi = 0.45 (benchmarks/box_arrays.py)
    assert 1 / 28.1 < -6 * np.pi * u1[0, 1] < -6 * np.pi * far[0, 1] < 1.01 * -6 * np.pi * u1[0, 1]


def test_box_resistance_is_symmetric_positive_definite():
    rng = np.random.default_rng(3)
    L, n = 7.0, 12
    pos = [rng.uniform(0, L, 3)]
    while len(pos) < n:
        p = rng.uniform(0, L, 3)
        d = np.array(pos) - p
        d -= L * np.round(d / L)
        if np.linalg.norm(d, axis=1).min() > 2.05:
            pos.append(p)
    sc = Scene.from_dict({"spheres": {"positions": np.array(pos).tolist()}, "box": {"lengths": [L] * 3},
                          "lubrication": {"cutoff": 2.0}})
    R = wallsd.grand_resistance(sc).matrix
    assert np.abs(R - R.T).max() < 1e-10 * np.abs(R).max()
    assert np.linalg.eigvalsh(0.5 * (R + R.T)).min() > 0
    assert "two-sphere lubrication" in " ".join(Model(sc).plan.terms)


def test_box_runs_sediment_and_shear_and_refuse_a_flow_run():
    L = 6.0
    d = {"spheres": {"positions": [[1.0, 1.0, 1.0], [3.9, 1.2, 1.0]], "forces": [[0.0, -1.0, 0.0]] * 2},
         "box": {"lengths": [L] * 3}, "run": {"dt": 0.5, "steps": 4, "integrator": "euler"}}
    sim = Simulation(Scene.from_dict(d))
    state = sim.run()
    assert state.step == 4 and (state.positions >= 0).all() and (state.positions < L).all()
    d["spheres"].pop("forces")
    d["flow"] = {"strain": EXY}
    with pytest.raises(SceneError, match="Lees-Edwards"):
        Simulation(Scene.from_dict(d))
    d.pop("flow")
    d["box"]["shear_rate"] = 1.0  # the Lees-Edwards lattice: the strain follows the time
    sim = Simulation(Scene.from_dict(d))
    state = sim.run()
    assert state.step == 4 and sim.model.box.strain == pytest.approx(2.0) and sim.model.box.offset == 0.0


#: Sierou & Brady (J. Fluid Mech. 448, 2001, Figure 9: Stokesian dynamics of the sedimenting simple
#: cubic array, their correction of Figure 1 of Brady, Phillips, Lester & Bossis 1988, which the
#: review reproduces as its Figure 3): (phi, U/U0) read off the figure, as tabulated in A.
#: Townsend's stokesian-dynamics (examples/example-c.py, "scraped from paper"). Their point at
#: phi = 0.0015 is left out: the curve is so steep there (dU/dphi ~ -40) that a reading error of
#: 1e-3 in phi moves U by 4 %.
SIEROU_BRADY_FIG9 = ((0.524427481, 0.104900728), (0.449618321, 0.102376862), (0.341984733, 0.111104125),
                     (0.214503817, 0.160271692), (0.124427481, 0.242719753), (0.06259542, 0.35848019),
                     (0.026717557, 0.49642408))


def test_sedimenting_cubic_array_is_sierou_and_bradys_sd():
    """The review's Figure 3 question (issue 29): the FTS far field of the simple cubic array,
    one sphere per box (whose Zick & Homsy exact values it overpredicts by up to 4x near close
    packing, benchmarks/box_arrays.py), is what another SD implementation gives: Sierou & Brady's
    corrected figure, within the reading's precision (2 %; measured -1.2 % .. +1.5 %). The curve's
    turn-up beyond phi ~ 0.45 is SD's, not ours alone."""
    for phi, u_sb in SIEROU_BRADY_FIG9:
        L = max((4 * np.pi / 3 / phi) ** (1 / 3), 2.001)  # read off a hair above pi/6: spheres 1e-3 a apart
        sc = Scene.from_dict({"spheres": {"positions": [[0.3, 0.3, 0.3]], "forces": [[0.0, -6 * np.pi, 0.0]]},
                              "box": {"lengths": [L] * 3}})
        u = -float(wallsd.solve(sc).velocities[0, 1])
        assert u == pytest.approx(u_sb, rel=0.02), phi


def test_run_steps_stops_after_those_steps_even_with_a_duration():
    """`Simulation.run(k)` advances k steps when the scene has a ``[run] duration`` too (it used to
    run to the duration), and never past the duration: a force-driven sphere in the box, Euler
    steps of 0.1 (exact: the velocity is constant)."""
    sc = Scene.from_dict({"spheres": {"positions": [[0.3, 0.3, 0.3]], "forces": [[6 * np.pi, 0.0, 0.0]]},
                          "box": {"lengths": [8.0] * 3}, "run": {"dt": 0.1, "integrator": "euler", "duration": 1.0}})
    sim = Simulation(Model(sc))
    assert sim.run(3).step == 3 and sim.state.time == pytest.approx(0.3, rel=1e-12)
    assert sim.run(50).time == pytest.approx(1.0, rel=1e-12) and sim.state.step == 10
