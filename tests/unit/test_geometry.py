import numpy as np
import pytest

from wallsd.errors import OverlapError, SceneError
from wallsd.geometry import SlitCell, check_in_cell


def test_minimum_image_and_wrap():
    c = SlitCell(10.0, 20.0)
    d = c.minimum_image([[19.0, 1.0, 0.0], [-11.0, 0.0, 2.0], [9.0, 0, 0]])
    assert np.allclose(d[:, 0], [-1.0, 9.0, 9.0])
    assert np.allclose(d[:, 1:], [[1, 0], [0, 2], [0, 0]])
    p = c.wrap([[-1.0, 2.0, 0.0], [41.0, 3.0, 0.0]])
    assert np.allclose(p[:, 0], [19.0, 1.0])
    assert np.allclose(SlitCell(5.0).minimum_image([[100.0, 0, 0]]), [[100.0, 0, 0]])


def test_wall_gaps_and_rejections():
    c = SlitCell(10.0, 20.0)
    pos = np.array([[0.0, 1.5, 0.0], [3.0, 8.9, 0.0]])
    assert np.allclose(c.wall_gaps(pos, [1.0, 1.0]), [[0.5, 7.5], [7.9, 0.1]])
    with pytest.raises(SceneError, match="sphere 1 .* top \\(y = 10\\) wall"):
        c.check_spheres(np.array([[0, 5.0, 0], [0, 9.0, 0]]), [1.0, 1.0])
    with pytest.raises(SceneError, match="sphere 0 .* bottom"):
        c.check_spheres(np.array([[0, -3.0, 0]]), [1.0])
    with pytest.raises(OverlapError, match="touches or crosses"):
        check_in_cell(c, np.array([[0, 1.0, 0]]), [1.0])


@pytest.mark.parametrize("h,L", [(0.0, 1.0), (-1.0, None), (float("nan"), None), (1.0, -2.0)])
def test_bad_cell(h, L):
    with pytest.raises(SceneError):
        SlitCell(h, L)


# -- the periodic box (issue 29) ---------------------------------------------------------------
from wallsd.geometry import PeriodicBox  # noqa: E402


def test_periodic_box_lattice_minimum_image_wrap_volume():
    b = PeriodicBox([4.0, 5.0, 6.0])
    assert b.lengths == (4.0, 5.0, 6.0) and b.periods == (4.0, 5.0, 6.0)
    assert b.volume == 120.0
    assert np.allclose(b.lattice @ b.reciprocal.T, 2 * np.pi * np.eye(3))
    d = b.minimum_image([[3.9, -2.6, 3.1], [-2.1, 0.0, -7.0]])
    assert np.allclose(d, [[-0.1, 2.4, -2.9], [1.9, 0.0, -1.0]])
    p = b.wrap([[-1.0, 11.0, 6.0], [4.0, -1e-17, 2.0]])
    assert np.allclose(p, [[3.0, 1.0, 0.0], [0.0, 0.0, 2.0]]) and (p >= 0).all() and (p < [4, 5, 6]).all()


def test_periodic_box_pairs_against_explicit_images():
    rng = np.random.default_rng(2)
    b = PeriodicBox((5.0, 6.0, 7.0))
    pos = rng.uniform(-3, 10, (40, 3))
    radii = rng.uniform(0.2, 0.5, 40)
    i, j, rvec, r, xi = b.pairs(pos, radii, 1.5)
    shifts = np.stack(np.meshgrid(*[np.arange(-3, 4)] * 3, indexing="ij"), -1).reshape(-1, 3) * b.lengths
    found = {}
    for p in range(40):
        for q in range(p + 1, 40):
            v = pos[q] - pos[p] + shifts
            k = np.argmin(np.linalg.norm(v, axis=1))
            g = (np.linalg.norm(v[k]) - radii[p] - radii[q]) / (0.5 * (radii[p] + radii[q]))
            if g < 1.5:
                found[(p, q)] = v[k]
    assert set(zip(i.tolist(), j.tolist())) == set(found)
    for a, c, v in zip(i, j, rvec):
        assert np.allclose(v, found[(a, c)])
    assert np.allclose(r, np.linalg.norm(rvec, axis=1))


def test_periodic_box_sphere_checks():
    b = PeriodicBox((5.0, 5.0, 5.0))
    b.check_spheres(np.array([[0.5, 0.5, 0.5], [2.6, 0.5, 0.5]]), [1.0, 1.0])
    with pytest.raises(OverlapError, match="spheres 0 and 1 touch or overlap"):
        b.check_spheres(np.array([[0.5, 0.5, 0.5], [4.6, 0.5, 0.5]]), [1.0, 1.0], error=OverlapError)
    with pytest.raises(SceneError, match="Lx = 5 <= 2 x the largest radius 2.6"):
        b.check_spheres(np.array([[0.5, 0.5, 0.5]]), [2.6])
    with pytest.raises(SceneError, match="non-finite centre"):
        b.check_spheres(np.array([[0.5, np.inf, 0.5]]), [1.0])
    with pytest.raises(SceneError, match=r"expected \(N, 3\) centres"):
        b.check_spheres(np.zeros((2, 2)), [1.0, 1.0])


def test_periodic_box_pairs_in_a_small_box_are_every_image():
    """A box shorter than twice the search reach: every image within reach is a pair (several per
    pair of spheres, and a sphere with its own images once per +-t), against a brute-force
    enumeration; the simple cubic array of one sphere in a box of 2.2 a has 26 neighbours within
    4 a (6 at L, 12 at sqrt2 L, 8 at sqrt3 L), i.e. 13 distinct pairs per box."""
    b = PeriodicBox((2.2, 2.2, 2.2))
    i, j, rvec, r, xi = b.pairs(np.zeros((1, 3)), np.ones(1), 2.0)
    assert (i == 0).all() and (j == 0).all() and len(i) == 13
    assert np.allclose(np.sort(r), np.sort([2.2] * 3 + [2.2 * 2**0.5] * 6 + [2.2 * 3**0.5] * 4))
    assert np.allclose(xi, r - 2.0)
    rng = np.random.default_rng(5)
    b = PeriodicBox((3.0, 3.5, 4.0))
    pos = rng.uniform(-2, 6, (4, 3))
    radii = np.array([0.6, 0.7, 0.8, 0.6])
    i, j, rvec, r, xi = b.pairs(pos, radii, 3.0)
    shifts = np.stack(np.meshgrid(*[np.arange(-5, 6)] * 3, indexing="ij"), -1).reshape(-1, 3) * b.lengths
    want = []
    for p in range(4):
        for q in range(p, 4):
            for s in shifts:
                first = next((c for c in s if c != 0), 0)
                if p == q and first <= 0:
                    continue
                v = pos[q] - pos[p] + s
                if (np.linalg.norm(v) - radii[p] - radii[q]) / (0.5 * (radii[p] + radii[q])) < 3.0:
                    want.append((p, q, *np.round(v, 9)))
    got = [(a, c, *np.round(v, 9)) for a, c, v in zip(i.tolist(), j.tolist(), rvec)]
    assert sorted(got) == sorted(want) and len(got) > 20
    assert np.allclose(b.wall_gaps(pos, radii).shape, (4, 0))


def test_one_pair_search_serves_every_gap_of_a_configuration():
    """`pair_search` searches once per configuration (out to SEARCH_GAP or the widest gap asked)
    and hands each caller the pairs below its own gap: the same arrays as a search of its own;
    copies (a caller that edits them leaves the cache as it was); a moved sphere, other radii or
    another period is another configuration (issue 30)."""
    from wallsd import geometry
    from wallsd.geometry import _search, pair_search

    rng = np.random.default_rng(2)
    pos = np.c_[rng.uniform(0, 30, 80), rng.uniform(1, 19, 80), np.zeros(80)]
    keep = [0]
    for k in range(1, 80):
        if np.all(np.linalg.norm(pos[keep] - pos[k], axis=1) > 2.01):
            keep.append(k)
    pos = pos[keep]
    radii = np.ones(len(pos))
    n0 = geometry.SEARCH_COUNT[0]
    for gap in (0.0, 0.18, 1.0, 2.0, 0.5):
        got = pair_search(pos, radii, gap, 30.0)
        ref = _search(pos, radii, gap, 30.0, None, None)
        for g, r in zip(got, ref):
            assert np.array_equal(g, r)
    assert geometry.SEARCH_COUNT[0] - n0 == 1
    got = pair_search(pos, radii, 2.0, 30.0)
    got[2][:] = 0.0  # the caller's copy
    assert np.array_equal(pair_search(pos, radii, 2.0, 30.0)[2], _search(pos, radii, 2.0, 30.0, None, None)[2])
    pair_search(pos, radii, 3.5, 30.0)  # wider than the search: a new one
    assert geometry.SEARCH_COUNT[0] - n0 == 2
    moved = pos.copy()
    moved[3, 0] += 1e-12
    pair_search(moved, radii, 1.0, 30.0)
    pair_search(pos, 1.01 * radii, 1.0, 30.0)
    pair_search(pos, radii, 1.0, 31.0)
    assert geometry.SEARCH_COUNT[0] - n0 == 5


def test_a_heun_step_searches_each_configuration_once():
    """A solve asks the pair search for its checks, its repulsion and its lubrication, and the
    integrator for its overlap checks; one search per distinct configuration (the step's start,
    its trial point and its end)."""
    from wallsd import geometry
    from wallsd.dynamics.simulation import Simulation
    from wallsd.experiments.couette import couette_cell

    sc = couette_cell(12, 0.3, seed=3, repulsion=(0.01, 227.0), patch_size=2.0, steps=3, dt=0.2)
    sim = Simulation(sc)
    n0 = geometry.SEARCH_COUNT[0]
    sim.run()
    solves = sim.stats["solves"]
    assert geometry.SEARCH_COUNT[0] - n0 <= solves + 1, (geometry.SEARCH_COUNT[0] - n0, solves)
