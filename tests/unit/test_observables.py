"""Observables: profiles, pair correlation, clusters, block averages (wallsd.observables)."""

import math

import numpy as np
import pytest
from scipy.signal import lfilter

from wallsd.experiments.packings import random_monolayer
from wallsd.errors import SceneError
from wallsd.analysis.observables import (
    block_average,
    clusters,
    concentration_profile,
    pair_correlation,
    spanning_clusters,
    strip_pair_density,
    velocity_profile,
)

# ----------------------------------------------------------------------------- velocity profile


def test_velocity_profile_by_hand():
    prof = velocity_profile([0.5, 0.6, 1.5, 2.0], [1.0, 3.0, 5.0, 7.0], 2.0, 2)
    assert np.allclose(prof.centres, [0.5, 1.5])
    assert np.array_equal(prof.count, [2, 2])
    assert np.allclose(prof.mean, [2.0, 6.0])  # y = H is in the last bin
    assert np.allclose(prof.stderr, [1.0, 1.0])  # std(ddof=1) sqrt(2) / sqrt(2)
    prof = velocity_profile([0.5, 0.6, 1.5], [1.0, 3.0, 5.0], 2.0, [0.0, 1.0, 1.2, 2.0])
    assert np.array_equal(prof.count, [2, 0, 1])
    assert np.isnan(prof.mean[1]) and np.isnan(prof.stderr[1]) and np.isnan(prof.stderr[2])


def test_velocity_profile_recovers_couette_flow():
    rng = np.random.default_rng(0)
    H, gamma, sigma = 10.0, 0.3, 0.05
    y = rng.uniform(1.0, 9.0, (200, 25))
    u = gamma * (y - H / 2) + sigma * rng.standard_normal(y.shape)
    prof = velocity_profile(y, u, H, 10)
    full = prof.count > 0
    assert prof.count.sum() == y.size
    # the bin mean is gamma * (mean y in the bin - H/2), within a few standard errors
    k = np.minimum((y / 1.0).astype(int), 9)
    ybar = np.array([y[k == b].mean() if np.any(k == b) else np.nan for b in range(10)])
    z = (prof.mean[full] - gamma * (ybar[full] - H / 2)) / prof.stderr[full]
    assert np.all(np.abs(z) < 4.0)
    # the standard error of the bin mean is about sqrt(gamma^2 var(y in bin) + sigma^2 / n)
    expected = np.sqrt((gamma**2 / 12.0 + sigma**2) / prof.count[full])
    assert np.allclose(prof.stderr[full], expected, rtol=0.15)


def test_velocity_profile_errors():
    with pytest.raises(SceneError, match="same shape"):
        velocity_profile([1.0, 2.0], [1.0], 5.0, 3)
    with pytest.raises(SceneError, match="outside the slit"):
        velocity_profile([1.0, 6.0], [1.0, 1.0], 5.0, 3)
    with pytest.raises(SceneError, match="bins"):
        velocity_profile([1.0], [1.0], 5.0, 0)


# ----------------------------------------------------------------------------- concentration


def test_concentration_single_disc_exact():
    """A unit disc centred at y = 3: half of it (pi/2) in [3, 4]; the band [2.5, 3.5] holds
    2 (0.5 sqrt(0.75) + arcsin 0.5) = sqrt(3)/2 + pi/3 (centre counting would give pi)."""
    L = 4.0
    prof = concentration_profile([3.0], 1.0, 6.0, [0.0, 2.5, 3.0, 3.5, 4.0, 6.0], L)
    widths = np.diff([0.0, 2.5, 3.0, 3.5, 4.0, 6.0])
    area = prof.area_fraction * L * widths
    band = math.sqrt(3) / 2 + math.pi / 3
    assert area == pytest.approx([math.pi / 2 - band / 2, band / 2, band / 2, math.pi / 2 - band / 2, 0.0],
                                 abs=1e-13)
    vol = prof.volume_fraction * L * widths * 2.0
    # ball between the planes t = 0 and t = 0.5: pi (0.5 - 0.125 / 3)
    assert vol[2] == pytest.approx(math.pi * (0.5 - 0.125 / 3), rel=1e-13)
    assert vol.sum() == pytest.approx(4 * math.pi / 3, rel=1e-13)


@pytest.mark.parametrize("bins", [7, 40, [0.0, 0.3, 1.1, 5.0, 5.05, 9.0, 13.2, 14.0]])
def test_concentration_integrates_to_area_fraction(bins):
    pos, radii, L = random_monolayer(30, 0.55, 14.0, polydisperse=(1.3, 0.3), seed=2)
    frames = np.stack([pos[:, 1], random_monolayer(30, 0.55, 14.0, polydisperse=(1.3, 0.3), seed=9)[0][:, 1]])
    for y in (pos[:, 1], frames):
        prof = concentration_profile(y, radii, 14.0, bins, L, slab=2.6)
        edges = np.linspace(0, 14.0, bins + 1) if np.ndim(bins) == 0 else np.asarray(bins)
        dy = np.diff(edges)
        assert np.sum(prof.area_fraction * dy) / 14.0 == pytest.approx(0.55, abs=1e-12)
        total_v = np.sum(4 / 3 * np.pi * radii**3) / (L * 14.0 * 2.6)
        assert np.sum(prof.volume_fraction * dy) / 14.0 == pytest.approx(total_v, rel=1e-12)
        assert np.all(prof.area_fraction >= 0) and np.all(prof.area_fraction <= 1 + 1e-12)


def test_concentration_wall_depletion_and_uniform_bulk():
    """Spheres cannot cover the wall itself: the fraction vanishes at y -> 0 (chord -> 0 for a
    sphere touching the wall)."""
    pos, radii, L = random_monolayer(49, 0.5, 19.6, seed=0)
    prof = concentration_profile(pos[:, 1], radii, 19.6, [0.0, 1e-3, 19.6 - 1e-3, 19.6], L)
    assert prof.area_fraction[0] == 0.0 and prof.area_fraction[-1] == 0.0  # wall gap 0.01


def test_concentration_errors():
    with pytest.raises(SceneError, match="slab"):
        concentration_profile([3.0], 1.5, 6.0, 3, 4.0)
    with pytest.raises(SceneError, match="radii"):
        concentration_profile([3.0, 4.0], [1.0, 1.0, 1.0], 6.0, 3, 4.0)
    with pytest.raises(SceneError, match="edges must lie"):
        concentration_profile([3.0], 1.0, 6.0, [0.0, 7.0], 4.0)


# ----------------------------------------------------------------------------- pair correlation


def test_strip_density_analytic_and_normalised():
    W, L = 10.0, 30.0
    r = np.linspace(0.05, 9.95, 40)
    exact = 2 * np.pi * r / (L * W) * (1 - 2 * r / (np.pi * W))
    assert np.allclose(strip_pair_density(r, (1.0, 11.0), (1.0, 11.0), L), exact, rtol=1e-6)
    rr = np.linspace(0, math.hypot(L / 2, W), 4001)
    for b in [(1.0, 11.0), (1.5, 10.5)]:
        assert np.trapezoid(strip_pair_density(rr, (1.0, 11.0), b, L), rr) == pytest.approx(1.0, abs=1e-5)


def _poisson_frames(rng, T, n, L, H, radii):
    p = np.zeros((T, n, 3))
    p[..., 0] = rng.uniform(0.0, L, (T, n))
    p[..., 1] = rng.uniform(radii, H - radii, (T, n))
    return p


@pytest.mark.parametrize("two_species", [False, True])
def test_poisson_pattern_gives_g_one(two_species):
    """Uncorrelated points in the strip: g(r) = 1 within its frame-to-frame error at every r,
    below and beyond the strip width W = 10 and the half period L/2 = 8."""
    rng = np.random.default_rng(11)
    H, L, n, T = 12.0, 16.0, 30, 60
    radii = np.where(np.arange(n) < 12, 1.5, 1.0) if two_species else np.ones(n)
    frames = _poisson_frames(rng, T, n, L, H, radii)
    g = np.array([pair_correlation(f, radii, H, L, 12.0, 12).g for f in frames])
    mean = g.mean(axis=0)
    err = g.std(axis=0, ddof=1) / math.sqrt(T)
    z = (mean - 1.0) / err
    assert np.all(np.abs(z) < 4.0)
    assert np.mean(z**2) < 2.5
    # all frames at once: the same numbers
    pc = pair_correlation(frames, radii, H, L, 12.0, 12)
    assert np.allclose(pc.expected, T * pair_correlation(frames[0], radii, H, L, 12.0, 12).expected)
    assert np.allclose(pc.g, pc.pairs / pc.expected)
    assert pc.pairs.sum() == sum(pair_correlation(f, radii, H, L, 12.0, 12).pairs.sum() for f in frames)


def test_bulk_normalisation_would_fail():
    """Guard that the wall correction matters: the bulk 2 pi r dr / (L W) reference is off by
    the factor (1 - 2 r / (pi W)), far outside the statistical error at r ~ W / 2."""
    rng = np.random.default_rng(4)
    H, L, n, T = 12.0, 40.0, 40, 100
    pc = pair_correlation(_poisson_frames(rng, T, n, L, H, 1.0), 1.0, H, L, 6.0, [4.5, 5.5])
    W = H - 2.0
    bulk = T * n * (n - 1) / 2 * np.pi * (5.5**2 - 4.5**2) / (L * W)
    assert pc.g[0] == pytest.approx(1.0, abs=0.03)
    assert pc.pairs[0] / bulk == pytest.approx(1 - 2 * 5.0 / (np.pi * W), abs=0.03)


def test_hexagonal_lattice_peaks():
    """A hexagonal lattice (spacing d, 6 per row, 5 rows): pairs only at d, sqrt3 d, 2 d, ...
    with the counts of the finite strip: 5*6 + 2*6*4 = 78 at d, 2*6*4 + 6*3 = 66 at sqrt3 d,
    5*6 + 2*6*3 = 66 at 2 d."""
    d, m, k = 2.2, 6, 5
    dy = d * math.sqrt(3) / 2
    L, H = m * d, 3.0 + (k - 1) * dy
    pos = np.array([[(i + 0.5 * (j % 2)) * d, 1.5 + j * dy, 0.0] for j in range(k) for i in range(m)])
    pc = pair_correlation(pos, 1.0, H, L, 2.1 * d, 199)  # no lattice distance on a bin edge
    nz = pc.pairs > 0
    assert pc.pairs.sum() == 78 + 66 + 66
    for dist, count in [(d, 78), (math.sqrt(3) * d, 66), (2 * d, 66)]:
        b = int(dist // (2.1 * d / 199))
        assert pc.pairs[b] == count
        assert pc.g[b] > 10.0
    assert np.count_nonzero(nz) == 3
    assert np.all(pc.g[pc.r < d - 0.1] == 0)


def test_pair_correlation_errors():
    pos = np.array([[0.0, 2.0, 0.0], [3.0, 2.0, 0.5]])
    with pytest.raises(SceneError, match="monolayer"):
        pair_correlation(pos, 1.0, 5.0, 10.0, 3.0, 3)
    pos[1, 2] = 0.0
    with pytest.raises(SceneError, match="accessible strip"):
        pair_correlation(pos, 1.0, 2.5, 10.0, 3.0, 3)
    with pytest.raises(SceneError, match="at least 2"):
        pair_correlation(pos[:1], 1.0, 5.0, 10.0, 3.0, 3)


# ----------------------------------------------------------------------------- clusters


def _chain_scene():
    L = 20.0
    x = [L - 3.075, L - 1.025, 1.025, 3.075, 10.0, 7.0, 7.0, 12.2]
    y = [5.0, 5.0, 5.0, 5.0, 5.0, 5.0, 7.05, 5.0]
    return np.column_stack([x, y, np.zeros(8)]), np.ones(8), L


def test_clusters_across_periodic_boundary():
    pos, radii, L = _chain_scene()
    assert clusters(pos, radii, L, 0.1).tolist() == [0, 0, 0, 0, 1, 2, 2, 3]
    # without periodicity the chain breaks at the boundary
    assert clusters(pos, radii, None, 0.1).tolist() == [0, 0, 1, 1, 2, 3, 3, 4]
    # a larger threshold bonds 4 and 7 (gap 0.2); a smaller one (0.04 < 0.05) bonds nothing
    assert clusters(pos, radii, L, 0.25).tolist() == [0, 0, 0, 0, 1, 2, 2, 1]
    assert clusters(pos, radii, L, 0.04).tolist() == list(range(8))
    # the partition does not depend on the order of the spheres
    perm = np.random.default_rng(0).permutation(8)
    lab = clusters(pos[perm], radii[perm], L, 0.1)
    ref = np.array([0, 0, 0, 0, 1, 2, 2, 3])[perm]
    assert all((lab[a] == lab[b]) == (ref[a] == ref[b]) for a in range(8) for b in range(8))


def test_clusters_unequal_radii_use_surface_gap():
    pos = np.array([[0.0, 5.0, 0.0], [3.05, 5.0, 0.0]])
    radii = np.array([1.0, 2.0])
    assert clusters(pos, radii, 30.0, 0.1).tolist() == [0, 0]
    assert clusters(pos, radii, 30.0, 0.04).tolist() == [0, 1]


def test_spanning_cluster():
    L = 20.0
    dx = 1.2
    dy = math.sqrt(2.05**2 - dx**2)  # neighbours 0.05 apart
    H = 1.005 + 5 * dy + 1.005
    chain = [[(L - 0.6 + k * dx) % L, 1.005 + k * dy, 0.0] for k in range(6)]
    bottom_pair = [[10.0, 1.005, 0.0], [10.0, 3.055, 0.0]]
    top_one = [[14.0, H - 1.005, 0.0]]
    pos = np.array(chain + bottom_pair + top_one)
    radii = np.ones(len(pos))
    lab = clusters(pos, radii, L, 0.1)
    assert len(set(lab[:6])) == 1 and lab[6] == lab[7] != lab[0] and lab[8] not in (lab[0], lab[6])
    assert spanning_clusters(pos, radii, lab, H, 0.01).tolist() == [lab[0]]
    assert spanning_clusters(pos, radii, lab, H, 0.004).tolist() == []  # wall gaps are 0.005
    # cut the chain in the middle: nothing spans
    keep = [0, 1, 3, 4, 5, 6, 7, 8]
    lab2 = clusters(pos[keep], radii[keep], L, 0.1)
    assert spanning_clusters(pos[keep], radii[keep], lab2, H, 0.01).tolist() == []
    # one sphere touching both walls spans on its own
    one = np.array([[0.0, 1.004, 0.0]])
    assert spanning_clusters(one, [1.0], [0], 2.008, 0.01).tolist() == [0]


# ----------------------------------------------------------------------------- block averages


def test_block_average_iid():
    rng = np.random.default_rng(3)
    n = 2**14
    x = 2.0 + 0.5 * rng.standard_normal(n)
    res = block_average(x)
    m, e = res
    assert m == x.mean()
    assert res.converged and res.n_blocks >= 64
    assert e == pytest.approx(0.5 / math.sqrt(n), rel=0.15)
    m2, e2 = block_average(x, n_blocks=128)
    assert e2 == pytest.approx(0.5 / math.sqrt(n), rel=0.25)
    assert block_average(x, n_blocks=n).stderr == pytest.approx(x.std(ddof=1) / math.sqrt(n), rel=1e-12)


def test_block_average_ar1_integrated_autocorrelation():
    """AR(1), x_t = rho x_{t-1} + eps_t: var = 1 / (1 - rho^2), 2 tau_int = (1 + rho) / (1 - rho),
    stderr^2 = 2 tau_int var / n (19x the naive value for rho = 0.9)."""
    rng = np.random.default_rng(5)
    rho, n = 0.9, 2**17
    eps = rng.standard_normal(n + 2000)
    x = lfilter([1.0], [1.0, -rho], eps)[2000:]
    exact = math.sqrt((1 + rho) / (1 - rho) / (1 - rho**2) / n)
    res = block_average(x)
    assert res.converged
    assert res.stderr == pytest.approx(exact, rel=0.2)
    naive = x.std(ddof=1) / math.sqrt(n)
    assert res.stderr / naive == pytest.approx(math.sqrt((1 + rho) / (1 - rho)), rel=0.2)
    assert res.block_size > 2 * (1 + rho) / (1 - rho)  # blocks much longer than tau_int
    # fixed blocks much longer than tau_int agree; too short blocks underestimate
    assert block_average(x, n_blocks=64).stderr == pytest.approx(exact, rel=0.3)
    assert block_average(x, n_blocks=n // 2).stderr < 0.5 * exact


def test_block_average_short_and_bad_series():
    res = block_average([1.0, 3.0])
    assert res.mean == 2.0 and res.stderr == pytest.approx(1.0)
    res = block_average(np.arange(5.0))
    assert np.isfinite(res.stderr) and not res.converged
    assert block_average(np.full(10, 4.0)).stderr == 0.0
    with pytest.raises(SceneError, match="at least 2 samples"):
        block_average([1.0])
    with pytest.raises(SceneError, match="n_blocks"):
        block_average(np.arange(10.0), n_blocks=11)
    with pytest.raises(SceneError, match="NaN"):
        block_average([1.0, np.nan])
