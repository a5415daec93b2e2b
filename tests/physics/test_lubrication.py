"""R = M^-1 + sum over pairs (R2B - R2B_inf): exactness for a pair, symmetry and positive
definiteness for dense configurations, reductions, contact robustness."""

import numpy as np
import pytest

import wallsd
from tests.conftest import random_spheres
from tests.reference.two_sphere_numpy import exact_resistance
from wallsd.dofs import DofMap, tensor_to_components
from wallsd.errors import OverlapError
from wallsd.hydro.lubrication import lubrication_correction, pair_corrections
from wallsd.scene import Numerics
from wallsd.hydro.twosphere import resistance_scalars

EQ_TOL = 1e-10


def pair_scene(r, a1=1.0, a2=1.0, direction=(1.0, 0.4, -0.3), cutoff=20.0, **sph):
    d = np.asarray(direction) / np.linalg.norm(direction)
    pos = [[0.0, 0.0, 0.0], (d * r).tolist()]
    spheres = {"positions": pos, "radii": [a1, a2], **sph}
    return wallsd.Scene.from_dict({
        "spheres": spheres,
        "flow": {"gradient": [[0.1, 0.7, 0.0], [-0.2, -0.4, 0.3], [0.5, 0.1, 0.3]]},
        "lubrication": {"cutoff": cutoff},
    })


@pytest.mark.parametrize("s", [2.0001, 2.001, 2.01, 2.1, 3.0, 5.0, 10.0])
@pytest.mark.parametrize("a1,a2", [(1.0, 1.0), (1.0, 0.25), (2.0, 1.0), (0.5, 4.0)])
def test_pair_grand_resistance_equals_exact_two_sphere(s, a1, a2):
    """With both spheres inside the cutoff, R of an isolated pair is the exact two-sphere
    resistance (built independently in tests/reference/two_sphere_numpy.py)."""
    r = s * (a1 + a2) / 2
    sc = pair_scene(r, a1, a2)
    R = wallsd.grand_resistance(sc).matrix
    x = sc.spheres.positions
    f1 = resistance_scalars(s, a2 / a1)
    f2 = resistance_scalars(s, a1 / a2)
    Rex = exact_resistance(x[0], a1, x[1], a2, f1, f2)
    assert np.abs(R - Rex).max() <= 1e-9 * np.abs(Rex).max()


@pytest.mark.parametrize("s", [2.0001, 2.01, 2.5, 10.0])
@pytest.mark.parametrize("a1,a2", [(1.0, 1.0), (1.0, 3.0)])
def test_two_sphere_mobility_solve_equals_exact(s, a1, a2):
    """wallsd.solve with lubrication = the exact two-sphere mobility problem (velocities,
    rotations, stresslets) from the exact resistance inverted, to 1e-3 (issue) -- here 1e-8."""
    r = s * (a1 + a2) / 2
    F = [[0.3, -1.0, 0.2], [0.5, 0.1, -0.4]]
    T = [[0.1, 0.2, -0.3], [0.0, -0.5, 0.2]]
    sc = pair_scene(r, a1, a2, forces=F, torques=T)
    sol = wallsd.solve(sc)
    x = sc.spheres.positions
    Rex = exact_resistance(x[0], a1, x[1], a2, resistance_scalars(s, a2 / a1), resistance_scalars(s, a1 / a2))
    # unknown: V on U, Omega (free); known V_E = -E_inf; known P on F, L
    e = tensor_to_components(sc.flow.strain)
    ft = np.r_[0:6, 11:17]
    st = np.r_[6:11, 17:22]
    VE = np.r_[-e, -e]
    PF = np.r_[F[0], T[0], F[1], T[1]]
    Vft = np.linalg.solve(Rex[np.ix_(ft, ft)], PF - Rex[np.ix_(ft, st)] @ VE)
    S = Rex[np.ix_(st, ft)] @ Vft + Rex[np.ix_(st, st)] @ VE
    uinf = sc.flow.velocity(x)
    U = Vft.reshape(2, 6)[:, :3] + uinf
    Om = Vft.reshape(2, 6)[:, 3:] + sc.flow.rotation
    rel = lambda a, b: np.abs(a - b).max() / np.abs(b).max()
    assert rel(sol.velocities, U) < 1e-8
    assert rel(sol.angular_velocities, Om) < 1e-8
    from wallsd.dofs import components_to_tensor
    assert rel(sol.stresslets, -components_to_tensor(S.reshape(2, 5))) < 1e-8
    assert sol.diagnostics["residual"] < 1e-10


def test_batchelor_green_relative_velocity_through_solve():
    """Two force- and torque-free equal spheres on the compressional axis of a pure strain
    approach with relative radial velocity (1 - A) r E_rr; 1 - A -> 4.077 xi as xi -> 0
    (Batchelor & Green 1972, J. Fluid Mech. 56, 375)."""
    for xi in (1e-4, 1e-5):
        r = 2 + xi
        E = np.diag([-1.0, 0.5, 0.5])  # compressional along x
        sc = wallsd.Scene.from_dict({
            "spheres": {"positions": [[-r / 2, 0, 0], [r / 2, 0, 0]], "radius": 1.0},
            "flow": {"gradient": E.tolist()}, "lubrication": {"cutoff": 1.0},
        })
        sol = wallsd.solve(sc)
        urel = sol.velocities[1, 0] - sol.velocities[0, 0]
        one_minus_A = urel / (r * E[0, 0])
        assert one_minus_A / xi == pytest.approx(4.077, rel=1.5e-3)


def dense_monolayer(phi, rng, n_side=6, touch=1e-6):
    """Hexagonal monolayer at areal fraction phi, jittered, with several pairs brought to a gap
    of `touch`."""
    dist = np.sqrt(2 * np.pi / (np.sqrt(3) * phi))
    pts = []
    for row in range(n_side):
        for col in range(n_side):
            pts.append([col * dist + (row % 2) * dist / 2, row * dist * np.sqrt(3) / 2, 0.0])
    pos = np.array(pts)
    slack = dist - 2.0
    pos[:, :2] += rng.uniform(-0.3 * slack, 0.3 * slack, (len(pos), 2))
    # pull some neighbours to near contact
    for k in range(0, len(pos) - 1, 5):
        if k % n_side == n_side - 1:  # row end: its k+1 is on the next row
            continue
        d = pos[k + 1] - pos[k]
        r = np.linalg.norm(d)
        pos[k + 1] = pos[k] + d / r * (2 + touch)
    # make sure no overlap was created
    diff = pos[:, None] - pos[None]
    r = np.linalg.norm(diff, axis=2) + np.eye(len(pos)) * 10
    assert r.min() > 2.0
    return pos


@pytest.mark.parametrize("phi", [0.4, 0.7])
@pytest.mark.parametrize("symmetry", ["monolayer", "none"])
def test_dense_configurations_symmetric_positive_definite(phi, symmetry, rng):
    pos = dense_monolayer(phi, rng)
    sc = wallsd.Scene.from_dict({"spheres": {"positions": pos.tolist(), "radius": 1.0},
                                 "flow": {"shear_rate": 1.0}, "lubrication": {"cutoff": 2.0},
                                 "numerics": {"symmetry": symmetry}})
    R = wallsd.grand_resistance(sc).matrix
    assert np.abs(R - R.T).max() <= 1e-12 * np.abs(R).max()
    np.linalg.cholesky(R)
    sol = wallsd.solve(sc)
    assert np.all(np.isfinite(sol.velocities)) and sol.diagnostics["residual"] < 1e-9


def test_polydisperse_dense_spd(rng):
    pos, radii = random_spheres(25, rng, ratio=3.0, box=24.0, min_gap=1e-3, monolayer=True)
    sc = wallsd.Scene.from_dict({"spheres": {"positions": pos.tolist(), "radii": radii.tolist()},
                                 "lubrication": {"cutoff": 2.0}})
    R = wallsd.grand_resistance(sc).matrix
    np.linalg.cholesky(R)


@pytest.mark.parametrize("level", ["FTS", "FT"])
def test_monolayer_reduction_with_lubrication_equals_full(level, rng):
    pos = dense_monolayer(0.5, rng, n_side=4)
    F = rng.normal(size=(16, 3))
    F[:, 2] = 0
    d = {"spheres": {"positions": pos.tolist(), "radius": 1.0, "forces": F.tolist()},
         "lubrication": {"cutoff": 2.0}}
    if level == "FTS":
        d["flow"] = {"shear_rate": 1.0}
    sc = wallsd.Scene.from_dict(d)
    full = wallsd.solve(sc.replace(numerics=Numerics(level=level, symmetry="none")))
    red = wallsd.solve(sc.replace(numerics=Numerics(level=level, symmetry="monolayer")))
    scale = np.abs(full.velocities).max()
    assert np.abs(red.velocities - full.velocities).max() <= EQ_TOL * scale
    assert np.abs(red.angular_velocities - full.angular_velocities).max() <= EQ_TOL * np.abs(full.angular_velocities).max()
    if level == "FTS":
        assert np.abs(red.stresslets - full.stresslets).max() <= EQ_TOL * np.abs(full.stresslets).max()


def test_touching_pair_is_an_overlap_error():
    pos = np.array([[0.0, 0, 0], [2.0, 0, 0]])
    with pytest.raises(OverlapError, match="spheres 0 and 1"):
        lubrication_correction(pos, np.ones(2), DofMap(2), 1.0)


def test_pairs_beyond_cutoff_are_left_out():
    pos = np.array([[0.0, 0, 0], [4.5, 0, 0]])
    assert not lubrication_correction(pos, np.ones(2), DofMap(2), 2.0).any()
    assert lubrication_correction(pos, np.ones(2), DofMap(2), 3.0).any()


def test_near_contact_squeeze_scales_like_gap():
    """Two equal spheres pushed together by equal and opposite forces F approach at
    U_rel = 2 F / (6 pi a (XA11 - XA12)) (Jeffrey & Onishi 1984); with X11A - X12A -> 1/(2 xi)
    (Reynolds lubrication) that is U_rel -> 2 F xi / (3 pi mu a) at contact."""
    for xi in (1e-6, 1e-4, 1e-2):
        r = 2 + xi
        sc = wallsd.Scene.from_dict({"spheres": {"positions": [[0, 0, 0], [r, 0, 0]], "radius": 1.0,
                                                 "forces": [[1.0, 0, 0], [-1.0, 0, 0]]},
                                     "lubrication": {"cutoff": 1.0}})
        sol = wallsd.solve(sc)
        urel = sol.velocities[0, 0] - sol.velocities[1, 0]
        f = resistance_scalars(r, 1.0)
        expect = 2.0 / (6 * np.pi * (f[0] - f[1]))
        assert urel == pytest.approx(expect, rel=1e-8)
        if xi <= 1e-4:  # the Reynolds asymptote, independent of the tables
            assert urel == pytest.approx(2 * xi / (3 * np.pi), rel=5 * xi * np.log(1 / xi) + 1e-3)


def test_forward_error_at_gaps_1e6(rng):
    """Solve accuracy near contact: prescribe random velocities V, compute P = R V, solve the
    mobility problem with those forces and recover V (forward error, not just the residual)."""
    pos = dense_monolayer(0.7, rng, n_side=5, touch=1e-6)
    n = len(pos)
    base = {"spheres": {"positions": pos.tolist(), "radius": 1.0}, "lubrication": {"cutoff": 2.0}}
    sc = wallsd.Scene.from_dict(base)
    Rm = wallsd.grand_resistance(sc)
    d = Rm.dofs
    U = rng.normal(size=(n, 3))
    U[:, 2] = 0
    Om = np.zeros((n, 3))
    Om[:, 2] = rng.normal(size=n)
    V = d.pack(U, Om, np.zeros((n, 5)))
    P = Rm.matrix @ V
    F, L, _ = d.unpack(P)
    # the strain entries of V are 0 (no imposed flow), so the free-sphere problem with forces F, L
    # must return U, Omega
    base["spheres"]["forces"] = F.tolist()
    base["spheres"]["torques"] = L.tolist()
    sol = wallsd.solve(wallsd.Scene.from_dict(base))
    err = np.abs(sol.velocities - U).max() / np.abs(U).max()
    assert err < 1e-7, err
    assert sol.diagnostics["rcond"] > 1e-14


def test_pair_tensors_against_published_table():
    """The kernel's tensors, projected back onto the scalar functions, reproduce the exact values
    of references.md section 3 (equal spheres; Jeffrey & Onishi 1984, Jeffrey 1992, as tabulated
    from the Lamb's-method solution): self terms at s' = 2.5, cross terms at s' = 4.0."""
    from wallsd._kernels.lubrication import batched_pairs
    table = {
        2.5: ("11", [1.7227, 1.1649, -0.12415, 1.0070, 1.0527, 0.78409, 0.045714, -0.0032529, 1.2506, 1.0454, 1.0024]),
        4.0: ("12", [-0.42721, -0.20448, 0.098152, -0.015631, 0.008458, -0.25539, -0.0084855, 0.019701, 0.074249, -0.031356, -0.001953]),
    }
    from tests.reference.mobility_numpy import EPS, projectors
    from wallsd.dofs import BASIS
    for s, (which, vals) in table.items():
        x1, x2 = np.zeros((1, 3)), np.array([[s, 0.0, 0.0]])
        f = resistance_scalars(np.array([s]), np.array([1.0]))
        R2B, M2 = np.empty((1, 22, 22)), np.empty((1, 22, 22))
        batched_pairs(x1, np.ones(1), x2, np.ones(1), f, f, R2B, M2)
        R = R2B[0]
        c = 0 if which == "11" else 11  # column block: sphere 1 (self) or sphere 2 (cross)
        d = np.array([1.0, 0, 0])
        A = R[0:3, c:c + 3] / (6 * np.pi)
        Bm = R[3:6, c:c + 3] / (4 * np.pi)
        C = R[3:6, c + 3:c + 6] / (8 * np.pi)
        G = R[6:11, c:c + 3] / (4 * np.pi)       # condensed S rows from U
        H = R[6:11, c + 3:c + 6] / (8 * np.pi)
        M = R[6:11, c + 6:c + 11] / (20 / 3 * np.pi)
        D0, D1, D2 = projectors(d)
        cond = lambda T: np.einsum("mij,ijkl,nkl->mn", BASIS, T, BASIS)
        # recover scalars by least squares on the tensor basis
        got = [A[0, 0], A[1, 1], Bm[2, 1] * -1, C[0, 0], C[1, 1]]
        proj = lambda X, T: np.sum(X * T) / np.sum(T * T)  # the tensor bases are orthogonal
        I3 = np.eye(3)
        Xg = np.einsum("mij,ijk->mk", BASIS, np.einsum("ij,k->ijk", np.outer(d, d) - I3 / 3, d))
        Yg = np.einsum("mij,ijk->mk", BASIS, np.einsum("i,jk->ijk", d, I3) + np.einsum("j,ik->ijk", d, I3)
                       - 2 * np.einsum("i,j,k->ijk", d, d, d))
        epsd = np.einsum("ikl,l->ik", EPS, d)
        Yh = np.einsum("mij,ijk->mk", BASIS, np.einsum("ik,j->ijk", epsd, d) + np.einsum("jk,i->ijk", epsd, d))
        gx, gy, hy = proj(G, Xg), proj(G, Yg), proj(H, Yh)
        ms = [proj(M, cond(Dk)) for Dk in (D0, D1, D2)]
        got += [gx, gy, hy] + ms
        assert np.allclose(got, vals, rtol=1e-4, atol=2e-6), (s, np.array(got), np.array(vals))


def test_correction_decays_faster_than_the_pair_resistance():
    """R2B - R2B_inf is a near-field correction: relative to R2B it decays with separation
    (DBB87), in every block."""
    prev = None
    for s in (4.0, 8.0, 16.0):
        x1, x2 = np.zeros((1, 3)), np.array([[s, 0.3 * s, -0.2 * s]]) / np.sqrt(1 + 0.09 + 0.04)
        D = pair_corrections(x1, np.ones(1), x2, np.ones(1), np.arange(11), "FTS")[0]
        f = resistance_scalars(np.array([s]), np.array([1.0]))
        from wallsd._kernels.lubrication import batched_pairs
        R2B, M2 = np.empty((1, 22, 22)), np.empty((1, 22, 22))
        batched_pairs(x1, np.ones(1), x2, np.ones(1), f, f, R2B, M2)
        rel = np.abs(D).max() / np.abs(R2B[0]).max()
        if prev is not None:
            assert rel < prev / 3
        prev = rel


@pytest.mark.parametrize("level", ["FTS", "FT"])
def test_coplanar_pairs_invert_only_the_kept_parity_block(level):
    """Pairs in one z-plane: the two-sphere mobility is block diagonal in the z-parity, so the
    reduced inversion (`coplanar=True`) equals the kept block of the full inversion (to
    round-off), for unequal radii and close and wide gaps."""
    rng = np.random.default_rng(3)
    P = 12
    x1 = np.column_stack([rng.uniform(-5, 5, P), rng.uniform(-5, 5, P), np.full(P, 0.7)])
    a1, a2 = rng.uniform(0.6, 1.4, P), rng.uniform(0.6, 1.4, P)
    ang = rng.uniform(0, 2 * np.pi, P)
    r = (a1 + a2) * (1 + np.geomspace(1e-4, 1.5, P))
    x2 = x1 + np.column_stack([r * np.cos(ang), r * np.sin(ang), np.zeros(P)])
    local = DofMap(2, level, "monolayer").local
    full = pair_corrections(x1, a1, x2, a2, local, level)
    red = pair_corrections(x1, a1, x2, a2, local, level, coplanar=True)
    scale = np.abs(full).max(axis=(1, 2))[:, None, None]
    assert np.abs(red - full).max(axis=(1, 2)).max() < 1e-9 * scale.max()
    assert (np.abs(red - full) <= 1e-10 * scale).all()


@pytest.mark.parametrize("level,symmetry,coplanar", [("FTS", "monolayer", True), ("FTS", "none", False),
                                                     ("FT", "none", False), ("FT", "monolayer", True)])
def test_fused_pair_kernel_equals_the_numpy_construction(level, symmetry, coplanar):
    """`pair_corrections` (one numba pass: both two-sphere matrices, the kept block of the far field
    inverted by Cholesky in the kernel) against R2B - (M2)^-1 built independently in numpy (the
    exact resistance of tests/reference/two_sphere_numpy.py, the DBB87 pair mobility of
    tests/reference/mobility_numpy.py, numpy's inverse), over unequal radii and gaps from 1e-6 to 2
    mean radii, in 3D and in the plane (issue 30)."""
    from tests.reference.mobility_numpy import grand_mobility_reference

    rng = np.random.default_rng(7)
    P = 24
    x1 = rng.normal(size=(P, 3))
    e = rng.normal(size=(P, 3))
    if coplanar:
        x1[:, 2] = 0.0
        e[:, 2] = 0.0
    e /= np.linalg.norm(e, axis=1)[:, None]
    a1 = rng.uniform(0.5, 2.0, P)
    a2 = a1 * rng.uniform(0.3, 3.0, P)
    gap = 10 ** rng.uniform(-6, 0.3, P) * 0.5 * (a1 + a2)
    x2 = x1 + e * (a1 + a2 + gap)[:, None]
    d = DofMap(2, level, symmetry)
    D = pair_corrections(x1, a1, x2, a2, d.local, level, coplanar=coplanar)
    full = np.r_[0:6, 11:17] if level == "FT" else np.arange(22)
    base = np.arange(6) if level == "FT" else np.arange(11)
    pos = np.searchsorted(base, np.asarray(d.local))
    sel = np.r_[pos, len(base) + pos]
    for p in range(P):
        s = 2 * np.linalg.norm(x2[p] - x1[p]) / (a1[p] + a2[p])
        f1 = resistance_scalars(s, a2[p] / a1[p])
        f2 = resistance_scalars(s, a1[p] / a2[p])
        R = exact_resistance(x1[p], a1[p], x2[p], a2[p], f1, f2)[np.ix_(full, full)]
        M = grand_mobility_reference(np.array([x1[p], x2[p]]), np.array([a1[p], a2[p]]))
        M = M[np.ix_(full, full)]
        if coplanar:  # the z-parity blocks decouple: invert the kept block only
            ref = R[np.ix_(sel, sel)] - np.linalg.inv(M[np.ix_(sel, sel)])
        else:
            ref = (R - np.linalg.inv(M))[np.ix_(sel, sel)]
        ref = 0.5 * (ref + ref.T)
        err = np.abs(D[p] - ref).max() / np.abs(ref).max()
        assert err < 1e-10, (p, s, err)
