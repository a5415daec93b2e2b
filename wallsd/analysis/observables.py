"""Observables of a sheared monolayer in the slit: profiles, pair correlation, clusters, errors.

Pure functions: arrays in, arrays (or small named tuples) out; no state, no printing.
Conventions as everywhere in wallsd: x flow (periodic, period L), y wall normal (walls at y = 0
and y = H), z vorticity, monolayer centres at z = 0; reduced units a = 1, mu = 1.

Several frames may be passed at once wherever an argument is documented as ``(..., N)`` or
``(T, N, 3)``: the statistics are then accumulated over all frames.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..errors import SceneError
from ..forces import near_pairs
from ..geometry import SlitCell

# ----------------------------------------------------------------------------- helpers


def _edges(bins, lo: float, hi: float, what: str) -> np.ndarray:
    """Bin edges: ``bins`` equal bins on [lo, hi], or the increasing edges given."""
    if np.ndim(bins) == 0:
        try:
            whole = float(bins).is_integer()
        except (TypeError, ValueError):
            whole = False
        if isinstance(bins, bool) or not whole or int(bins) < 1:
            raise SceneError(f"{what}: bins: expected an integer >= 1 or an array of edges, got {bins!r}")
        return np.linspace(lo, hi, int(bins) + 1)
    e = np.asarray(bins, dtype=float)
    if e.ndim != 1 or len(e) < 2 or not np.all(np.isfinite(e)) or np.any(np.diff(e) <= 0):
        raise SceneError(f"{what}: bins: expected at least 2 strictly increasing finite edges, got {bins!r}")
    if e[0] < lo or e[-1] > hi:
        raise SceneError(
            f"{what}: bins: edges must lie in [{lo:g}, {hi:g}], got [{e[0]:g}, {e[-1]:g}]; clip them"
        )
    return e


def _height(height, what) -> float:
    try:
        return SlitCell(float(height)).height
    except (TypeError, ValueError):
        raise SceneError(f"{what}: height: expected a positive number, got {height!r}") from None


def _period(period, what) -> float:
    try:
        L = float(period)
    except (TypeError, ValueError):
        L = float("nan")
    if not (math.isfinite(L) and L > 0):
        raise SceneError(f"{what}: period: expected a positive number [length], got {period!r}")
    return L


def _radii(radii, n, what) -> np.ndarray:
    a = np.asarray(radii, dtype=float)
    if a.ndim == 0:
        a = np.full(n, float(a))
    if a.shape != (n,):
        raise SceneError(f"{what}: radii: expected shape ({n},) (one per sphere), got {a.shape}")
    if not (np.all(np.isfinite(a)) and np.all(a > 0)):
        raise SceneError(f"{what}: radii: expected positive finite radii, got min {a.min()!r}")
    return a


def _in_slit(y, H, what):
    if not np.all(np.isfinite(y)):
        raise SceneError(f"{what}: positions contain NaN or inf; pass finite centres")
    if y.size and (y.min() < 0 or y.max() > H):
        raise SceneError(
            f"{what}: centre y in [{y.min():.6g}, {y.max():.6g}] outside the slit [0, {H:g}]; pass "
            f"positions of spheres between the walls"
        )


# ----------------------------------------------------------------------------- profiles


class VelocityProfile(NamedTuple):
    """Bin-averaged velocity across the slit (see `velocity_profile`)."""

    centres: np.ndarray  #: (B,) bin centres y_b [length]
    mean: np.ndarray  #: (B,) mean U_x of the centres in each bin [velocity]; NaN for an empty bin
    count: np.ndarray  #: (B,) number of samples in each bin
    stderr: np.ndarray  #: (B,) standard error of the mean [velocity]; NaN for fewer than 2 samples


def velocity_profile(positions_y, velocities_x, height, bins) -> VelocityProfile:
    """Mean streamwise sphere velocity in bins of the wall-normal coordinate.

    For bin b = [y_b, y_{b+1}) (the last bin closed) with the n_b samples k whose centre lies in it:

        mean_b = (1/n_b) sum_k U_x,k,
        stderr_b = s_b / sqrt(n_b),   s_b^2 = sum_k (U_x,k - mean_b)^2 / (n_b - 1).

    The standard error treats the samples as independent; for samples from successive frames of
    one run use `block_average` on the per-frame bin means instead.

    Parameters
    ----------
    positions_y : (..., N) array_like [length]
        Centre y coordinates (any shape, e.g. (T, N) for T frames), 0 <= y <= H.
    velocities_x : array_like, same shape [velocity]
        U_x of the same spheres.
    height : float [length]
        Wall separation H.
    bins : int or (B+1,) array_like
        Number of equal bins on [0, H], or increasing edges in [0, H] [length]. Samples outside
        the edges are not counted.

    Returns
    -------
    VelocityProfile
        ``(centres, mean, count, stderr)``.
    """
    what = "velocity_profile"
    H = _height(height, what)
    y = np.asarray(positions_y, dtype=float).ravel()
    u = np.asarray(velocities_x, dtype=float)
    if u.shape != np.shape(positions_y):
        raise SceneError(
            f"{what}: velocities_x has shape {u.shape}, positions_y {np.shape(positions_y)}; expected the "
            f"same shape (one U_x per centre)"
        )
    u = u.ravel()
    _in_slit(y, H, what)
    e = _edges(bins, 0.0, H, what)
    nb = len(e) - 1
    k = np.searchsorted(e, y, side="right") - 1
    k[y == e[-1]] = nb - 1
    ok = (k >= 0) & (k < nb)
    k, u = k[ok], u[ok]
    count = np.bincount(k, minlength=nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.bincount(k, weights=u, minlength=nb) / count
        ss = np.bincount(k, weights=(u - mean[k]) ** 2, minlength=nb)
        stderr = np.where(count > 1, np.sqrt(ss / np.maximum(count - 1, 1) / np.maximum(count, 1)), np.nan)
    mean = np.where(count > 0, mean, np.nan)
    return VelocityProfile(0.5 * (e[1:] + e[:-1]), mean, count, stderr)


class ConcentrationProfile(NamedTuple):
    """Local area and volume fractions across the slit (see `concentration_profile`)."""

    centres: np.ndarray  #: (B,) bin centres [length]
    area_fraction: np.ndarray  #: (B,) fraction of the bin's area in the plane z = 0 covered by discs [1]
    volume_fraction: np.ndarray  #: (B,) fraction of the bin's slab volume filled by spheres [1]


def _disc_primitive(t, a):
    """int_0^t 2 sqrt(a^2 - s^2) ds for |t| <= a: the disc area between two chords [length^2]."""
    return t * np.sqrt(np.maximum(a * a - t * t, 0.0)) + a * a * np.arcsin(np.clip(t / a, -1.0, 1.0))


def _ball_primitive(t, a):
    """int_0^t pi (a^2 - s^2) ds for |t| <= a: the ball volume between two planes [length^3]."""
    return np.pi * (a * a * t - t**3 / 3.0)


def concentration_profile(positions_y, radii, height, bins, period, slab=2.0) -> ConcentrationProfile:
    """Exact local area fraction (and slab volume fraction) of a monolayer in bins of y.

    Sphere i (centre y_i at z = 0, radius a_i) cuts the plane z = 0 in a disc; the part of the
    disc inside bin b = [y_b, y_{b+1}] has the area (t = y - y_i, clipped to [-a_i, a_i])

        A_ib = F(t_1) - F(t_0),   F(t) = t sqrt(a_i^2 - t^2) + a_i^2 arcsin(t / a_i),

    the integral of the chord length 2 sqrt(a_i^2 - t^2); likewise the part of the ball is
    V_ib = G(t_1) - G(t_0), G(t) = pi (a_i^2 t - t^3 / 3). Then, averaged over frames,

        area_fraction_b   = sum_i A_ib / (L (y_{b+1} - y_b)),
        volume_fraction_b = sum_i V_ib / (L (y_{b+1} - y_b) slab).

    With bins covering [0, H], ``sum_b area_fraction_b dy_b / H = sum_i pi a_i^2 / (L H)``, the
    total area fraction, exactly (up to round-off), whatever the bins.

    Parameters
    ----------
    positions_y : (N,) or (T, N) array_like [length]
        Centre y coordinates (T frames of the same N spheres), 0 <= y <= H.
    radii : float or (N,) array_like [length]
    height : float [length]
        H.
    bins : int or (B+1,) array_like
        Number of equal bins on [0, H], or increasing edges in [0, H] [length].
    period : float [length]
        L, the x extent of the counted cell.
    slab : float [length]
        Thickness in z of the layer the volume fraction refers to (default 2 = one diameter of a
        monolayer of unit spheres); at least the largest diameter, so that every sphere lies in it.

    Returns
    -------
    ConcentrationProfile
        ``(centres, area_fraction, volume_fraction)``.
    """
    what = "concentration_profile"
    H = _height(height, what)
    L = _period(period, what)
    y = np.asarray(positions_y, dtype=float)
    if y.ndim == 1:
        y = y[None, :]
    if y.ndim != 2:
        raise SceneError(f"{what}: positions_y: expected shape (N,) or (T, N), got {y.shape}")
    T, n = y.shape
    a = _radii(radii, n, what)
    _in_slit(y, H, what)
    try:
        slab = float(slab)
    except (TypeError, ValueError):
        slab = float("nan")
    if not (math.isfinite(slab) and slab >= 2.0 * a.max() * (1 - 1e-12)):
        raise SceneError(
            f"{what}: slab: expected a thickness >= the largest diameter {2 * a.max():g} [length], got {slab!r}; "
            f"the volume fraction counts whole spheres"
        )
    e = _edges(bins, 0.0, H, what)
    area = np.zeros(len(e) - 1)
    vol = np.zeros(len(e) - 1)
    aa = np.broadcast_to(a, y.shape).ravel()
    yy = y.ravel()
    chunk = max(1, 2_000_000 // len(e))
    for s in range(0, len(yy), chunk):
        yc, ac = yy[s:s + chunk, None], aa[s:s + chunk, None]
        t = np.clip(e[None, :] - yc, -ac, ac)
        area += np.diff(_disc_primitive(t, ac), axis=1).sum(axis=0)
        vol += np.diff(_ball_primitive(t, ac), axis=1).sum(axis=0)
    cell = L * np.diff(e) * T
    return ConcentrationProfile(0.5 * (e[1:] + e[:-1]), area / cell, vol / (cell * slab))


# ----------------------------------------------------------------------------- pair correlation


class PairCorrelation(NamedTuple):
    """Radial distribution function of a monolayer in the slit (see `pair_correlation`)."""

    r: np.ndarray  #: (B,) bin centres [length]
    g: np.ndarray  #: (B,) g(r) [1]; NaN where no pair can occur
    pairs: np.ndarray  #: (B,) number of pairs counted in each bin (all frames)
    expected: np.ndarray  #: (B,) expected number for the uniform reference (all frames)


_N_THETA = 1024  # midpoint nodes in the angle for the reference ring measure
_N_R = 12  # Gauss-Legendre nodes per r bin


def strip_pair_density(r, strip_a, strip_b, period, n_theta=_N_THETA) -> np.ndarray:
    """Probability density S(r) of the distance between two independent uniform points in strips.

    Point 1 is uniform in ``[0, L) x [lo_a, hi_a]``, point 2 in ``[0, L) x [lo_b, hi_b]``, the
    separation taken as the minimum image in x (|dx| <= L/2). With p(dy) the density of
    dy = y_2 - y_1 (the overlap length of [lo_b, hi_b] and [lo_a + dy, hi_a + dy] over
    W_a W_b) and dx uniform on [-L/2, L/2]:

        S(r) = (r / L) int_0^{2 pi} p(r sin t) 1[|r cos t| <= L/2] dt
             = (2 r / L) int_{t_c}^{pi/2} [p(r sin t) + p(-r sin t)] dt,
        t_c = arccos(min(1, L / (2 r))),

    integrated by the midpoint rule with ``n_theta`` nodes. ``int_0^inf S dr = 1``. For equal
    strips of width W and r <= min(W, L/2) this is 2 pi r / (L W) (1 - 2 r / (pi W)).

    Parameters
    ----------
    r : (M,) array_like [length]
    strip_a, strip_b : (lo, hi) [length]
    period : float [length]
    n_theta : int

    Returns
    -------
    (M,) float [1/length]
    """
    r = np.asarray(r, dtype=float)
    lo_a, hi_a = map(float, strip_a)
    lo_b, hi_b = map(float, strip_b)
    L = float(period)
    wa, wb = hi_a - lo_a, hi_b - lo_b
    tc = np.arccos(np.clip(L / (2.0 * np.maximum(r, 1e-300)), 0.0, 1.0))
    u = (np.arange(n_theta) + 0.5) / n_theta
    theta = tc[:, None] + (0.5 * np.pi - tc[:, None]) * u[None, :]
    dy = r[:, None] * np.sin(theta)

    def p(d):
        return np.maximum(np.minimum(hi_b, hi_a + d) - np.maximum(lo_b, lo_a + d), 0.0) / (wa * wb)

    integral = (p(dy) + p(-dy)).mean(axis=1) * (0.5 * np.pi - tc)
    return 2.0 * r / L * integral


def pair_correlation(positions, radii, height, period, r_max, bins) -> PairCorrelation:
    """g(r) of a monolayer in the x-periodic slit, normalised with the slit's own ideal gas.

    Pairs i < j are counted by their in-plane minimum-image distance r_ij (x periodic, y
    bounded), in bins [r_b, r_{b+1}). The reference is the expected number of pairs in the bin
    for the same spheres placed independently and uniformly, sphere i in its centre-accessible
    strip ``0 <= x < L, a_i <= y <= H - a_i``:

        expected_b = T sum_{species s <= t} P_st int_{r_b}^{r_{b+1}} S_st(r) dr,
        g_b = pairs_b / expected_b,

    with P_ss = n_s (n_s - 1)/2 and P_st = n_s n_t the numbers of pairs of (equal-radius) species
    and S_st the exact pair-distance density of two uniform points in the two strips
    (`strip_pair_density`, Gauss-Legendre in r). This accounts for the walls (fewer partners
    exist at distances comparable with the strip width W: for one species and r <= min(W, L/2)
    S = 2 pi r / (L W) (1 - 2 r / (pi W)) instead of the bulk 2 pi r / (L W)), for the minimum
    image (the annulus cut at |dx| = L/2; r up to sqrt((L/2)^2 + W^2) is allowed) and for the
    finite number of spheres (N (N - 1) / 2 pairs), so an uncorrelated pattern gives g = 1 at
    every r on average.

    Parameters
    ----------
    positions : (N, 3) or (T, N, 3) array_like [length]
        Centres of a monolayer (z = 0), a_i <= y_i <= H - a_i.
    radii : float or (N,) array_like [length]
    height : float [length]
        H.
    period : float [length]
        L.
    r_max : float [length]
        Largest distance; with integer ``bins`` the bins are equal on [0, r_max].
    bins : int or (B+1,) array_like
        Number of bins, or increasing edges in [0, r_max] [length].

    Returns
    -------
    PairCorrelation
        ``(r, g, pairs, expected)``.
    """
    what = "pair_correlation"
    H = _height(height, what)
    L = _period(period, what)
    p = np.asarray(positions, dtype=float)
    if p.ndim == 2:
        p = p[None]
    if p.ndim != 3 or p.shape[-1] != 3:
        raise SceneError(f"{what}: positions: expected shape (N, 3) or (T, N, 3), got {np.shape(positions)}")
    T, n = p.shape[:2]
    if n < 2:
        raise SceneError(f"{what}: positions: expected at least 2 spheres, got {n}")
    a = _radii(radii, n, what)
    if not np.all(np.isfinite(p)):
        raise SceneError(f"{what}: positions contain NaN or inf; pass finite centres")
    if np.abs(p[..., 2]).max() > 1e-9 * max(H, L):
        raise SceneError(
            f"{what}: centres off the plane z = 0 (max |z| = {np.abs(p[..., 2]).max():.3g}); g(r) here is "
            f"for a monolayer"
        )
    tol = 1e-9 * H
    if np.any(p[..., 1] < a - tol) or np.any(p[..., 1] > H - a + tol):
        raise SceneError(
            f"{what}: a centre lies outside its accessible strip a_i <= y <= H - a_i (H = {H:g}); pass "
            f"spheres between the walls"
        )
    try:
        r_max = float(r_max)
    except (TypeError, ValueError):
        r_max = float("nan")
    if not (math.isfinite(r_max) and r_max > 0):
        raise SceneError(f"{what}: r_max: expected a positive number [length], got {r_max!r}")
    e = _edges(bins, 0.0, r_max, what)

    # pair counts: near_pairs with unit radii finds exactly the pairs with r < 2 + (r_max - 2)
    unit = np.ones(n)
    pairs = np.zeros(len(e) - 1, dtype=np.int64)
    for frame in p:
        _, _, _, r, _ = near_pairs(frame, unit, e[-1] - 2.0, L)
        pairs += np.histogram(r[r < e[-1]], bins=e)[0]

    # the uniform reference
    species, inverse = np.unique(a, return_inverse=True)
    counts = np.bincount(inverse)
    x, w = np.polynomial.legendre.leggauss(_N_R)
    half = 0.5 * np.diff(e)
    rq = (0.5 * (e[1:] + e[:-1]))[:, None] + half[:, None] * x[None, :]
    expected = np.zeros(len(e) - 1)
    for s in range(len(species)):
        for t in range(s, len(species)):
            npairs = counts[s] * (counts[s] - 1) / 2 if s == t else counts[s] * counts[t]
            if npairs == 0:
                continue
            dens = strip_pair_density(rq.ravel(), (species[s], H - species[s]), (species[t], H - species[t]), L)
            expected += npairs * (dens.reshape(rq.shape) @ w) * half
    expected *= T
    with np.errstate(invalid="ignore", divide="ignore"):
        g = np.where(expected > 0, pairs / expected, np.nan)
    return PairCorrelation(0.5 * (e[1:] + e[:-1]), g, pairs, expected)


# ----------------------------------------------------------------------------- clusters


def clusters(positions, radii, period, gap) -> np.ndarray:
    """Cluster labels: spheres connected through chains of pairs with surface gap < ``gap``.

    Two spheres are bonded when ``r_ij - a_i - a_j < gap`` with r_ij the minimum-image distance
    (periodic in x when ``period`` is given); clusters are the connected components of the bond
    graph (`scipy.sparse.csgraph.connected_components`), so a chain across the periodic boundary
    is one cluster.

    Parameters
    ----------
    positions : (N, 3) array_like [length]
    radii : float or (N,) array_like [length]
    period : float or None [length]
        L; None: not periodic.
    gap : float [length]
        Bond threshold on the surface gap, >= 0.

    Returns
    -------
    labels : (N,) int
        0, 1, ... numbered in order of the first sphere of each cluster (sphere 0 is in cluster 0).
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    what = "clusters"
    p = np.asarray(positions, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise SceneError(f"{what}: positions: expected shape (N, 3), got {p.shape}")
    n = len(p)
    a = _radii(radii, n, what)
    L = None if period is None else _period(period, what)
    try:
        gap = float(gap)
    except (TypeError, ValueError):
        gap = float("nan")
    if not (math.isfinite(gap) and gap >= 0):
        raise SceneError(f"{what}: gap: expected a number >= 0 [length], got {gap!r}")
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    i, j, _, r, _ = near_pairs(p, a, gap / a.min(), L)
    keep = r - a[i] - a[j] < gap
    i, j = i[keep], j[keep]
    graph = coo_matrix((np.ones(len(i)), (i, j)), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    # renumber in order of first appearance (connected_components already does; made explicit)
    _, first = np.unique(labels, return_index=True)
    order = np.argsort(np.argsort(first))
    return order[labels].astype(np.int64)


def spanning_clusters(positions, radii, labels, height, wall_gap) -> np.ndarray:
    """Clusters that bridge the two walls.

    A cluster spans the cell when it contains a sphere with ``y - a < wall_gap`` (touching the
    bottom wall) and one with ``H - y - a < wall_gap`` (touching the top wall); the two may be the
    same sphere.

    Parameters
    ----------
    positions : (N, 3) array_like [length]
    radii : float or (N,) array_like [length]
    labels : (N,) int array_like
        Cluster labels, e.g. from `clusters`.
    height : float [length]
        H.
    wall_gap : float [length]
        Threshold on the sphere-wall gap.

    Returns
    -------
    (K,) int
        The spanning cluster labels, sorted (empty when none spans).
    """
    what = "spanning_clusters"
    H = _height(height, what)
    p = np.asarray(positions, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise SceneError(f"{what}: positions: expected shape (N, 3), got {p.shape}")
    a = _radii(radii, len(p), what)
    lab = np.asarray(labels)
    if lab.shape != (len(p),) or not np.issubdtype(lab.dtype, np.integer):
        raise SceneError(f"{what}: labels: expected ({len(p)},) integers (one per sphere), got {lab.dtype} {lab.shape}")
    try:
        wall_gap = float(wall_gap)
    except (TypeError, ValueError):
        wall_gap = float("nan")
    if not math.isfinite(wall_gap):
        raise SceneError(f"{what}: wall_gap: expected a number [length], got {wall_gap!r}")
    g = SlitCell(H).wall_gaps(p, a)
    return np.intersect1d(lab[g[:, 0] < wall_gap], lab[g[:, 1] < wall_gap]).astype(np.int64)


# ----------------------------------------------------------------------------- error bars


class BlockAverage:
    """Result of `block_average`; unpacks as ``mean, stderr = block_average(x)``.

    Attributes
    ----------
    mean : float
        Mean of the whole series.
    stderr : float
        Standard error of the mean.
    stderr_error : float
        Uncertainty of ``stderr``, stderr / sqrt(2 (n_blocks - 1)).
    block_size : int
        Samples per block used.
    n_blocks : int
        Number of blocks used.
    converged : bool
        True when the automatic choice found a plateau (always True with a fixed ``n_blocks``).
    levels : (K, 3) float array
        Every blocking level of the automatic method: block size, stderr, stderr_error (empty
        with a fixed ``n_blocks``).
    """

    __slots__ = ("mean", "stderr", "stderr_error", "block_size", "n_blocks", "converged", "levels")

    def __init__(self, mean, stderr, stderr_error, block_size, n_blocks, converged, levels):
        self.mean = float(mean)
        self.stderr = float(stderr)
        self.stderr_error = float(stderr_error)
        self.block_size = int(block_size)
        self.n_blocks = int(n_blocks)
        self.converged = bool(converged)
        self.levels = levels

    def __iter__(self):
        return iter((self.mean, self.stderr))

    def __repr__(self):
        return (f"BlockAverage(mean={self.mean!r}, stderr={self.stderr!r}, block_size={self.block_size}, "
                f"n_blocks={self.n_blocks}, converged={self.converged})")


def block_average(series, n_blocks=None) -> BlockAverage:
    """Mean and standard error of a correlated time series by block averaging.

    With ``n_blocks`` given: the series (its first ``n mod n_blocks`` samples dropped) is cut
    into ``n_blocks`` contiguous blocks of b samples and, with m_k the block means,

        stderr^2 = sum_k (m_k - mean(m))^2 / (n_blocks (n_blocks - 1)).

    Automatic (``n_blocks=None``, Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): the
    series is blocked repeatedly, x'_k = (x_{2k} + x_{2k+1}) / 2 (a trailing odd sample dropped),
    giving at level l (block size B = 2^l, n_l blocks) the estimate

        stderr_l^2 = c0_l / (n_l - 1),   c0_l = (1/n_l) sum_k (x'_k - mean)^2,
        with its own uncertainty stderr_l / sqrt(2 (n_l - 1)).

    stderr_l grows with l while B is shorter than the correlation time and then plateaus at the
    true value; the level used is the first on the plateau by the criterion of Wolff (Comput.
    Phys. Commun. 156, 143 (2004), Eq. 47) and Lee, Conduit, Nemec, Lopez Rios and Drummond
    (Phys. Rev. E 83, 066706 (2011), Eq. 14), as used by pyblock: the smallest B with

        B^3 > 2 n (stderr_l / stderr_0)^4.

    When no level meets it (too short a series for its correlation time) the largest stderr_l
    over the levels with at least 4 blocks is returned and ``converged`` is False; treat it as a
    lower bound. For n uncorrelated samples stderr -> s / sqrt(n); for an AR(1) series with lag-1
    correlation rho, stderr^2 -> (var / n) (1 + rho) / (1 - rho) = 2 tau_int var / n.

    Parameters
    ----------
    series : (n,) array_like
        Samples in time order, equally spaced [any unit].
    n_blocks : int or None
        Fixed number of blocks (2 <= n_blocks <= n), or None for the automatic choice.

    Returns
    -------
    BlockAverage
        Unpacks as ``(mean, stderr)``; also ``stderr_error``, ``block_size``, ``n_blocks``,
        ``converged``, ``levels``.
    """
    what = "block_average"
    x = np.asarray(series, dtype=float)
    if x.ndim != 1:
        raise SceneError(f"{what}: series: expected a 1-d array of samples, got shape {x.shape}")
    n = len(x)
    if n < 2:
        raise SceneError(f"{what}: series: expected at least 2 samples, got {n}; run longer")
    if not np.all(np.isfinite(x)):
        raise SceneError(f"{what}: series contains NaN or inf; drop those samples")
    mean = float(x.mean())

    if n_blocks is not None:
        if isinstance(n_blocks, bool) or not isinstance(n_blocks, (int, np.integer)) or not 2 <= n_blocks <= n:
            raise SceneError(f"{what}: n_blocks: expected an integer in [2, {n}] (the series length), got {n_blocks!r}")
        b = n // n_blocks
        m = x[n - b * n_blocks:].reshape(n_blocks, b).mean(axis=1)
        err = float(np.std(m, ddof=1) / math.sqrt(n_blocks))
        return BlockAverage(mean, err, err / math.sqrt(2 * (n_blocks - 1)), b, n_blocks, True,
                            np.zeros((0, 3)))

    levels = []  # (block size, n blocks, stderr, stderr_error)
    y = x.copy()
    size = 1
    while len(y) >= 2:
        nl = len(y)
        c0 = float(np.mean((y - y.mean()) ** 2))
        err = math.sqrt(c0 / (nl - 1))
        levels.append((size, nl, err, err / math.sqrt(2 * (nl - 1))))
        y = 0.5 * (y[0:nl - 1:2] + y[1:nl:2])
        size *= 2
    lv = np.array(levels)
    err0 = lv[0, 2]
    chosen = None
    for k, (size, nl, err, _) in enumerate(levels):
        if err0 == 0.0 or size**3 > 2.0 * n * (err / err0) ** 4:
            chosen = k
            break
    converged = chosen is not None
    if not converged:
        usable = np.nonzero(lv[:, 1] >= 4)[0]
        if len(usable) == 0:
            usable = np.array([0])
        chosen = int(usable[np.argmax(lv[usable, 2])])
    size, nl, err, err_err = levels[chosen]
    return BlockAverage(mean, err, err_err, int(size), int(nl), converged, lv[:, [0, 2, 3]])
