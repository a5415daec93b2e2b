"""Particle-wall lubrication (wallsd/wall_lubrication.py) and the stiff cases.

References:
* Goldman, Cox & Brenner 1967 (GCB) I and II: a force- and torque-free sphere in a shear flow
  u = gamma y e_x next to a plane wall; combining their Tables (translation, rotation, fixed
  sphere in shear; the fixed-sphere functions F*_s, T*_s as rederived in the project's formula
  notes) gives at h/a = 1.5431: U/(gamma h) = 0.92187, a Omega_y/gamma = 0.46186 (paper axes;
  wallsd's Omega_z is minus that), and at h/a = 10.0677: U/(gamma h) = 0.999696 (far field
  1 - (5/16)(a/h)^3 = 0.999694).
* within the wall cutoff the resistance gets the exact sphere-plane resistance's excess over its
  one-wall far field (Blake 1971), R_plane - R_Blake, on top of the cell's own far field (which
  has the far wall and the periodic images): the singular terms are exact, what is left is O(1);
  the two-wall comparison is tests/validation/test_two_walls_reference.py;
* the table of `wallsd.spherewall` itself is checked against Brenner's, Jeffery's, O'Neill's
  and GCB's solutions in tests/validation/test_sphere_wall_functions.py; here the question is
  whether the engine reproduces it for a lone sphere.
"""

import numpy as np
import pytest

import wallsd
from wallsd.errors import OverlapError
from wallsd.walls.lubrication import NAMES, basis_tensors, far_field_scalars, plane_resistance, plane_scalars


def _scene(positions, H, L, radii=1.0, top=(0.0, 0.0, 0.0), symmetry="none", patch=1.0, **extra):
    d = {
        "spheres": {"positions": positions, ("radius" if np.isscalar(radii) else "radii"): radii},
        "walls": {"height": H, "period": L, "top_velocity": list(top), "patch_size": patch,
                  "patch_growth": 1.4 if patch == 1.0 else 1.3},
        "lubrication": {"cutoff": 2.0},
        "numerics": {"symmetry": symmetry},
    }
    d.update(extra)
    return wallsd.Scene.from_dict(d)


def _excess(sc):
    """R with the particle-wall correction minus R without it (same scene otherwise)."""
    d = sc.to_dict()
    d["lubrication"]["walls"] = False
    return wallsd.grand_resistance(sc).matrix - wallsd.grand_resistance(wallsd.Scene.from_dict(d)).matrix


@pytest.mark.parametrize("eps", [1e-8, 1e-6, 1e-3, 0.05, 0.5, 1.0])
def test_lone_sphere_near_a_wall_gets_the_exact_near_field(eps):
    H, L = 20.0, 16.0
    sc = _scene([[5.0, 1.0 + eps, 0.0]], H, L, patch=0.5)
    R = wallsd.grand_resistance(sc).matrix
    e = sc.spheres.positions[0, 1] - 1.0
    f = plane_scalars(e)
    T = basis_tensors([0.0, -1.0, 0.0])
    Rex = np.tensordot(f, T, axes=1)
    dR = _excess(sc)
    Rff = np.tensordot(far_field_scalars(e), T, axes=1)
    # every entry carried by an exact function: (1,1) XA, (0,0),(2,2) YA, (5,0) YB, (4,4) XC,
    # (3,3),(5,5) YC, (7,0) YG (stresslet xy from U_x), (7,5) YH
    iso = np.array([6.0] * 3 + [8.0] * 3 + [20.0 / 3.0] * 5) * np.pi
    for c in [(1, 1), (0, 0), (2, 2), (5, 0), (3, 2), (4, 4), (3, 3), (5, 5), (7, 0), (7, 5)]:
        # the correction is the exact function's excess over the one-wall far field
        assert dR[c] == pytest.approx(Rex[c] - Rff[c], rel=1e-9, abs=1e-12 * abs(Rex[1, 1])), c
        # so the singular terms are exact: what is left is the far field's, O(1) (the far wall,
        # the images at L = 16 a, the patch error: at most 0.45 of the isolated value measured)
        if e <= 0.05:
            assert abs(R[c] - Rex[c]) <= 0.6 * np.sqrt(iso[c[0]] * iso[c[1]]), (c, R[c], Rex[c])
    assert abs(R[1, 1] / Rex[1, 1] - 1) <= 2 * e
    assert np.abs(R - R.T).max() <= 1e-12 * np.abs(R).max()
    assert np.linalg.eigvalsh(R).min() > 0


# strain modes E' (on the fluid: columns -E_inf) about the bottom-wall normal n = e_y, d = -e_y
_I3 = np.eye(3)
_MODES = {
    "XM": np.outer(_I3[1], _I3[1]) - _I3 / 3,                          # m = 0: axisymmetric
    "YM": np.outer(_I3[0], _I3[1]) + np.outer(_I3[1], _I3[0]),         # m = 1: t n + n t
    "ZM": np.outer(_I3[0], _I3[0]) - np.outer(_I3[2], _I3[2]),         # m = 2: in the wall plane
}


@pytest.mark.parametrize("eps", [2e-6, 1e-3, 0.05, 0.5, 1.0])
def test_lone_sphere_near_wall_stresslets_in_every_mode(eps):
    """The near-wall stresslet of a lone sphere through the engine (grand resistance of a scene,
    within half the wall cutoff) in each mode: normal translation (XG, also read as the normal
    force from the axisymmetric strain, R_FE = R_SU^T), and the three strain modes m = 0, 1, 2
    (XM, YM, ZM). All equal the exact table (`wallsd.hydro.spherewall.resistance_scalars`,
    validated in tests/validation/test_sphere_wall_axisymmetric.py and test_sphere_wall_ym.py)
    to 1e-9."""
    from wallsd._kernels.mobility import _basis
    from wallsd.hydro.spherewall import resistance_scalars
    from wallsd.walls.lubrication import plane_resistance_scalars

    sc = _scene([[5.0, 1.0 + eps, 0.0]], 20.0, 16.0)
    e = sc.spheres.positions[0, 1] - 1.0
    R = _excess(sc)
    B = _basis()
    assert np.allclose(np.einsum("mij,nij->mn", B, B), np.eye(5))       # orthonormal S/E basis
    table = resistance_scalars(e)
    engine_approx = plane_resistance_scalars(e)
    ff = far_field_scalars(e)
    D = _MODES["XM"]
    # S from U_y (U = e_y = -d): S = -4 pi XG (dd - I/3); F_y from E' = D: 4 pi XG (d.D.d) d_y
    S = np.einsum("m,mij->ij", R[6:11, 1], B)
    xg_s = -np.sum(S * D) / (4 * np.pi * np.sum(D * D))
    xg_f = -R[1, 6:11] @ np.einsum("mij,ij->m", B, D) / (4 * np.pi * (2.0 / 3.0))
    ref = table[NAMES.index("XG")] - ff[NAMES.index("XG")]
    assert xg_s == pytest.approx(ref, rel=1e-9) and xg_f == pytest.approx(ref, rel=1e-9)
    for name, E in _MODES.items():
        S = np.einsum("m,mij->ij", R[6:11, 6:11] @ np.einsum("mij,ij->m", B, E), B)
        val = np.sum(S * E) / (20.0 / 3.0 * np.pi * np.sum(E * E))
        # the stresslet is along the mode: no leakage into the other modes
        assert np.abs(S - val * 20.0 / 3.0 * np.pi * E).max() <= 1e-9 * abs(val) * 20
        ref = table[NAMES.index(name)]
        assert engine_approx[NAMES.index(name)] == pytest.approx(ref, rel=1e-12)
        assert val == pytest.approx(ref - ff[NAMES.index(name)], rel=1e-9, abs=1e-12 * ref), (name, val, ref)
    # XM is the full function, not its singular terms (constant 2.53 near contact, -> 1 far away)
    L = np.log(1 / e)
    assert abs(table[NAMES.index("XM")] - (0.6 / e - 1.08 * L)) > 0.4
    # YM, ZM likewise (YM - (24/25) L -> -0.617 near contact; ZM -> 1.3; both -> 1 far away)
    assert abs(table[NAMES.index("YM")] - 0.96 * L) > 0.1
    assert table[NAMES.index("ZM")] > 1.0


def test_no_jump_where_the_wall_correction_ends():
    # at the cutoff (gap 2 a) the correction R_plane - R_Blake is small (5e-4 of the normal,
    # 1.3e-4 of the parallel resistance): crossing it changes the parallel resistance by no more
    # than its smooth variation (the exact one-wall resistance in place of the far field, as
    # before issue 27, would jump by 2 % here)
    H = L = 19.6
    out = []
    for eps in (1.98, 1.99, 2.01, 2.02):
        R = wallsd.grand_resistance(_scene([[L / 2, 1 + eps, 0.0]], H, L)).matrix
        out.append(R[0, 0])
    slope = out[1] - out[0]
    assert abs(out[2] - out[1]) < 3 * abs(2 * slope) + 2e-3 * out[1]


def test_top_wall_mirrors_bottom_wall():
    H, L, eps = 12.0, 14.0, 1e-3
    Rb = wallsd.grand_resistance(_scene([[5.0, 1 + eps, 0.0]], H, L)).matrix
    Rt = wallsd.grand_resistance(_scene([[5.0, H - 1 - eps, 0.0]], H, L)).matrix
    # rotation by pi about z: x -> -x, y -> -y (U_x, U_y, Omega_x, Omega_y flip; E_xz, E_yz flip)
    s = np.array([-1, -1, 1, -1, -1, 1, 1, 1, 1, -1, -1.0])
    assert np.abs(s[:, None] * Rb * s[None, :] - Rt).max() <= 1e-6 * np.abs(Rb).max()


@pytest.mark.parametrize("h, U_ref, Om_ref, tol", [(1.5431, 0.92187, 0.46186, 3e-4), (10.0677, 0.999696, None, 2e-3)])
def test_free_sphere_in_shear_near_one_wall_matches_gcb(h, U_ref, Om_ref, tol):
    # wide channel, H/a = 40: the top wall is 38 a or more away; the period L = 40 a and the
    # patch edge 0.25 a make the cell's images and the far field's patch error small enough
    # (at h = 1.5431, measured: U -7.7e-5, Omega +1.6e-5; with L = 20 a or edge 0.5 ~ 1e-3)
    H, L = 40.0, 40.0
    sc = _scene([[L / 2, h, 0.0]], H, L, top=(H, 0.0, 0.0), symmetry="auto", patch=0.25)  # gamma = 1
    sol = wallsd.solve(sc)
    U = sol.velocities[0, 0]
    assert U / h == pytest.approx(U_ref, rel=tol)
    if Om_ref is not None:
        assert -sol.angular_velocities[0, 2] == pytest.approx(Om_ref, rel=1e-3)
    assert sol.diagnostics["residual"] <= 1e-10


def test_free_sphere_at_mid_channel_moves_with_the_fluid():
    H, L = 20.0, 16.0
    sc = _scene([[5.0, H / 2, 0.0]], H, L, top=(1.0, 0.0, 0.0), symmetry="auto")
    sol = wallsd.solve(sc)
    assert sol.velocities[0, 0] == pytest.approx(0.5, abs=1e-8)
    assert sol.angular_velocities[0, 2] == pytest.approx(-0.5 / H, rel=1e-3)  # ~ the fluid's rotation


def _check_stiff(sc):
    R = wallsd.grand_resistance(sc).matrix
    assert np.all(np.isfinite(R))
    assert np.abs(R - R.T).max() <= 1e-12 * np.abs(R).max()
    np.linalg.cholesky(R)  # SPD
    sol = wallsd.solve(sc)
    for a in (sol.velocities, sol.angular_velocities, sol.stresslets, sol.wall_forces[:, [0, 2]]):
        assert np.all(np.isfinite(a))
    assert sol.diagnostics["residual"] <= 1e-10
    assert 0 < sol.diagnostics["rcond"] <= 1
    return sol


def test_stiff_sphere_nearly_touching_both_walls():
    H = 2.0 + 1e-4
    sol = _check_stiff(_scene([[3.0, H / 2, 0.0]], H, 8.0, top=(1.0, 0.0, 0.0), symmetry="auto"))
    # squeezed between two walls moving at 0 and 1, the free sphere takes (nearly) their mean
    assert sol.velocities[0, 0] == pytest.approx(0.5, abs=1e-6)


def test_stiff_chain_spanning_wall_to_wall():
    # five spheres in a column from wall to wall, gaps 1e-6 a between them and at the walls
    g = 1e-6
    H = 10.0 + 6 * g
    ys = [1.0 + g + k * (2.0 + g) for k in range(5)]
    sol = _check_stiff(_scene([[4.0, y, 0.0] for y in ys], H, 12.0, top=(1.0, 0.0, 0.0), symmetry="auto"))
    # tangential lubrication is only logarithmic, so the column shears (it does not lock), and
    # the point symmetry of the Couette cell about its centre holds: u_k + u_(4-k) = dU
    u = sol.velocities[:, 0]
    assert np.abs(u + u[::-1] - 1.0).max() < 1e-6
    assert np.all(np.diff(u) > 0)


def test_stiff_polydisperse_pair_at_a_wall():
    sol = _check_stiff(_scene([[4.0, 1.0 + 1e-6, 0.0], [4.0 + 1.0 + 0.4 + 1e-6, 0.4 + 1e-5, 0.0]], 8.0, 12.0,
                              radii=[1.0, 0.4], top=(1.0, 0.0, 0.0)))
    assert np.all(np.isfinite(sol.velocities))


def test_stiff_dense_monolayer():
    from wallsd.experiments.packings import random_monolayer

    pos, radii, L = random_monolayer(25, 0.7, 12.0, min_gap=1e-4, wall_gap=1e-4, seed=5)
    sc = wallsd.Scene.from_dict({
        "spheres": {"positions": pos.tolist(), "radii": radii.tolist()},
        "walls": {"height": 12.0, "period": L, "top_velocity": [1.0, 0.0, 0.0], "patch_size": 1.0,
                  "patch_growth": 1.4},
        "lubrication": {"cutoff": 2.0},
    })
    _check_stiff(sc)


def test_contact_with_a_wall_is_an_overlap_error():
    with pytest.raises(OverlapError, match="bottom"):
        _scene([[3.0, 1.0, 0.0]], 10.0, 10.0)
    with pytest.raises(OverlapError, match="top"):
        _scene([[3.0, 9.5, 0.0]], 10.0, 10.0)


def test_plane_resistance_positive_definite_at_every_gap():
    for eps in np.geomspace(1e-9, 10.0, 60):
        R = plane_resistance(1.0, float(eps), np.array([0.0, -1.0, 0.0]))
        assert np.linalg.eigvalsh(R).min() > 0, eps


@pytest.mark.parametrize("level,symmetry", [("FTS", "monolayer"), ("FTS", "none"), ("FT", "none")])
def test_wall_kernel_equals_the_numpy_composition(level, symmetry):
    """`wall_blocks` (one numba pass over the near-wall items: Blake's far field, its inverse, its
    scalars, the assembly) against the numpy composition of the module's reference functions (the
    Blake matrix itself is the one kernel both use, checked against published values in
    tests/unit/test_blake.py):
    sum over the walls within the cutoff of D (sum_k (f_plane - f_far)_k T_k(d)) D, symmetrised,
    for unequal radii at gaps from 1e-7 to 2 radii from both walls (issue 30)."""
    from wallsd.dofs import DofMap
    from wallsd.walls.lubrication import _scale, wall_blocks

    rng = np.random.default_rng(3)
    N, H = 40, 9.0
    a = rng.uniform(0.7, 1.5, N)
    gap = a * 10 ** rng.uniform(-7, 0.3, N)
    bottom = rng.random(N) < 0.5
    y = np.where(bottom, a + gap, H - a - gap)
    y[:4] = H / 2  # both walls within the cutoff
    x = np.c_[rng.uniform(0, 60, N), y, np.zeros(N) if symmetry == "monolayer" else rng.uniform(0, 5, N)]
    d = DofMap(N, level, symmetry)
    cutoff = 4.0
    spheres, blocks = wall_blocks(x, a, H, cutoff, d)
    sel = np.asarray(d.local)
    want = {}
    for i in range(N):
        for wall, e, dirn in ((0, (y[i] - a[i]) / a[i], (0.0, -1.0, 0.0)), (1, (H - y[i] - a[i]) / a[i], (0.0, 1.0, 0.0))):
            if e < cutoff:
                g = plane_scalars(e) - far_field_scalars(e)
                R = np.tensordot(g, basis_tensors(dirn), axes=1)
                D = _scale(a[i])
                R = D[:, None] * R * D[None, :]
                want[i] = want.get(i, 0.0) + 0.5 * (R + R.T)[np.ix_(sel, sel)]
    assert sorted(want) == list(spheres)
    for k, i in enumerate(spheres):
        err = np.abs(blocks[k] - want[i]).max() / np.abs(want[i]).max()
        assert err < 1e-10, (i, err)
